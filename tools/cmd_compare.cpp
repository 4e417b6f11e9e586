// setik compare SCENARIO... --out DIR [--seed N] [--sweep-runs N] — every controller kind
// (setik, setik_paper, servo_slowdown, no_avoidance) on the same scenarios and seeds (library:
// setik/studies/compare.hpp). Writes DIR/compare.json, DIR/compare.md, DIR/<scenario>.csv (the
// figure's time series) and DIR/compare.png (python/plot_compare.py).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "commands.hpp"
#include "figures.hpp"
#include "run_outputs.hpp"
#include "setik/error.hpp"
#include "setik/studies/compare.hpp"
#include "setik/sim/scenario_loader.hpp"

namespace setik::cli {

namespace {

struct CompareArgs {
  std::vector<std::string> scenarios, kinds;
  std::string out;
  std::uint64_t seed = 0;
  bool has_seed = false;
  int sweep_runs = 0, threads = 2;
  double sweep_duration_s = 0.0;
  bool no_plots = false, quiet = false;
};

void writeFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f) throw Error(path.string(), "", "cannot be written");
}

void runCompareCommand(const CompareArgs& args) {
  namespace fs = std::filesystem;
  std::vector<sim::Scenario> scenarios;
  for (const std::string& path : args.scenarios) scenarios.push_back(sim::loadScenario(path));
  sim::CompareOptions opt;
  if (!args.kinds.empty()) {
    opt.kinds.clear();
    for (const std::string& k : args.kinds) opt.kinds.push_back(parseControllerKind(k, "compare", "--kinds"));
  }
  if (args.has_seed) opt.seed = args.seed;
  opt.sweep_runs = args.sweep_runs;
  opt.sweep.threads = args.threads;
  if (opt.sweep_runs > 0) {
    opt.sweep.runs = opt.sweep_runs;
    opt.sweep.duration_s = args.sweep_duration_s;
    opt.sweep.validate();
  }
  makeOutputDirectory(args.out);
  const sim::CompareResult res = sim::runCompare(scenarios, opt, [&](const std::string& name, ControllerKind k) {
    if (!args.quiet) std::fprintf(stderr, "setik compare: %s with %s\n", name.c_str(), toString(k));
  });
  const fs::path out(args.out);
  writeFile(out / "compare.json", res.toJson() + "\n");
  writeFile(out / "compare.md", res.toMarkdown());
  for (std::size_t i = 0; i < res.scenarios.size(); ++i)
    writeFile(out / (res.scenarios[i].name + ".csv"), res.seriesCsv(i));
  std::fputs(res.toMarkdown().c_str(), stdout);
  if (!args.no_plots && !writeFigures(plotScriptBeside("plot_compare.py"), out.string())) return;
  std::printf("\noutputs in %s\n", out.string().c_str());
}

}  // namespace

void addCompare(CLI::App& app) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* cmd = app.add_subcommand("compare", "Run every controller kind (setik, setik_paper, servo_slowdown, "
                                                "no_avoidance) on the same scenarios and seeds, side by side");
  cmd->add_option("scenarios", args->scenarios, "scenario YAML files")->required();
  cmd->add_option("--out", args->out, "output directory (created)")->required();
  cmd->add_option("--seed", args->seed, "seed of every run (default: each scenario's own)")
      ->each([args](const std::string&) { args->has_seed = true; });
  cmd->add_option("--sweep-runs", args->sweep_runs, "also a randomized sweep of N runs per kind (0: none)")
      ->default_val(0)
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--sweep-duration", args->sweep_duration_s,
                  "simulated seconds per sweep run (0 = each variant's timeline end + 2 s)")
      ->default_val(0.0)
      ->check(CLI::Range(0.0, 36000.0));
  cmd->add_option("--threads", args->threads, "sweep runs in parallel")->default_val(2);
  cmd->add_option("--kinds", args->kinds, "controller kinds to run, comma-separated (default: all)")->delimiter(',');
  cmd->add_flag("--no-plots", args->no_plots, "skip the matplotlib figure");
  cmd->add_flag("--quiet", args->quiet, "no progress output");
  cmd->callback([args] { runCompareCommand(*args); });
}

}  // namespace setik::cli
