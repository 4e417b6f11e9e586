// sweep.json: SweepResult::toJson and its reader sweepResultFromJson. Every field of a per-run
// record is written, and read back exactly (nlohmann writes the shortest text that parses back
// to the same double), so a merge of shard files reproduces the whole sweep's records.
#include <nlohmann/json.hpp>

#include "setik/error.hpp"
#include "setik/studies/sweep.hpp"
#include "setik/studies/sweep_merge.hpp"
#include "setik/yaml/field_json.hpp"

namespace setik::sim {

namespace {

using nlohmann::json;

json percentilesJson(const Percentiles& p) {
  return json{{"min", p.min}, {"p1", p.p1}, {"p10", p.p10}, {"p50", p.p50},
              {"p90", p.p90}, {"p99", p.p99}, {"max", p.max}};
}

json cellTotalsJson(const CellTotals& t) {
  return json{{"runs", t.runs},
              {"two_camera_runs", t.two_camera_runs},
              {"two_people_runs", t.two_people_runs},
              {"camera_redraws", t.camera_redraws},
              {"time_below_protective_s", percentilesJson(t.time_below_protective_s)},
              {"min_separation_m", percentilesJson(t.min_separation_m)},
              {"time_stopped_s", percentilesJson(t.time_stopped_s)},
              {"peak_body_speed_mps", percentilesJson(t.peak_body_speed_mps)},
              {"waypoints_reached", t.waypoints_reached},
              {"waypoints_started", t.waypoints_started},
              {"runs_all_waypoints", t.runs_all_waypoints}};
}

}  // namespace

std::string SweepResult::toJson() const {
  json j;
  j["scenario"] = scenario;
  j["scenario_digest"] = scenario_digest;
  j["runs"] = runs;
  j["violations"] = violations;
  j["non_finite"] = non_finite;
  j["min_distance_m"] = jsonNumber(min_distance_m);
  j["min_true_distance_m"] = jsonNumber(min_true_distance_m);
  j["breached"] = breached;
  j["judge"] = fieldsJson(judge, false);
  j["first_violation_speed_mps"] = jsonNumber(first_violation_speed_mps);
  j["wall_time_s"] = wall_time_s;
  json& o = j["options"] = fieldsJson(options);
  o["threads"] = options.threads;
  if (options.cell.enabled) {
    o["cell"] = fieldsJson(options.cell);
    j["cell"] = cellTotalsJson(cell);
  }
  if (options.shard_count > 1) {
    const IndexRange r = shardRange(options.runs, options.shard_index, options.shard_count);
    j["shard"] = {{"index", options.shard_index}, {"count", options.shard_count}, {"first", r.first}, {"end", r.end}};
  }
  if (!merged_from.empty()) {
    json& m = j["merged_from"] = json::array();
    for (const auto& p : merged_from)
      m.push_back({{"source", p.source},
                   {"shard_index", p.shard_index},
                   {"shard_count", p.shard_count},
                   {"runs", p.runs},
                   {"wall_time_s", p.wall_time_s}});
  }
  j["per_run"] = json::array();
  for (const auto& r : per_run) {
    json& run = j["per_run"].emplace_back(fieldsJson(r));
    run["judge"] = fieldsJson(r.judge);
    run["violated"] = r.violated();
    if (options.cell.enabled) {
      run["cell"] = fieldsJson(r.cell);
      json& reasons = run["stop_reason_steps"] = json::object();
      for (int b = 0; b < safety_reason::kNumSafetyReasons; ++b)
        if (r.stop_reason_steps[static_cast<std::size_t>(b)] != 0)
          reasons[safetyReasonName(b)] = r.stop_reason_steps[static_cast<std::size_t>(b)];
    }
  }
  return j.dump(2);
}

std::string sweepOptionDifference(const SweepOptions& a, const SweepOptions& b) {
  if (const std::string d = firstDifference(a, b); !d.empty()) return d;
  if (a.cell.enabled != b.cell.enabled) return "cell";
  if (a.cell.enabled)
    if (const std::string d = firstDifference(a.cell, b.cell); !d.empty()) return "cell." + d;
  return "";
}

SweepResult sweepResultFromJson(const std::string& text, const std::string& source) {
  const JsonReader in(source);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    in.fail("", std::string("not valid JSON: ") + e.what());
  }
  SweepResult res;
  res.scenario = in.string(j, "", "scenario");
  res.scenario_digest = in.string(j, "", "scenario_digest");
  res.wall_time_s = in.number(j, "", "wall_time_s");
  const json& o = in.at(j, "", "options");
  SweepOptions& opt = res.options;
  in.fields(o, "options", opt);
  opt.threads = in.integer<int>(o, "options", "threads");
  if (o.is_object() && o.contains("cell")) {  // a randomized-cell sweep
    const json& c = o["cell"];
    opt.cell.enabled = true;
    in.fields(c, "options.cell", opt.cell);
  }
  if (j.contains("shard")) {
    const json& s = j["shard"];
    opt.shard_index = in.integer<int>(s, "shard", "index");
    opt.shard_count = in.integer<int>(s, "shard", "count");
  }
  try {
    opt.validate();
  } catch (const Error& e) {
    in.fail("options", e.what());
  }
  const json& runs = in.at(j, "", "per_run");
  if (!runs.is_array()) in.fail("per_run", "must be an array");
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const json& r = runs[k];
    const std::string path = "per_run[" + std::to_string(k) + "]";
    SweepRun run;
    in.fields(r, path, run);
    in.field(r, path, "judge", run.judge);
    if (opt.cell.enabled) {
      in.field(r, path, "cell", run.cell);
      const json& reasons = in.at(r, path, "stop_reason_steps");
      if (!reasons.is_object()) in.fail(path + ".stop_reason_steps", "must be a JSON object");
      for (const auto& [name, steps] : reasons.items()) {
        int bit = 0;
        while (bit < safety_reason::kNumSafetyReasons && name != safetyReasonName(bit)) ++bit;
        if (bit == safety_reason::kNumSafetyReasons)
          in.fail(path + ".stop_reason_steps." + name, "is not a supervisor reason");
        run.stop_reason_steps[static_cast<std::size_t>(bit)] = in.integer<long>(reasons, path + ".stop_reason_steps", name);
      }
    }
    if (in.boolean(r, path, "violated") != run.violated())
      in.fail(path + ".violated", "disagrees with the run's judge counts and error");
    res.per_run.push_back(std::move(run));
  }
  res.summarize();
  return res;
}

}  // namespace setik::sim
