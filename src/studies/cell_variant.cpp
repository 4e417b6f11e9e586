#include "setik/studies/cell_variant.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "setik/error.hpp"
#include "setik/kinematics.hpp"
#include "setik/numeric.hpp"
#include "setik/sim/perception_timeout.hpp"
#include "setik/sim/scenario_loader.hpp"
#include "setik/studies/sweep.hpp"
#include "script_transform.hpp"

namespace setik::sim {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;


// One random stream of run `index`: cameras, people and the rest draw from separate streams, so
// that a camera pose drawn again does not change the people drawn.
class Stream {
 public:
  Stream(std::uint64_t seed, int index, std::uint64_t stream)
      : rng_(splitmix64(splitmix64(splitmix64(seed ^ 0xC311C311C311C311ull) ^ stream) ^ static_cast<std::uint64_t>(index))) {}
  double uniform(double a, double b) { return a + (b - a) * u01_(rng_); }
  bool chance(double p) { return u01_(rng_) < p; }
  // Uniform on the unit sphere (z uniform in [-1, 1], azimuth uniform).
  Eigen::Vector3d unitVector() {
    const double z = uniform(-1.0, 1.0), phi = uniform(0.0, 2.0 * std::numbers::pi);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    return {r * std::cos(phi), r * std::sin(phi), z};
  }

 private:
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> u01_{0.0, 1.0};
};

// atan2(y, x) in degrees, in [0, 360).
double azimuthDeg(double x, double y) {
  double a = std::atan2(y, x) / kDeg;
  if (a < 0.0) a += 360.0;
  return a >= 360.0 ? 0.0 : a;
}

struct Peaks {
  double body_mps = 0.0, hand_mps = 0.0;  // feet centre; the faster hand
};

// Peak speeds of a person's scripted feet centre and hands over [t0, t1], from n chords.
Peaks samplePeaks(const Person& p, double t0, double t1, int n) {
  Peaks k;
  PersonPose prev = p.poseAt(t0);
  const double h = (t1 - t0) / n;
  if (!(h > 0.0)) return k;
  for (int j = 1; j <= n; ++j) {
    const PersonPose q = p.poseAt(t0 + (t1 - t0) * j / n);
    k.body_mps = std::max(k.body_mps, (q.position_B - prev.position_B).norm() / h);
    k.hand_mps = std::max({k.hand_mps, (q.p_left_hand_B - prev.p_left_hand_B).norm() / h,
                           (q.p_right_hand_B - prev.p_right_hand_B).norm() / h});
    prev = q;
  }
  return k;
}

struct Retimed {
  Person person;
  double t_end_s = 0.0;  // the warped script's last key time
  bool moves = false;
};

// The person's script rotated by theta about B's z axis, shifted, and re-timed (see the header):
// feet-centre peak at v_body, hands at most hand_max, lead-in `lead`, later idle at most max_idle.
Retimed retime(const Person& src, const std::string& name, double theta, const Eigen::Vector2d& shift, double v_body,
               double hand_max, double lead, double max_idle) {
  const PersonScript& s = src.script();
  std::vector<double> keys{0.0};
  detail::addKeyTimes(s, keys);
  constexpr int kSub = 100;  // chords per segment for its peak speeds
  std::vector<Peaks> seg;
  Peaks peak;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    seg.push_back(samplePeaks(src, keys[i], keys[i + 1], kSub));
    peak.body_mps = std::max(peak.body_mps, seg.back().body_mps);
    peak.hand_mps = std::max(peak.hand_mps, seg.back().hand_mps);
  }
  constexpr double kStill = 1e-6;  // [m/s]
  // Time stretch of every moving segment (new duration = old · k): the feet centre at v_body,
  // or, for a script whose feet never move, the hands.
  const double k = peak.body_mps > kStill ? peak.body_mps / v_body : peak.hand_mps / v_body;
  std::vector<double> mapped{0.0};
  bool moved = false;
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    const double dur = keys[i + 1] - keys[i];
    double dur_new;
    if (seg[i].body_mps > kStill || seg[i].hand_mps > kStill) {
      dur_new = dur * std::max(k, seg[i].hand_mps / hand_max);
      moved = true;
    } else {
      dur_new = moved ? std::min(dur, max_idle) : lead;
    }
    mapped.push_back(mapped.back() + dur_new);
  }
  const std::function<double(double)> warp = detail::piecewiseLinearWarp(keys, mapped);
  return {Person(name, src.dimensions(), src.groundZ(), detail::transformedScript(s, warp, theta, shift),
                 src.reflectivity()),
          mapped.back(), moved};
}

}  // namespace

