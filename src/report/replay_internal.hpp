#pragma once
// What the files of the replay page share (replay_writer.cpp: the page; replay_scene.cpp: the
// static scene; replay_tracks.cpp: what changes over the run): the page data's Builder, the
// log's view, and the JSON of numbers, vectors, poses, shapes and names. Private to src/report.
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "setik/error.hpp"
#include "setik/numeric.hpp"
#include "setik/report/replay_writer.hpp"
#include "setik/sim/log_columns.hpp"

namespace setik::sim::replay_detail {

using nlohmann::json;

constexpr const char* kSource = "replay";

// Static geometry is written to 0.01 mm: enough for a drawing, and short in the JSON.
inline double rounded(double v) { return std::round(v * 1e5) / 1e5; }
inline json num(double v) { return std::isfinite(v) ? json(rounded(v)) : json(nullptr); }
inline json vec(const Eigen::Vector3d& v) { return {num(v.x()), num(v.y()), num(v.z())}; }
// Pose as [x, y, z, qx, qy, qz, qw] (three.js's quaternion order).
inline json pose(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.rotation());
  return {num(X.translation().x()), num(X.translation().y()), num(X.translation().z()),
          num(q.x()), num(q.y()), num(q.z()), num(q.w())};
}

// A shape as the page draws it: its type and dimensions (shapeJson), and with its pose in its
// parent frame (bodyJson); a mesh as its bounding box. Defined in replay_scene.cpp.
json shapeJson(const Shape& s);
json bodyJson(const Shape& s);

// Names on screen are shorter without the robot's prefix ("j2s7s300_joint_4" -> "joint_4").
inline std::string label(std::string name, const std::string& robot) {
  if (robot.empty()) return name;
  const std::string prefix = robot + "_";
  for (std::size_t at; (at = name.find(prefix)) != std::string::npos;) name.erase(at, prefix.size());
  return name;
}

// The log's columns by name, and its time base (rows evenly spaced from t0 by dt).
class LogView {
 public:
  LogView(const RunLog& log, double fallback_dt) : log_(log) {
    if (log.numRows() == 0) throw Error(kSource, "log", "has no rows");
    const int t = required(log_column::kTime);
    rows_ = static_cast<long>(log.numRows());
    t0_ = log.at(0, t);
    dt_ = rows_ > 1 ? (log.at(static_cast<std::size_t>(rows_ - 1), t) - t0_) / static_cast<double>(rows_ - 1)
                    : fallback_dt;
    if (!std::isfinite(t0_) || !(dt_ > 0.0) || !std::isfinite(dt_))
      throw Error(kSource, std::string(log_column::kTime), "must be finite and increasing");
    for (long i = 0; i < rows_; ++i)
      if (!(std::abs(time(i) - at(i, t)) <= 1e-6 + 1e-3 * dt_))
        throw Error(kSource, std::string(log_column::kTime), "rows are not evenly spaced in time (row " + std::to_string(i) + ")");
  }
  int column(std::string_view name) const { return log_.column(name); }
  int required(std::string_view name) const {
    const int c = log_.column(name);
    if (c < 0) throw Error(kSource, std::string(name), "missing column in the log");
    return c;
  }
  double at(long row, int col) const { return log_.at(static_cast<std::size_t>(row), col); }
  long rows() const { return rows_; }
  double t0() const { return t0_; }
  double dt() const { return dt_; }
  double time(long row) const { return t0_ + static_cast<double>(row) * dt_; }

 private:
  const RunLog& log_;
  long rows_ = 0;
  double t0_ = 0.0, dt_ = 0.0;
};

// The page's data, part by part: build() calls the parts in a fixed order, each adding its keys
// to `data`; later parts read what earlier ones gathered (scene() and walls() the tip's path
// from arm(), walls() and controlPoints() the task slots numbered by tasks(), view() the points
// of arm() and people()). The scene's parts are defined in replay_scene.cpp, the tracks' in
// replay_tracks.cpp, the constructor and build() in replay_writer.cpp.
struct Builder {
  const Scenario& sc;
  const RunSummary& summary;
  const ReplayOptions& opt;
  LogView log;
  long stride = 1;    // rows between the tracks' grid points
  long max_gap = 1;   // rows between keys at most
  json data;
  std::vector<Eigen::Vector3d> arm_points;     // link origins over the run (default view)
  std::vector<Eigen::Vector3d> people_points;  // people's shape centres (default view)
  std::vector<Eigen::Vector3d> tip_points;     // the tip over the run (walls, planes)
  std::vector<std::string> task_names;         // index = position in data["tasks"]

  Builder(const Scenario& s, const RunLog& l, const RunSummary& sum, const ReplayOptions& o);

  // Tracks (replay_tracks.cpp).
  std::vector<double> tolerances(int positions, int quaternions = 0) const;
  void arm();
  void people();
  void tasks();
  const TaskActivity* activity(const std::string& name) const;
  int taskSlot(const std::string& name) const;
  void controlPoints();
  void judge();

  // The scene (replay_scene.cpp).
  Eigen::Vector3d sceneCentre() const;
  void scene();
  void walls();
  void view();

  json build();
};

}  // namespace setik::sim::replay_detail
