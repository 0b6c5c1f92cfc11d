# The viewer (viewer/README.md): its core without a window (unit), and
# what it draws, read back from an offscreen framebuffer under Xvfb with
# Mesa's llvmpipe (integration; the binary runs inside xvfb-run).
hsim_test(test_viewer_core LABEL unit
  SOURCES test_viewer_core.cpp
  LIBS hsim_viewer_core)
