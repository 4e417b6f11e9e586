// Fuzz target: the scenario loader must turn any byte string into a Scenario or a setik::Error;
// a scenario it accepts must also build a SimulationRun and simulate its first steps (or give
// a setik::Error). Relative paths resolve against the shipped scenarios/ directory, so inputs
// may reference ../robots/j2s7s300.urdf.
#include <cstddef>
#include <cstdint>
#include <string>

#include "setik/error.hpp"
#include "setik/sim/scenario_loader.hpp"
#include "setik/sim/simulation_run.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    setik::sim::Scenario sc =
        setik::sim::loadScenarioFromString(text, "fuzz.yaml", std::string(SETIK_SOURCE_DIR) + "/scenarios");
    // Keep each input cheap: a few control steps, small images only (a huge image is a
    // legitimate, if costly, request — not what this target looks for).
    for (const auto& c : sc.cameras)
      if (static_cast<long>(c.width) * c.height > 640L * 480L) return 0;
    if (sc.control_rate_hz > 1000) return 0;
    sc.duration_s = std::min(sc.duration_s, 3.0 / sc.control_rate_hz);
    setik::sim::RunOptions opt;
    opt.record_closest_frame = false;
    setik::sim::SimulationRun run(sc, opt);
    run.run();
  } catch (const setik::Error&) {
  }
  return 0;
}
