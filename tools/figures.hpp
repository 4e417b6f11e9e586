#pragma once
// The matplotlib figures of an output directory, shared by the subcommands that write them:
// a script of setik's python/ directory run on the directory.
#include <string>

namespace setik::cli {

// python/<name> (e.g. "plot_sweep.py"): the file of that name beside plot_run.py as
// sim::findPlotScript() finds it.
std::string plotScriptBeside(const std::string& name);

// Runs the figure script `script` on `dir`. A failure (no python3 or matplotlib, the script
// failed) is a one-line "setik: error:" on stderr and exitCode() = kExitFailure; returns
// whether the figures were written.
bool writeFigures(const std::string& script, const std::string& dir);

}  // namespace setik::cli
