#pragma once
// loadScenario — read a scenario YAML file (format: README.md, "Simulation"). Strict: missing
// required keys, wrong types, unknown keys (typos), bad values, files that are not YAML and
// referenced files that do not exist are all setik::Error, naming the file, the key path
// (e.g. "people[0].timeline[2].t") and the reason. Relative paths inside the file (robot URDF,
// camera_info) are relative to the scenario file's directory.
#include <string>

#include "setik/sim/scenario.hpp"

namespace setik::sim {

Scenario loadScenario(const std::string& path);
// Same from YAML text; `source` names it in errors, `base_dir` resolves relative paths.
Scenario loadScenarioFromString(const std::string& yaml, const std::string& source,
                                const std::string& base_dir);

}  // namespace setik::sim
