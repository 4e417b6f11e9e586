// sweep.json: SweepResult::toJson and its reader sweepResultFromJson. Every field of a per-run
// record is written, and read back exactly (nlohmann writes the shortest text that parses back
// to the same double), so a merge of shard files reproduces the whole sweep's records.
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <limits>
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "setik/error.hpp"
#include "setik/numeric.hpp"
#include "setik/studies/sweep.hpp"
#include "setik/studies/sweep_merge.hpp"
#include "setik/yaml/json_number.hpp"

namespace setik::sim {

namespace {

using nlohmann::json;


// The options that define the variants, by key (threads and the shard are not among them: they
// change who runs a variant, not the variant).
struct DoubleOption {
  const char* key;
  double SweepOptions::*member;
};
constexpr DoubleOption kDoubleOptions[] = {
    {"min_speed_mps", &SweepOptions::min_speed_mps},   {"max_speed_mps", &SweepOptions::max_speed_mps},
    {"duration_s", &SweepOptions::duration_s},         {"lead_min_s", &SweepOptions::lead_min_s},
    {"lead_max_s", &SweepOptions::lead_max_s},         {"max_idle_s", &SweepOptions::max_idle_s},
    {"path_rotation_deg", &SweepOptions::path_rotation_deg}, {"path_shift_m", &SweepOptions::path_shift_m},
    {"target_jitter_m", &SweepOptions::target_jitter_m},     {"noise_scale_min", &SweepOptions::noise_scale_min},
    {"noise_scale_max", &SweepOptions::noise_scale_max},
};

// The randomized cell's options (CellOptions), by key, under options.cell (written only when
// the cell is enabled; a file without it swept the scenario's own variants).
struct CellDouble {
  const char* key;
  double CellOptions::*member;
};
constexpr CellDouble kCellOptions[] = {
    {"two_cameras_probability", &CellOptions::two_cameras_probability},
    {"camera_distance_min_m", &CellOptions::camera_distance_min_m},
    {"camera_distance_max_m", &CellOptions::camera_distance_max_m},
    {"camera_height_min_m", &CellOptions::camera_height_min_m},
    {"camera_height_max_m", &CellOptions::camera_height_max_m},
    {"camera_target_jitter_m", &CellOptions::camera_target_jitter_m},
    {"latency_min_s", &CellOptions::latency_min_s},
    {"latency_max_s", &CellOptions::latency_max_s},
    {"calibration_translation_max_m", &CellOptions::calibration_translation_max_m},
    {"calibration_rotation_max_deg", &CellOptions::calibration_rotation_max_deg},
    {"two_people_probability", &CellOptions::two_people_probability},
    {"body_speed_min_mps", &CellOptions::body_speed_min_mps},
    {"body_speed_max_mps", &CellOptions::body_speed_max_mps},
    {"hand_speed_max_mps", &CellOptions::hand_speed_max_mps},
    {"second_person_min_separation_deg", &CellOptions::second_person_min_separation_deg},
};

// A field of a struct's field list as JSON: a number (non-finite: null), an integer, or a text
// (empty: null).
json fieldJson(double x) { return jsonNumber(x); }
json fieldJson(const std::string& s) { return s.empty() ? json(nullptr) : json(s); }
template <typename Int>
json fieldJson(Int v) requires std::is_integral_v<Int> { return json(v); }

// A judge's fields (JudgeSummary::fields); a sweep's totals leave out those of one run.
json judgeJson(const JudgeSummary& s, bool per_run) {
  json j = json::object();
  JudgeSummary::fields(s, [&](const char* key, const auto& v, bool run_only) {
    if (per_run || !run_only) j[key] = fieldJson(v);
  });
  return j;
}

json vec3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json percentilesJson(const Percentiles& p) {
  return json{{"min", p.min}, {"p1", p.p1}, {"p10", p.p10}, {"p50", p.p50},
              {"p90", p.p90}, {"p99", p.p99}, {"max", p.max}};
}

json cellOptionsJson(const CellOptions& c) {
  json j;
  for (const auto& d : kCellOptions) j[d.key] = c.*d.member;
  j["max_camera_redraws"] = c.max_camera_redraws;
  j["occlusion"] = c.occlusion;
  return j;
}

// A run's drawn cell.
json cellDrawJson(const CellDraw& d) {
  json j;
  j["occlusion"] = d.occlusion;
  json& cams = j["cameras"] = json::array();
  for (const auto& c : d.cameras)
    cams.push_back({{"eye_m", vec3(c.p_B_eye)},
                    {"target_m", vec3(c.p_B_target)},
                    {"azimuth_deg", c.azimuth_deg},
                    {"distance_m", c.distance_m},
                    {"height_m", c.height_m},
                    {"latency_s", c.latency_s},
                    {"calibration_translation_m", c.calibration_translation_m},
                    {"calibration_rotation_deg", c.calibration_rotation_deg},
                    {"redraws", c.redraws}});
  json& people = j["people"] = json::array();
  for (const auto& p : d.people)
    people.push_back({{"rotation_deg", p.rotation_deg},
                      {"start_azimuth_deg", p.start_azimuth_deg},
                      {"body_speed_mps", p.body_speed_mps},
                      {"lead_s", p.lead_s},
                      {"peak_body_speed_mps", p.peak_body_speed_mps},
                      {"peak_hand_speed_mps", p.peak_hand_speed_mps}});
  return j;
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

// Typed access to a parsed sweep.json; errors name the source and the key path.
class Reader {
 public:
  explicit Reader(const std::string& source) : source_(source) {}

  [[noreturn]] void fail(const std::string& field, const std::string& reason) const {
    throw Error(source_, field, reason);
  }
  const json& at(const json& obj, const std::string& path, const std::string& key) const {
    if (!obj.is_object()) fail(path, "must be a JSON object");
    const auto it = obj.find(key);
    if (it == obj.end()) fail(join(path, key), "missing");
    return *it;
  }
  double number(const json& obj, const std::string& path, const std::string& key) const {
    const json& v = at(obj, path, key);
    if (v.is_null()) return kInf;
    if (!v.is_number()) fail(join(path, key), "must be a number or null");
    return v.get<double>();
  }
  template <typename Int>
  Int integer(const json& obj, const std::string& path, const std::string& key) const {
    const json& v = at(obj, path, key);
    if (v.is_number_unsigned()) {  // nlohmann reads every non-negative integer as unsigned
      if (v.get<std::uint64_t>() <= static_cast<std::uint64_t>(std::numeric_limits<Int>::max()))
        return static_cast<Int>(v.get<std::uint64_t>());
    } else if (v.is_number_integer()) {
      if constexpr (std::is_signed_v<Int>)
        if (v.get<std::int64_t>() >= std::numeric_limits<Int>::min()) return static_cast<Int>(v.get<std::int64_t>());
    } else {
      fail(join(path, key), "must be an integer");
    }
    fail(join(path, key), "out of range");
  }
  bool boolean(const json& obj, const std::string& path, const std::string& key) const {
    const json& v = at(obj, path, key);
    if (!v.is_boolean()) fail(join(path, key), "must be true or false");
    return v.get<bool>();
  }
  std::string string(const json& obj, const std::string& path, const std::string& key, bool null_ok = false) const {
    const json& v = at(obj, path, key);
    if (null_ok && v.is_null()) return "";
    if (!v.is_string()) fail(join(path, key), null_ok ? "must be a string or null" : "must be a string");
    return v.get<std::string>();
  }
  // A field of a struct's field list: a number (null: +inf), an integer, or a text (null: "").
  template <typename T>
  void field(const json& obj, const std::string& path, const std::string& key, T& out) const {
    if constexpr (std::is_same_v<T, double>) out = number(obj, path, key);
    else if constexpr (std::is_same_v<T, std::string>) out = string(obj, path, key, true);
    else out = integer<T>(obj, path, key);
  }
  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

 private:
  std::string source_;
};

JudgeSummary readJudge(const Reader& in, const json& obj, const std::string& path, bool per_run) {
  JudgeSummary s;
  JudgeSummary::fields(s, [&](const char* key, auto& v, bool run_only) {
    if (per_run || !run_only) in.field(obj, path, key, v);
  });
  return s;
}

Eigen::Vector3d readVec3(const Reader& in, const json& obj, const std::string& path, const std::string& key) {
  const json& v = in.at(obj, path, key);
  if (!v.is_array() || v.size() != 3) in.fail(Reader::join(path, key), "must be an array of 3 numbers");
  Eigen::Vector3d x;
  for (int a = 0; a < 3; ++a) {
    if (!v[static_cast<std::size_t>(a)].is_number()) in.fail(Reader::join(path, key), "must be an array of 3 numbers");
    x[a] = v[static_cast<std::size_t>(a)].get<double>();
  }
  return x;
}

CellDraw readCellDraw(const Reader& in, const json& obj, const std::string& path) {
  CellDraw d;
  d.occlusion = in.boolean(obj, path, "occlusion");
  const json& cams = in.at(obj, path, "cameras");
  if (!cams.is_array()) in.fail(path + ".cameras", "must be an array");
  for (std::size_t k = 0; k < cams.size(); ++k) {
    const std::string p = path + ".cameras[" + std::to_string(k) + "]";
    const json& c = cams[k];
    CellCamera cc;
    cc.p_B_eye = readVec3(in, c, p, "eye_m");
    cc.p_B_target = readVec3(in, c, p, "target_m");
    cc.azimuth_deg = in.number(c, p, "azimuth_deg");
    cc.distance_m = in.number(c, p, "distance_m");
    cc.height_m = in.number(c, p, "height_m");
    cc.latency_s = in.number(c, p, "latency_s");
    cc.calibration_translation_m = in.number(c, p, "calibration_translation_m");
    cc.calibration_rotation_deg = in.number(c, p, "calibration_rotation_deg");
    cc.redraws = in.integer<int>(c, p, "redraws");
    d.cameras.push_back(cc);
  }
  const json& people = in.at(obj, path, "people");
  if (!people.is_array()) in.fail(path + ".people", "must be an array");
  for (std::size_t k = 0; k < people.size(); ++k) {
    const std::string p = path + ".people[" + std::to_string(k) + "]";
    const json& q = people[k];
    CellPerson cp;
    cp.rotation_deg = in.number(q, p, "rotation_deg");
    cp.start_azimuth_deg = in.number(q, p, "start_azimuth_deg");
    cp.body_speed_mps = in.number(q, p, "body_speed_mps");
    cp.lead_s = in.number(q, p, "lead_s");
    cp.peak_body_speed_mps = in.number(q, p, "peak_body_speed_mps");
    cp.peak_hand_speed_mps = in.number(q, p, "peak_hand_speed_mps");
    d.people.push_back(cp);
  }
  return d;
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
  j["judge"] = judgeJson(judge, false);
  j["first_violation_speed_mps"] = jsonNumber(first_violation_speed_mps);
  j["wall_time_s"] = wall_time_s;
  json& o = j["options"];
  o["runs"] = options.runs;
  o["seed"] = options.seed;
  o["threads"] = options.threads;
  o["every_motion_at_speed"] = options.every_motion_at_speed;
  for (const auto& d : kDoubleOptions) o[d.key] = options.*d.member;
  if (options.cell.enabled) {
    o["cell"] = cellOptionsJson(options.cell);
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
    json& run = j["per_run"].emplace_back(json::object());
    SweepRun::fields(r, [&](const char* key, const auto& v) { run[key] = fieldJson(v); });
    run["judge"] = judgeJson(r.judge, true);
    run["violated"] = r.violated();
    if (options.cell.enabled) {
      run["cell"] = cellDrawJson(r.cell);
      json& reasons = run["stop_reason_steps"] = json::object();
      for (int b = 0; b < safety_reason::kNumSafetyReasons; ++b)
        if (r.stop_reason_steps[static_cast<std::size_t>(b)] != 0)
          reasons[safetyReasonName(b)] = r.stop_reason_steps[static_cast<std::size_t>(b)];
    }
  }
  return j.dump(2);
}

std::string sweepOptionDifference(const SweepOptions& a, const SweepOptions& b) {
  if (a.runs != b.runs) return "runs";
  if (a.seed != b.seed) return "seed";
  if (a.every_motion_at_speed != b.every_motion_at_speed) return "every_motion_at_speed";
  for (const auto& d : kDoubleOptions)
    if (!(a.*d.member == b.*d.member)) return d.key;
  if (a.cell.enabled != b.cell.enabled) return "cell";
  if (a.cell.enabled) {
    for (const auto& d : kCellOptions)
      if (!(a.cell.*d.member == b.cell.*d.member)) return std::string("cell.") + d.key;
    if (a.cell.max_camera_redraws != b.cell.max_camera_redraws) return "cell.max_camera_redraws";
    if (a.cell.occlusion != b.cell.occlusion) return "cell.occlusion";
  }
  return "";
}

SweepResult sweepResultFromJson(const std::string& text, const std::string& source) {
  const Reader in(source);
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
  opt.runs = in.integer<int>(o, "options", "runs");
  opt.seed = in.integer<std::uint64_t>(o, "options", "seed");
  opt.threads = in.integer<int>(o, "options", "threads");
  opt.every_motion_at_speed = in.boolean(o, "options", "every_motion_at_speed");
  for (const auto& d : kDoubleOptions) opt.*d.member = in.number(o, "options", d.key);
  if (o.is_object() && o.contains("cell")) {  // a randomized-cell sweep
    const json& c = o["cell"];
    opt.cell.enabled = true;
    for (const auto& d : kCellOptions) opt.cell.*d.member = in.number(c, "options.cell", d.key);
    opt.cell.max_camera_redraws = in.integer<int>(c, "options.cell", "max_camera_redraws");
    opt.cell.occlusion = in.boolean(c, "options.cell", "occlusion");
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
    SweepRun::fields(run, [&](const char* key, auto& v) { in.field(r, path, key, v); });
    run.judge = readJudge(in, in.at(r, path, "judge"), path + ".judge", true);
    if (opt.cell.enabled) {
      run.cell = readCellDraw(in, in.at(r, path, "cell"), path + ".cell");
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
