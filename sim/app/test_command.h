// `hexsim test PATH... [--junit FILE] [--update-golden] [--jobs N]` (see suite.h).
#pragma once

#include <CLI/CLI.hpp>

#include "sim/app/suite.h"

namespace hexsim::app {

/// Adds the `test` subcommand to `app`; it fills `options` when parsed.
CLI::App* SetupTest(CLI::App& app, SuiteOptions* options);

}  // namespace hexsim::app
