#include "figures.hpp"

#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "setik/report/plot_script.hpp"

namespace setik::cli {

std::string plotScriptBeside(const std::string& name) {
  return (std::filesystem::path(sim::findPlotScript()).parent_path() / name).string();
}

bool writeFigures(const std::string& script, const std::string& dir) {
  const std::string err = sim::runPlotScript(script, dir);
  if (err.empty()) return true;
  std::cerr << "setik: error: " << err << "\n";
  exitCode() = kExitFailure;
  return false;
}

}  // namespace setik::cli
