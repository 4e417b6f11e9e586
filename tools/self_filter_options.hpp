#pragma once
// The self-filter options shared by the subcommands that remove the arm from a depth frame:
// --padding, --scale, --tolerance.
#include <CLI/CLI.hpp>

#include "setik/perception/self_filter.hpp"

namespace setik::cli {

// Binds the options to `filter`; its values on the call are the defaults shown in --help.
void addSelfFilterOptions(CLI::App& cmd, SelfFilterOptions& filter);

}  // namespace setik::cli
