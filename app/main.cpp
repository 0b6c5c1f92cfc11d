// hsim: real-time helicopter/ship deck-landing simulator. The command is a
// thin main over the app library (hsim_app): each subcommand registers
// itself there (commands.hpp).
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "config/toml_reader.hpp"

int main(int argc, char** argv) {
  CLI::App app{"hsim: real-time helicopter/ship deck-landing simulator"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "hsim 0.1.0");
  hsim::app::add_all_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const hsim::config::ConfigError& e) {
    std::fprintf(stderr, "hsim: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hsim: error: %s\n", e.what());
    return 1;
  }
  return hsim::app::exit_code();
}
