// libFuzzer: the TOML reader (config/toml_reader.hpp) and the rig file's
// [visual] and scenario-like sections on arbitrary text. A bad file is a
// ConfigError naming the file and line, never a crash, a hang or an
// exception of another kind.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "config/toml_reader.hpp"
#include "config/visual_config.hpp"

using namespace hsim::config;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    Document doc = Document::from_string(text, "fuzz.toml");
    const Section root = doc.root();
    if (auto v = root.optional_section("visual")) (void)read_visual(*v);
    if (auto p = root.optional_section("place")) {
      (void)p->number_or("latitude_deg", 0.0, Range::closed(-89.0, 89.0));
      (void)p->utc_or("utc", 0.0);
    }
    doc.finish();
  } catch (const ConfigError& e) {
    if (std::string_view(e.what()).rfind("fuzz.toml", 0) != 0) std::abort();  // errors name the file
  }
  return 0;
}
