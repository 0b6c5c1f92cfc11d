#include "commands.hpp"

#include <algorithm>
#include <vector>

namespace hsim::app {
namespace {
struct Entry {
  const char* name;
  int order;
  AddCommand add;
};
std::vector<Entry>& registry() {
  static std::vector<Entry> r;
  return r;
}
}  // namespace

Registrar::Registrar(const char* name, int order, AddCommand add) { registry().push_back({name, order, add}); }

void add_all_commands(CLI::App& app) {
  auto& r = registry();
  std::stable_sort(r.begin(), r.end(), [](const Entry& a, const Entry& b) { return a.order < b.order; });
  for (const Entry& e : r) e.add(app);
}

int& exit_code() {
  static int code = 0;
  return code;
}
}  // namespace hsim::app