double CellDraw::approachSpeedMps() const {
  double v = 0.0;
  for (const auto& p : people) v = std::max(v, p.peak_body_speed_mps);
  return v;
}

Eigen::Vector3d workspaceCentre(const Scenario& s) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  auto add = [&](const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  Kinematics kin(s.model);
  kin.update(s.q0);
  for (const auto& cp : s.controller.control_points) add(kin.X_B_link(cp.link_index) * cp.p_link);
  if (s.goal.kind == GoalSpec::Kind::Waypoints)
    for (const auto& w : s.goal.waypoints_B) add(w);
  if (s.goal.kind == GoalSpec::Kind::Fixed) add(s.goal.p_B_fixed);
  if (!(lo.array() <= hi.array()).all()) add(kin.X_B_tip().translation());  // no control points, no goal
  return 0.5 * (lo + hi);
}

Scenario makeCellVariant(const Scenario& base, const SweepOptions& o, int index, CellDraw* draw_out) {
  const CellOptions& c = o.cell;
  const std::string where = "run " + std::to_string(index);
  if (base.people.empty()) throw Error(base.source, "people", "a sweep varies the people: the scenario has none");
  if (base.cameras.empty())
    throw Error(base.source, "cameras", "the randomized cell (--cell) copies the scenario's camera: it has none");
  Stream cams(o.seed, index, 1), folk(o.seed, index, 2), rest(o.seed, index, 3);
  CellDraw draw;
  draw.occlusion = c.occlusion;

  Scenario sc = base;
  sc.seed = splitmix64(o.seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(index) + 1);  // as every variant
  const double noise_scale = rest.uniform(o.noise_scale_min, o.noise_scale_max);
  for (auto& wp : sc.goal.waypoints_B)
    for (int a = 0; a < 3; ++a) wp[a] += rest.uniform(-o.target_jitter_m, o.target_jitter_m);
  for (int a = 0; a < 3; ++a) sc.goal.p_B_fixed[a] += rest.uniform(-o.target_jitter_m, o.target_jitter_m);
  const Eigen::Vector2d shift = Eigen::Vector2d(rest.uniform(-1, 1), rest.uniform(-1, 1)) * o.path_shift_m;

  // People.
  const int n_people = folk.chance(c.two_people_probability) ? 2 : 1;
  sc.people.clear();
  double t_end = 0.0, first_rotation = 0.0;
  bool anyone_moves = false;
  for (int k = 0; k < n_people; ++k) {
    const Person& src = base.people[static_cast<std::size_t>(k) % base.people.size()];
    CellPerson cp;
    const double sep = c.second_person_min_separation_deg;
    cp.rotation_deg = k == 0 ? folk.uniform(0.0, 360.0) : std::fmod(first_rotation + folk.uniform(sep, 360.0 - sep), 360.0);
    if (k == 0) first_rotation = cp.rotation_deg;
    cp.body_speed_mps = folk.uniform(c.body_speed_min_mps, c.body_speed_max_mps);
    cp.lead_s = folk.uniform(o.lead_min_s, o.lead_max_s);
    const std::string name = k < static_cast<int>(base.people.size()) ? src.name() : src.name() + "_" + std::to_string(k + 1);
    Retimed r = retime(src, name, cp.rotation_deg * kDeg, shift, cp.body_speed_mps, c.hand_speed_max_mps, cp.lead_s,
                       o.max_idle_s);
    anyone_moves = anyone_moves || r.moves;
    t_end = std::max(t_end, r.t_end_s);
    const PersonPose p0 = r.person.poseAt(0.0);
    cp.start_azimuth_deg = azimuthDeg(p0.position_B.x(), p0.position_B.y());
    sc.people.push_back(std::move(r.person));
    draw.people.push_back(cp);
  }
  if (!anyone_moves) throw Error(base.source, "people", "nobody moves: nothing to sweep");
  sc.duration_s = o.duration_s > 0 ? o.duration_s : std::min(base.duration_s, t_end + 2.0);
  for (std::size_t k = 0; k < sc.people.size(); ++k) {
    const Peaks pk = samplePeaks(sc.people[k], 0.0, sc.duration_s, std::max(1, static_cast<int>(std::lround(sc.duration_s / 0.01))));
    draw.people[k].peak_body_speed_mps = pk.body_mps;
    draw.people[k].peak_hand_speed_mps = pk.hand_mps;
  }

  // Cameras.
  const int n_cameras = cams.chance(c.two_cameras_probability) ? 2 : 1;
  const Eigen::Vector3d centre = workspaceCentre(base);
  sc.cameras.clear();
  for (int k = 0; k < n_cameras; ++k) {
    SimulatedCameraConfig cam = base.cameras[static_cast<std::size_t>(k) % base.cameras.size()];
    cam.name = "cell_camera_" + std::to_string(k);
    cam.noise.sigma_at_1m_m *= noise_scale;
    CellCamera cc;
    cc.latency_s = cams.uniform(c.latency_min_s, c.latency_max_s);
    cam.latency_s = cc.latency_s;
    bool covered = false;
    std::string refused;
    for (int attempt = 0; attempt <= c.max_camera_redraws && !covered; ++attempt) {
      const double az = cams.uniform(0.0, 360.0);
      const double d = cams.uniform(c.camera_distance_min_m, c.camera_distance_max_m);
      const double h = cams.uniform(c.camera_height_min_m, c.camera_height_max_m);
      Eigen::Vector3d target = centre;
      for (int a = 0; a < 3; ++a) target[a] += cams.uniform(-c.camera_target_jitter_m, c.camera_target_jitter_m);
      cc.p_B_eye = Eigen::Vector3d(d * std::cos(az * kDeg), d * std::sin(az * kDeg), h);
      cc.p_B_target = target;
      cc.azimuth_deg = azimuthDeg(cc.p_B_eye.x(), cc.p_B_eye.y());
      cc.distance_m = cc.p_B_eye.head<2>().norm();
      cc.height_m = h;
      cam.X_BC = lookAt(cc.p_B_eye, target);
      try {
        requireCameraCoverage(base, {cam}, cam.name);
        covered = true;
      } catch (const Error& e) {
        refused = e.what();
        ++cc.redraws;
      }
    }
    if (!covered)
      throw Error("sweep", "--cell",
                  where + ": camera " + std::to_string(k) + ": none of " + std::to_string(c.max_camera_redraws + 1) +
                      " poses drawn passes the loader's coverage rule; the last: " + refused);
    cc.calibration_translation_m = cams.uniform(0.0, c.calibration_translation_max_m);
    cc.calibration_rotation_deg = cams.uniform(0.0, c.calibration_rotation_max_deg);
    const Eigen::Vector3d t_C = cams.unitVector() * cc.calibration_translation_m;
    const Eigen::Vector3d axis_C = cams.unitVector();
    Eigen::Isometry3d dX = Eigen::Isometry3d::Identity();
    dX.linear() = Eigen::AngleAxisd(cc.calibration_rotation_deg * kDeg, axis_C).toRotationMatrix();
    dX.translation() = t_C;
    cam.X_BC_believed = cam.X_BC * dX;
    cam.validate(base.source, "cell camera " + std::to_string(k));
    sc.cameras.push_back(std::move(cam));
    draw.cameras.push_back(cc);
  }
  // The drawn latencies (up to 100 ms at 30 Hz) age the newest frame beyond the default
  // perception timeout: the timeout grows to let one frame be late, as a user would configure
  // the cell (the loader refuses a timeout at or below the normal age).
  const double frame_period_s = 1.0 / std::max(1e-9, sc.perceptionRateHz());
  sc.safety.supervisor.perception_timeout_s =
      std::max(sc.safety.supervisor.perception_timeout_s, normalFrameAge_s(sc.cameras) + frame_period_s);
  sc.faults.validate(base.source, static_cast<int>(sc.cameras.size()), sc.model->dof());
  sc.perception.occlusion.enabled = c.occlusion;
  if (draw_out) *draw_out = std::move(draw);
  return sc;
}

}  // namespace setik::sim
