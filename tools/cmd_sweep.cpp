// setik sweep SCENARIO.yaml --runs N --seed S --out DIR [--shard I/N] — randomized closed-loop
// variants of a scenario (library: setik/studies/sweep.hpp); with --shard only shard I's block of
// the runs. setik sweep merge DIR... --out DIR — the whole sweep from its shards
// (setik/studies/sweep_merge.hpp). Both write DIR/sweep.json and DIR/min_distance_vs_speed.png
// (python/plot_sweep.py). Exit 1 when a run violated a physical limit or produced a non-finite
// command.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "commands.hpp"
#include "figures.hpp"
#include "run_outputs.hpp"
#include "setik/error.hpp"
#include "setik/sim/scenario_loader.hpp"
#include "setik/studies/sweep.hpp"
#include "setik/studies/sweep_merge.hpp"

namespace setik::cli {

namespace {

namespace fs = std::filesystem;

struct SweepArgs {
  std::string scenario, out, shard;
  sim::SweepOptions options;
  bool no_plots = false, quiet = false;
  bool without_occlusion = false;  // --cell-without-occlusion
  bool speed_given = false;        // --min-speed or --max-speed on the command line
};

struct MergeArgs {
  std::vector<std::string> parts;
  std::string out;
  bool no_plots = false;
};

// "I/N" → options.shard_index, options.shard_count (range checks: SweepOptions::validate).
void parseShard(const std::string& text, sim::SweepOptions& o) {
  int i = 0, n = 0;
  char slash = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d %c %d %c", &i, &slash, &n, &extra) != 3 || slash != '/')
    throw Error("sweep", "--shard", "expected I/N (shard I of N, 0 <= I < N), got '" + text + "'");
  o.shard_index = i;
  o.shard_count = n;
}

// Writes DIR/sweep.json, prints the summary, draws the figure; sets the exit code.
void writeOutputs(const sim::SweepResult& res, const std::string& out_dir, const std::string& how, bool no_plots) {
  const fs::path out(out_dir);
  {
    std::ofstream f(out / "sweep.json");
    f << res.toJson() << "\n";
    if (!f) throw Error((out / "sweep.json").string(), "", "cannot be written");
  }
  const sim::SweepOptions& o = res.options;
  if (o.cell.enabled)
    std::printf("%s: %d runs in a randomized cell (body speeds %.2f..%.2f m/s) %s\n", res.scenario.c_str(), res.runs,
                o.cell.body_speed_min_mps, o.cell.body_speed_max_mps, how.c_str());
  else
    std::printf("%s: %d runs (speeds %.2f..%.2f m/s) %s\n", res.scenario.c_str(), res.runs, o.min_speed_mps,
                o.max_speed_mps, how.c_str());
  std::printf("  judge: %d runs violated, %d with robot-caused protective breaches; non-finite: %d runs\n",
              res.violations, res.breached, res.non_finite);
  std::printf("  min arm-person separation %.3f m; %.1f s below the protective distance in all (%ld person-caused steps)\n",
              res.judge.min_separation_m, res.judge.time_below_protective_s, res.judge.person_caused);
  std::printf("  control points: min distance perceived %.3f m, true %.3f m\n", res.min_distance_m,
              res.min_true_distance_m);
  if (o.cell.enabled) {
    const sim::CellTotals& c = res.cell;
    std::printf("  randomized cell: %d runs with two cameras, %d with two people, %d camera poses redrawn; occlusion "
                "map %s\n",
                c.two_camera_runs, c.two_people_runs, c.camera_redraws, o.cell.occlusion ? "on" : "OFF");
    std::printf("  time below the protective distance per run: median %.2f s, p90 %.2f s, p99 %.2f s, max %.2f s\n",
                c.time_below_protective_s.p50, c.time_below_protective_s.p90, c.time_below_protective_s.p99,
                c.time_below_protective_s.max);
    std::printf("  min separation per run: min %.3f m, p10 %.3f m, median %.3f m; stopped per run: median %.2f s, max "
                "%.2f s\n",
                c.min_separation_m.min, c.min_separation_m.p10, c.min_separation_m.p50, c.time_stopped_s.p50,
                c.time_stopped_s.max);
    std::printf("  waypoint visits reached %ld of %ld started (%d runs reached all theirs)\n", c.waypoints_reached,
                c.waypoints_started, c.runs_all_waypoints);
  }
  if (std::isnan(res.first_violation_speed_mps)) std::printf("  no run violated\n");
  else std::printf("  slowest violating run: %.3f m/s\n", res.first_violation_speed_mps);
  for (const auto& r : res.per_run)
    if (!r.error.empty()) std::fprintf(stderr, "setik: run %d failed: %s\n", r.index, r.error.c_str());

  if (!no_plots && !writeFigures(plotScriptBeside("plot_sweep.py"), out.string())) return;
  std::printf("  outputs in %s\n", out.string().c_str());
  if (res.violations > 0 || res.non_finite > 0) exitCode() = kExitFailure;
}

void runSweepCommand(SweepArgs args) {
  if (args.scenario.empty()) throw Error("sweep", "SCENARIO", "required (or: setik sweep merge DIR... --out DIR)");
  if (args.out.empty()) throw Error("sweep", "--out", "required");
  if (!args.shard.empty()) parseShard(args.shard, args.options);
  if (args.without_occlusion && !args.options.cell.enabled)
    throw Error("sweep", "--cell-without-occlusion", "only with --cell");
  if (args.options.cell.enabled && args.speed_given)
    throw Error("sweep", "--max-speed",
                "with --cell the people's body speeds are drawn in the cell's range (0.1-1.6 m/s, hands <= 2.0 m/s); "
                "--min-speed and --max-speed set the scenario's own variants");
  if (args.without_occlusion) args.options.cell.occlusion = false;
  const sim::Scenario base = sim::loadScenario(args.scenario);
  printScenarioWarnings(base);
  args.options.validate();
  makeOutputDirectory(args.out);
  const bool tty = isatty(STDERR_FILENO) != 0;
  int last = -1;
  const sim::SweepResult res = sim::runSweep(base, args.options, [&](int done, int total) {
    if (args.quiet) return;
    const int pct = 100 * done / total;
    if (!tty && pct / 10 == last / 10 && done != total) return;
    last = pct;
    std::fprintf(stderr, tty ? "\rsetik sweep: %d / %d runs" : "setik sweep: %d / %d runs\n", done, total);
    std::fflush(stderr);
  });
  if (!args.quiet && tty) std::fputc('\n', stderr);
  char how[160];
  std::snprintf(how, sizeof how, "in %.1f s on %d threads", res.wall_time_s, args.options.threads);
  std::string what = how;
  if (args.options.shard_count > 1) {
    const sim::IndexRange r = sim::shardRange(args.options.runs, args.options.shard_index, args.options.shard_count);
    what = "of " + std::to_string(args.options.runs) + " (shard " + std::to_string(args.options.shard_index) + "/" +
           std::to_string(args.options.shard_count) + ": runs " + std::to_string(r.first) + ".." +
           std::to_string(r.end - 1) + ") " + what;
  }
  writeOutputs(res, args.out, what, args.no_plots);
}

// A part is a directory holding sweep.json, or the sweep.json file itself.
void runMergeCommand(const MergeArgs& args) {
  std::vector<sim::SweepResult> parts;
  std::vector<std::string> sources;
  for (const std::string& p : args.parts) {
    if (!fs::exists(p)) throw Error(p, "", "no such directory or file (give a shard's --out directory)");
    const fs::path file = fs::is_directory(p) ? fs::path(p) / "sweep.json" : fs::path(p);
    std::ifstream f(file);
    if (!fs::is_regular_file(file) || !f) throw Error(file.string(), "", "cannot be read (not a sweep output directory?)");
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    parts.push_back(sim::sweepResultFromJson(text, file.string()));
    sources.push_back(file.string());
  }
  const sim::SweepResult res = sim::mergeSweeps(parts, sources);
  makeOutputDirectory(args.out);
  writeOutputs(res, args.out, "merged from " + std::to_string(parts.size()) + " results", args.no_plots);
}
}  // namespace

void addSweep(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand("sweep", "Run randomized variants of a scenario (people's paths and speeds, "
                                              "targets, camera noise) and report physical-limit violations");
  // Not ->required(): `setik sweep merge ...` has neither (checked in runSweepCommand).
  cmd->add_option("scenario", args->scenario, "scenario YAML file (with people)");
  cmd->add_option("--out", args->out, "output directory (created)");
  cmd->add_option("--runs", args->options.runs, "number of variants")->default_val(100);
  cmd->add_option("--seed", args->options.seed, "sweep seed (run i is a function of (seed, i))")->default_val(1);
  auto* max_speed =
      cmd->add_option("--max-speed", args->options.max_speed_mps, "maximum approach speed [m/s]")->default_val(0.5);
  auto* min_speed =
      cmd->add_option("--min-speed", args->options.min_speed_mps, "minimum approach speed [m/s]")->default_val(0.1);
  cmd->add_option("--duration", args->options.duration_s, "simulated seconds per run (0 = automatic)")->default_val(0.0);
  cmd->add_option("--threads", args->options.threads, "runs in parallel")->default_val(2);
  cmd->add_flag("--every-motion-at-speed", args->options.every_motion_at_speed,
                "every scripted motion at the approach speed (default: the script's speed ratios kept)");
  cmd->add_flag("--cell", args->options.cell.enabled,
                "randomized cell: every run also draws 1-2 cameras anywhere on a shell around the arm (1.5-3.5 m, "
                "0.3-2.2 m high; latency 33-100 ms, calibration error <= 5 mm / 0.25 deg), 1-2 people from any "
                "direction at 0.1-1.6 m/s (hands <= 2.0 m/s), the occlusion map on");
  cmd->add_flag("--cell-without-occlusion", args->without_occlusion,
                "with --cell: the occlusion map off (to measure its cost and what it buys; unsafe with a camera "
                "behind the arm)");
  cmd->add_flag("--no-plots", args->no_plots, "skip the matplotlib figure");
  cmd->add_flag("--quiet", args->quiet, "no progress output");
  cmd->add_option("--shard", args->shard,
                  "run only shard I of N (I/N, 0 <= I < N: consecutive blocks of the run indices; "
                  "same variants and seeds as the whole sweep); merge with `setik sweep merge`");

  auto margs = std::make_shared<MergeArgs>();
  CLI::App* merge = cmd->add_subcommand("merge", "Merge the results of a sweep's shards (--shard I/N) into the "
                                                 "whole sweep's sweep.json and figure");
  merge->add_option("parts", margs->parts, "shard output directories (or their sweep.json files)")->required();
  merge->add_option("--out", margs->out, "output directory (created)")->required();
  merge->add_flag("--no-plots", margs->no_plots, "skip the matplotlib figure");
  merge->callback([margs] { runMergeCommand(*margs); });
  cmd->require_subcommand(0, 1);
  cmd->callback([args, merge, min_speed, max_speed] {
    args->speed_given = min_speed->count() > 0 || max_speed->count() > 0;
    if (!merge->parsed()) runSweepCommand(*args);
  });
}

}  // namespace setik::cli
