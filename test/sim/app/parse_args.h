// Parses a hexsim command line in-process, the way main.cc does, for the tests of the
// subcommands' options (sim/app/*_command.cc).
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace hexsim::app::testing {

/// What parsing a command line gave: CLI11's exit code (0 when it parsed) and the
/// message of its error (empty when it parsed).
struct ParseResult {
  int exit_code = 0;
  std::string message;
};

/// Sets up a hexsim command line with one subcommand, `setup(app, options)` (e.g.
/// SetupRun), and parses `args` (the words after the program name, the subcommand's
/// name first) into `options`; never throws.
template <typename Setup, typename Options>
ParseResult ParseSubcommand(Setup setup, const std::vector<std::string>& args, Options* options) {
  CLI::App app{"hexsim"};
  app.require_subcommand(1);
  setup(app, options);
  std::vector<const char*> argv = {"hexsim"};
  for (const std::string& a : args) argv.push_back(a.c_str());
  ParseResult result;
  try {
    app.parse(static_cast<int>(argv.size()), argv.data());
  } catch (const CLI::ParseError& e) {
    result.exit_code = e.get_exit_code();
    result.message = e.what();
  }
  return result;
}

}  // namespace hexsim::app::testing
