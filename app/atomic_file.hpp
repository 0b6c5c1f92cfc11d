#pragma once
// Files a reader (or a crash) never sees half-written: written to a
// temporary beside the target and renamed over it.
#include <string>

namespace hsim::app {

// Throws std::runtime_error naming the file when it cannot be written.
void write_atomically(const std::string& path, const std::string& text);

}  // namespace hsim::app
