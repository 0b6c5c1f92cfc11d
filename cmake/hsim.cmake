# Common settings for every hsim target.
set(HSIM_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)

if(HSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(HSIM_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# hsim_defaults(target): the house warnings and C++20, for every hsim target
# (each folder's CMakeLists.txt adds its library with include/ public).
function(hsim_defaults target)
  target_compile_options(${target} PRIVATE ${HSIM_WARNINGS})
  target_compile_features(${target} PUBLIC cxx_std_20)
endfunction()
