#pragma once
// Test support for the sweep tests: the shipped case studies, and one sweep run on one and on
// two threads (whose results must not depend on the thread count).
#include <string>

#include "setik/sim/scenario_loader.hpp"
#include "setik/studies/sweep.hpp"

namespace setik::test_support {

// scenarios/case_study_<n>.yaml.
inline sim::Scenario caseStudy(int n) {
  return sim::loadScenario(std::string(SETIK_SOURCE_DIR) + "/scenarios/case_study_" + std::to_string(n) + ".yaml");
}

struct OneAndTwoThreads {
  sim::SweepResult one, two;
};

// The sweep of `base` with options `o` (its thread count aside) on 1 and on 2 threads.
inline OneAndTwoThreads sweepOnOneAndTwoThreads(const sim::Scenario& base, sim::SweepOptions o) {
  o.threads = 1;
  sim::SweepResult one = sim::runSweep(base, o);
  o.threads = 2;
  return {std::move(one), sim::runSweep(base, o)};
}

}  // namespace setik::test_support
