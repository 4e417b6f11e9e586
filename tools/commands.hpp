#pragma once
// Each subcommand of the `setik` program lives in its own tools/cmd_*.cpp and registers
// itself here. Tools are thin: parse arguments, call the library, print.
#include <CLI/CLI.hpp>

namespace setik::cli {

// Exit codes shared by all subcommands.
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;   // the job ran but its result is a failure
constexpr int kExitBadInput = 2;  // bad arguments or input files

// A subcommand sets this when its job ran but failed (kExitFailure); bad input is reported by
// throwing setik::Error, which main() turns into kExitBadInput.
inline int& exitCode() {
  static int code = kExitOk;
  return code;
}

void addInspect(CLI::App& app);
void addDistances(CLI::App& app);
void addCalibrate(CLI::App& app);
void addRun(CLI::App& app);
void addSweep(CLI::App& app);
void addReplay(CLI::App& app);
void addCompare(CLI::App& app);
void addReference(CLI::App& app);

}  // namespace setik::cli
