// The kinect_v2 camera profile: each time-of-flight effect against an analytic expectation
// (plane geometry, the configured laws), the scenario YAML and validation, determinism and
// allocation, the capture-to-use latency with the self-filter at the capture time's joint
// state, and the self-filter against the arm's own noisy rims and mixed silhouette pixels.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "control_fixtures.hpp"
#include "setik/error.hpp"
#include "setik/sim/scenario_loader.hpp"
#include "setik/sim/simulated_camera.hpp"
#include "setik/sim/simulated_depth_sensor.hpp"
#include "setik/sim/world.hpp"
#include "support/allocation_hooks.hpp"
#include "support/bad_input.hpp"

namespace {

using namespace setik;
using namespace setik::sim;
using test_support::errorOf;
using test_support::replaced;
constexpr double kDeg = std::numbers::pi / 180.0;

// A camera at the origin of B looking along +x (optical z = B's x).
SimulatedCameraConfig kinect(bool noise = true) {
  SimulatedCameraConfig c = SimulatedCameraConfig::fromProfile(CameraProfile::KinectV2);
  c.X_BC = lookAt({0, 0, 0}, {1, 0, 0});
  if (!noise) {
    c.noise.sigma_at_1m_m = 0.0;
    c.noise.quantization_m = 0.0;
  }
  return c;
}

// Statistics of (z − z_ref) over a pixel block, valid pixels only.
struct BlockStats {
  double rms = 0, mean = 0, invalid_fraction = 0;
  int n = 0;
};
BlockStats block(const DepthImage& d, int u0, int v0, int size, double z_ref) {
  BlockStats s;
  double sum = 0, sq = 0;
  int invalid = 0;
  for (int v = v0; v < v0 + size; ++v)
    for (int u = u0; u < u0 + size; ++u) {
      const float z = d.at(u, v);
      if (z <= 0.0f) {
        ++invalid;
        continue;
      }
      sum += z - z_ref;
      sq += (z - z_ref) * (z - z_ref);
      ++s.n;
    }
  s.mean = s.n ? sum / s.n : 0;
  s.rms = s.n ? std::sqrt(sq / s.n) : 0;
  s.invalid_fraction = static_cast<double>(invalid) / (size * size);
  return s;
}

// A wall facing the camera at distance z (B's x = z).
Plane wallAt(double z) { return Plane::fromPointNormal({z, 0, 0}, {-1, 0, 0}); }

TEST(KinectProfile, DefaultsValidationAndYaml) {
  const SimulatedCameraConfig ideal = SimulatedCameraConfig::fromProfile(CameraProfile::Ideal);
  EXPECT_EQ(ideal.latency_s, 0.0);
  EXPECT_FALSE(ideal.noise.tof.enabled());
  const SimulatedCameraConfig k = SimulatedCameraConfig::fromProfile(CameraProfile::KinectV2);
  EXPECT_EQ(k.latency_s, 0.05);
  EXPECT_TRUE(k.noise.tof.enabled());
  EXPECT_EQ(k.noise.tof.multipath_gain, 0.0);  // multipath off by default
  k.validate("test", "cam");

  auto fails_on = [](SimulatedCameraConfig c, const std::string& field) {
    const std::string e = errorOf([&] { c.validate("file.yaml", "cameras[0]"); });
    EXPECT_NE(e.find(field), std::string::npos) << field << ": " << e;
  };
  SimulatedCameraConfig bad = k;
  bad.latency_s = 0.6;
  fails_on(bad, "cameras[0].latency_s");
  bad = k;
  bad.noise.tof.flying_fraction = 1.5;
  fails_on(bad, "cameras[0].noise.tof.flying_fraction");
  bad = k;
  bad.noise.tof.grazing_full_deg = 60;
  fails_on(bad, "cameras[0].noise.tof.grazing_full_deg");
  bad = k;
  bad.noise.tof.default_reflectivity = 0;
  fails_on(bad, "cameras[0].noise.tof.default_reflectivity");
  bad = k;
  bad.noise.tof.incidence_exponent = -0.5;
  fails_on(bad, "cameras[0].noise.tof.incidence_exponent");
  bad = k;  // the incidence factor is capped at grazing_full_deg: unbounded at 90°
  bad.noise.tof.grazing_start_deg = bad.noise.tof.grazing_full_deg = 90;
  fails_on(bad, "cameras[0].noise.tof.grazing_full_deg");
  bad.noise.tof.incidence_exponent = 0;
  bad.validate("file.yaml", "cameras[0]");

  // The shipped scenario with the profile and overrides.
  std::ifstream in(std::string(SETIK_SOURCE_DIR) + "/scenarios/case_study_1.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string yaml = ss.str();
  const std::string key = "    profile: kinect_v2\n";
  ASSERT_NE(yaml.find(key), std::string::npos);
  // The shipped scenario with its camera's profile line replaced by `lines`, and a scenario
  // text loaded as the file `name` beside the shipped ones.
  auto withProfile = [&](const std::string& lines) { return replaced(yaml, key, lines); };
  auto load = [](const std::string& text, const std::string& name) {
    return loadScenarioFromString(text, name, SETIK_SOURCE_DIR "/scenarios");
  };
  const Scenario shipped = load(yaml, "cs1.yaml");
  EXPECT_EQ(shipped.cameras[0].profile, CameraProfile::KinectV2);
  EXPECT_EQ(shipped.cameras[0].latency_s, 0.05);
  EXPECT_EQ(shipped.cameras[0].noise.exponent, 1.0);
  EXPECT_EQ(shipped.cameras[0].noise.tof.incidence_exponent, 0.5);
  // Keys override the profile: the latency and the axial noise, not the other ToF effects.
  const std::string with = withProfile("    profile: kinect_v2\n    latency_s: 0.06\n    noise: {exponent: 2.0}\n");
  const Scenario s = load(with, "cs1_kinect.yaml");
  ASSERT_EQ(s.cameras.size(), 1u);
  EXPECT_EQ(s.cameras[0].profile, CameraProfile::KinectV2);
  EXPECT_EQ(s.cameras[0].latency_s, 0.06);
  EXPECT_EQ(s.cameras[0].noise.exponent, 2.0);
  EXPECT_EQ(s.cameras[0].noise.tof.flying_fraction, 0.5);
  // A latency whose frames age past the supervisor's perception timeout before the next one
  // arrives (0.1 s + 1/30 s > the default 0.1 s) is refused, naming the timeout; a longer
  // timeout makes it valid.
  const std::string slow = withProfile("    profile: kinect_v2\n    latency_s: 0.1\n");
  const std::string slow_error = errorOf([&] { (void)load(slow, "cs1_slow.yaml"); });
  EXPECT_NE(slow_error.find("safety.perception_timeout_s"), std::string::npos) << slow_error;
  EXPECT_NE(slow_error.find("0.133"), std::string::npos) << slow_error;
  const Scenario slow_ok = load(slow + "\nsafety: {perception_timeout_s: 0.2}\n", "cs1_slow.yaml");
  EXPECT_EQ(slow_ok.cameras[0].latency_s, 0.1);
  const Scenario si = load(withProfile("    profile: ideal\n"), "cs1_ideal.yaml");
  EXPECT_EQ(si.cameras[0].latency_s, 0.0);
  EXPECT_FALSE(si.cameras[0].noise.tof.enabled());
  // The key of the old unbounded incidence law is refused with the new one's name.
  const std::string old_key = replaced(with, "    noise: {exponent: 2.0}\n", "    noise: {incidence_gain: 0.1}\n");
  const std::string old_error = errorOf([&] { (void)load(old_key, "cs1_old.yaml"); });
  EXPECT_NE(old_error.find("incidence_gain"), std::string::npos) << old_error;
  EXPECT_NE(old_error.find("incidence_exponent"), std::string::npos) << old_error;
  const std::string unknown = withProfile("    profile: kinect_v3\n");
  const std::string unknown_error = errorOf([&] { (void)load(unknown, "cs1_bad.yaml"); });
  EXPECT_NE(unknown_error.find("profile"), std::string::npos) << unknown_error;
}

TEST(KinectProfile, NoiseGrowsWithDepthAndTowardTheCorners) {
  SimulatedCameraConfig c = kinect();
  c.noise.quantization_m = 0.0;
  c.noise.tof.flying_jump_m = 0.0;
  SimulatedDepthCamera cam(c, 7, 0);
  const int W = c.width, H = c.height;
  auto expected = [&](double z, int u0, int v0, int size) {  // RMS of σ over the block
    double sq = 0;
    const double half_diag2 = 0.25 * (W * W + H * H);
    for (int v = v0; v < v0 + size; ++v)
      for (int u = u0; u < u0 + size; ++u) {
        // On a fronto-parallel wall the angle of incidence is the ray's angle to the axis.
        const double x = (u - c.cx) / c.fx, y = (v - c.cy) / c.fy;
        const double tan2 = x * x + y * y;
        const double r2 = ((u - c.cx) * (u - c.cx) + (v - c.cy) * (v - c.cy)) / half_diag2;
        // (cos θ)^-0.5 with cos θ = 1 / sqrt(1 + tan²θ).
        const double s = 0.0015 * z * (1 + 1.0 * r2) * std::pow(1 + tan2, 0.25);
        sq += s * s;
      }
    return std::sqrt(sq / (size * size));
  };
  const int S = 24;
  for (double z : {1.0, 3.0}) {
    const std::vector<Plane> planes{wallAt(z)};
    cam.capture({}, planes, 1);
    const BlockStats centre = block(cam.depth(), W / 2 - S / 2, H / 2 - S / 2, S, z);
    const BlockStats corner = block(cam.depth(), 2, 2, S, z);
    std::printf("wall at %.0f m: sigma centre %.2f mm (model %.2f), corner %.2f mm (model %.2f)\n", z,
                centre.rms * 1e3, expected(z, W / 2 - S / 2, H / 2 - S / 2, S) * 1e3, corner.rms * 1e3,
                expected(z, 2, 2, S) * 1e3);
    EXPECT_NEAR(centre.rms, expected(z, W / 2 - S / 2, H / 2 - S / 2, S), 0.1 * expected(z, W / 2 - S / 2, H / 2 - S / 2, S));
    EXPECT_NEAR(corner.rms, expected(z, 2, 2, S), 0.1 * expected(z, 2, 2, S));
    EXPECT_NEAR(centre.mean, 0.0, 3 * centre.rms / S);
    EXPECT_GT(corner.rms, 1.8 * centre.rms);
  }
}

// The incidence law pixel by pixel on tilted planes: σ = σ₁·z·(1 + r²)·(cos θ)^-0.5, θ capped
// at grazing_full_deg, from each pixel's ray and the plane's normal (not the camera's
// estimate). Far from grazing, and where only the dropouts' survivors remain.
TEST(KinectProfile, NoiseGrowsWithIncidenceBoundedAtTheDropoutLimit) {
  SimulatedCameraConfig c = kinect();
  c.noise.quantization_m = 0.0;
  SimulatedDepthCamera cam(c, 13, 0);
  const double full = c.noise.tof.grazing_full_deg * kDeg;
  const int W = c.width, H = c.height, S = 40, u0 = W / 2 - S / 2, v0 = H / 2 - S / 2;
  const double half_diag2 = 0.25 * (W * W + H * H);
  for (double theta_deg : {0.0, 40.0, 60.0, 75.0, 84.0, 87.0}) {
    const double th = theta_deg * kDeg;
    const Eigen::Vector3d n(-std::cos(th), std::sin(th), 0.0), p0(2, 0, 0);
    const std::vector<Plane> planes{Plane::fromPointNormal(p0, n)};
    double sq = 0, sigma_sum = 0;
    int valid = 0;
    for (std::uint64_t frame = 1; frame <= 4; ++frame) {
      cam.capture({}, planes, frame);
      for (int v = v0; v < v0 + S; ++v)
        for (int u = u0; u < u0 + S; ++u) {
          const float zm = cam.depth().at(u, v);
          if (zm <= 0.0f) continue;
          const double x = (u - c.cx) / c.fx, y = (v - c.cy) / c.fy;
          const Eigen::Vector3d d_B(1.0, -x, -y);  // the ray at unit optical depth, in B
          const double z = n.dot(p0) / n.dot(d_B);
          const double cos_t = std::max(std::abs(d_B.normalized().dot(n)), std::cos(full));
          const double r2 = ((u - c.cx) * (u - c.cx) + (v - c.cy) * (v - c.cy)) / half_diag2;
          const double sigma = 0.0015 * z * (1 + r2) / std::sqrt(cos_t);
          sq += (zm - z) * (zm - z) / (sigma * sigma);
          sigma_sum += sigma;
          ++valid;
        }
    }
    ASSERT_GT(valid, 200) << theta_deg;
    const double ratio = std::sqrt(sq / valid);  // measured / model, RMS over the pixels
    std::printf("incidence %4.1f deg: %5d valid pixels, mean model sigma %.2f mm, measured/model %.3f\n",
                theta_deg, valid, 1e3 * sigma_sum / valid, ratio);
    EXPECT_NEAR(ratio, 1.0, 0.1) << theta_deg;
  }
}

TEST(KinectProfile, GrazingIncidenceDropsReturnsWithRisingProbability) {
  SimulatedDepthCamera cam(kinect(), 3, 0);
  const SimulatedCameraConfig& c = cam.config();
  const double start = c.noise.tof.grazing_start_deg * kDeg, full = c.noise.tof.grazing_full_deg * kDeg;
  const int S = 40, u0 = c.width / 2 - S / 2, v0 = c.height / 2 - S / 2;
  for (double theta_deg : {60.0, 78.0, 82.0, 86.0, 89.5}) {
    // A plane through (2, 0, 0) whose normal is tilted by θ from the optical axis about B's z.
    const double th = theta_deg * kDeg;
    const Eigen::Vector3d n(-std::cos(th), std::sin(th), 0.0);
    const std::vector<Plane> planes{Plane::fromPointNormal({2, 0, 0}, n)};
    cam.capture({}, planes, 5);
    // Expected dropout fraction: mean over the block of each ray's probability (independent
    // angle from the plane's normal and the pixel's ray), linear in cos θ between the limits.
    double expected = 0;
    for (int v = v0; v < v0 + S; ++v)
      for (int u = u0; u < u0 + S; ++u) {
        // Optical axes in B: z_C = x_B, x_C = −y_B, y_C = −z_B.
        const Eigen::Vector3d ray_B = Eigen::Vector3d(1.0, -(u - c.cx) / c.fx, -(v - c.cy) / c.fy).normalized();
        const double cos_t = std::abs(ray_B.dot(n));
        expected += std::clamp((std::cos(start) - cos_t) / (std::cos(start) - std::cos(full)), 0.0, 1.0);
      }
    expected /= S * S;
    const BlockStats b = block(cam.depth(), u0, v0, S, 2.0);
    std::printf("incidence %.1f deg: invalid %.3f, model %.3f\n", theta_deg, b.invalid_fraction, expected);
    const double binomial = 4 * std::sqrt(std::max(expected * (1 - expected), 0.01) / (S * S));
    EXPECT_NEAR(b.invalid_fraction, expected, binomial + 0.02);
  }
}

TEST(KinectProfile, DarkSurfacesDropOutAndAreNoisier) {
  SimulatedCameraConfig c = kinect();
  c.noise.quantization_m = 0.0;
  SimulatedDepthCamera cam(c, 11, 0);
  const std::vector<Plane> planes{wallAt(3.0)};
  const int S = 40, u0 = c.width / 2 - S / 2, v0 = c.height / 2 - S / 2;
  // Label 0 = the wall.
  const std::vector<float> grey{0.5f}, dim{0.2f}, black{0.05f};
  cam.capture({}, planes, 2, grey);
  const BlockStats g = block(cam.depth(), u0, v0, S, 3.0);
  cam.capture({}, planes, 2, dim);
  const BlockStats d = block(cam.depth(), u0, v0, S, 3.0);
  cam.capture({}, planes, 2, black);
  const BlockStats b = block(cam.depth(), u0, v0, S, 3.0);
  // Amplitude ρ cosθ / z²: grey 0.056, dim 0.022 (both above 2 × 0.005: no dropouts), black
  // 0.0056 → p = 2 − 0.0056 / 0.005 ≈ 0.89 (cosθ ≈ 1 near the centre).
  EXPECT_EQ(g.invalid_fraction, 0.0);
  EXPECT_EQ(d.invalid_fraction, 0.0);
  const double p_black = 2.0 - (0.05 / 9.0) / 0.005;
  std::printf("black wall at 3 m: invalid %.3f (model %.3f); sigma grey %.2f dim %.2f mm\n", b.invalid_fraction,
              p_black, g.rms * 1e3, d.rms * 1e3);
  EXPECT_NEAR(b.invalid_fraction, p_black, 0.04);
  EXPECT_NEAR(d.rms / g.rms, std::sqrt(0.5 / 0.2), 0.1);  // σ ∝ 1/sqrt(ρ)
}

TEST(KinectProfile, FlyingPixelsLieBetweenTheSurfacesAtTheirEdgesOnly) {
  SimulatedDepthCamera cam(kinect(false), 5, 0);
  const SimulatedCameraConfig& c = cam.config();
  // A thin board (0.6 × 0.6 m, 2 cm thick) at 2 m in front of a wall at 4 m.
  const std::vector<Shape> shapes{Shape::box({0.02, 0.6, 0.6}, Eigen::Isometry3d(Eigen::Translation3d(2.01, 0, 0)))};
  const std::vector<Plane> planes{wallAt(4.0)};
  cam.capture(shapes, planes, 9);
  const DepthImage& ideal = cam.idealDepth();
  const DepthImage& d = cam.depth();
  int edge = 0, mixed = 0, mixed_off_edge = 0;
  double w_sum = 0;
  for (int v = 1; v + 1 < c.height; ++v)
    for (int u = 1; u + 1 < c.width; ++u) {
      const float z = ideal.at(u, v);
      float far = z, near = z;
      for (auto [du, dv] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
        far = std::max(far, ideal.at(u + du, v + dv));
        near = std::min(near, ideal.at(u + du, v + dv));
      }
      const bool is_edge = far - near > 0.05f;
      const bool is_mixed = d.at(u, v) > 0.0f && std::abs(d.at(u, v) - z) > 0.05f;
      edge += is_edge;
      if (is_mixed && !is_edge) ++mixed_off_edge;
      if (is_mixed && is_edge) {
        ++mixed;
        EXPECT_GT(d.at(u, v), near - 1e-4f);
        EXPECT_LT(d.at(u, v), far + 1e-4f);
        w_sum += (d.at(u, v) - near) / (far - near);
      }
    }
  // Each edge pixel mixes with probability 0.5 at a uniform weight: |shift| > 5 cm of a 2 m
  // jump in 1 − 0.05/2 of the cases.
  const double expected = 0.5 * (1.0 - 0.05 / 2.0);
  std::printf("flying pixels: %d of %d edge pixels (%.3f, model %.3f)\n", mixed, edge,
              static_cast<double>(mixed) / edge, expected);
  ASSERT_GT(edge, 500);
  EXPECT_EQ(mixed_off_edge, 0);
  EXPECT_NEAR(static_cast<double>(mixed) / edge, expected, 0.06);
  EXPECT_NEAR(w_sum / mixed, 0.5, 0.06);  // uniform between the surfaces
}

TEST(KinectProfile, MultipathBiasesConcaveCornersOnly) {
  SimulatedCameraConfig c = kinect(false);
  c.noise.tof.multipath_gain = 0.5;
  c.noise.tof.grazing_start_deg = 90.0;  // keep every pixel
  c.noise.tof.grazing_full_deg = 90.0;
  c.noise.tof.incidence_exponent = 0.0;  // (no noise here; its incidence cap needs the dropouts)
  SimulatedDepthCamera cam(c, 5, 0);
  // Two walls at ±45° meeting in a vertical line 3 m ahead: concave (an open book facing the
  // camera) or convex (its spine toward the camera).
  auto run = [&](bool concave) {
    const double s = concave ? 1.0 : -1.0;
    const std::vector<Plane> planes{Plane::fromPointNormal({3, 0, 0}, Eigen::Vector3d(-1, s, 0).normalized()),
                                    Plane::fromPointNormal({3, 0, 0}, Eigen::Vector3d(-1, -s, 0).normalized())};
    // The renderer keeps the nearest hit: two planes give the concave corner (depth 3 − |y|);
    // the convex one is the front edge of a cube (side 2 m) turned 45° about B's z.
    if (concave) {
      cam.capture({}, planes, 1);
    } else {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = Eigen::AngleAxisd(45 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      X.translation() = Eigen::Vector3d(3 + std::sqrt(2.0), 0, 0);
      const std::vector<Shape> cube{Shape::box({2.0, 2.0, 3.0}, X)};
      cam.capture(cube, {}, 1);
    }
    double corner = 0, flat = 0;
    const int vc = c.height / 2, uc = static_cast<int>(std::lround(c.cx));
    for (int v = vc - 10; v <= vc + 10; ++v) {
      corner = std::max(corner, static_cast<double>(cam.depth().at(uc, v) - cam.idealDepth().at(uc, v)));
      for (int u : {uc - 60, uc + 60}) flat = std::max(flat, std::abs(static_cast<double>(cam.depth().at(u, v) - cam.idealDepth().at(u, v))));
    }
    return std::pair{corner, flat};
  };
  const auto [concave_bias, concave_flat] = run(true);
  const auto [convex_bias, convex_flat] = run(false);
  std::printf("multipath: concave corner +%.2f mm (flat %.2f mm), convex corner %.2f mm\n", concave_bias * 1e3,
              concave_flat * 1e3, convex_bias * 1e3);
  EXPECT_GT(concave_bias, 0.002);
  EXPECT_LE(concave_bias, c.noise.tof.multipath_max_m + 1e-6);
  EXPECT_LT(concave_flat, 1e-4);
  EXPECT_LT(convex_bias, 1e-4);
  EXPECT_LT(convex_flat, 1e-4);
}

TEST(KinectProfile, DeterministicPerSeedAndFrameAndAllocationFree) {
  const std::vector<Shape> shapes{Shape::sphere(0.3, Eigen::Isometry3d(Eigen::Translation3d(2, 0.2, 0)))};
  const std::vector<Plane> planes{wallAt(3.5)};
  SimulatedDepthCamera a(kinect(), 42, 0), b(kinect(), 42, 0);
  a.capture(shapes, planes, 3);
  b.capture(shapes, planes, 3);
  EXPECT_EQ(a.depth().data, b.depth().data);
  const std::vector<float> first = a.depth().data;
  a.capture(shapes, planes, 4);
  EXPECT_NE(a.depth().data, first);
  a.capture(shapes, planes, 3);
  EXPECT_EQ(a.depth().data, first);
#if SETIK_NOALLOC_HOOKS
  g_allocations = 0;
  g_counting = true;
  for (std::uint64_t f = 10; f < 15; ++f) a.capture(shapes, planes, f);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
#endif
}

// The arm alone in front of the camera, every joint driven fast; perception with a 50 ms
// latency. Any valid pixel left after the self-filter is the arm seen as an obstacle.
struct LatencyRun {
  long phantom_pixels_max = 0;
  double phantom_pixels_mean = 0;
  double min_distance_m = std::numeric_limits<double>::infinity();
  int frames = 0;
  double first_stamp_s = -1, first_delivery_s = -1;
};
LatencyRun runFastArm(double latency_s, bool current_state, double padding_m) {
  Scenario sc = loadScenario(std::string(SETIK_SOURCE_DIR) + "/scenarios/case_study_1.yaml");
  sc.people.clear();
  sc.objects.clear();
  sc.planes.clear();
  World world(sc);
  SimulatedCameraConfig cam = sc.cameras[0];
  cam.noise = SimulatedCameraConfig::fromProfile(CameraProfile::Ideal).noise;  // latency alone
  cam.latency_s = latency_s;
  DepthCameraSensorOptions so =
      depthSensorOptions(sc.perception, sc.safety.unknown_space, cam.noise.min_range_m, cam.noise.max_range_m);
  so.perception.filter.padding_m = padding_m;
  SimulatedDepthSensor camera(cam, 1, 0);
  DepthCameraSensor sensor(cam.name, sc.model, camera.camera().camera(), cam.X_BC, sc.controller.control_points, so);
  // What a pipeline knows of the arm: its joint states over time, looked up at the capture time
  // (or, for the comparison, the state at delivery).
  online::JointStateHistory history(*sc.model, 128);
  Kinematics kin_capture(sc.model);
  Eigen::VectorXd q_capture(7);
  Eigen::VectorXd qdot(7);
  qdot << 0.6, 0.6, 0.6, 0.6, 0.8, -0.8, 0.8;  // near every joint's speed limit [rad/s]
  const double dt = 0.01;
  LatencyRun r;
  long phantom_sum = 0;
  for (int k = 0; k <= 60; ++k) {
    const double t = k * dt;
    world.update(t);
    history.push(t, world.q());
    camera.update(world, t);
    for (const DepthFrame& f : camera.delivered()) {
      if (current_state) {
        sensor.perceive(f, world.arm());
      } else {
        EXPECT_EQ(history.sample(f.capture_time_s, q_capture), online::HistoryLookup::Interpolated);
        kin_capture.update(q_capture);
        sensor.perceive(f, kin_capture);
      }
      if (r.first_delivery_s < 0) {
        r.first_delivery_s = t;
        r.first_stamp_s = sensor.stamp();
      }
      long phantom = 0;
      for (float z : sensor.perception().filtered().data) phantom += z > 0.0f;
      r.phantom_pixels_max = std::max(r.phantom_pixels_max, phantom);
      phantom_sum += phantom;
      ++r.frames;
      for (const auto& p : sensor.results())
        if (p.found) r.min_distance_m = std::min(r.min_distance_m, p.distance_m);
    }
    world.stepArm(qdot, dt);
  }
  r.phantom_pixels_mean = r.frames ? static_cast<double>(phantom_sum) / r.frames : 0.0;
  return r;
}

TEST(KinectLatency, SelfFilterAtTheCaptureTimeStateLeavesNoArmPixels) {
  // A self-filter fitted to the arm (no padding): what latency does to it shows in full.
  const double pad = 0.0;
  const LatencyRun none = runFastArm(0.0, false, pad);
  const LatencyRun capture = runFastArm(0.05, false, pad);
  const LatencyRun current = runFastArm(0.05, true, pad);
  const LatencyRun capture100 = runFastArm(0.1, false, pad);
  const LatencyRun current100 = runFastArm(0.1, true, pad);
  // The case studies' filter (3 cm padding) hides part of it.
  const double cs_pad = 0.03;
  const LatencyRun cs_current = runFastArm(0.05, true, cs_pad);
  const LatencyRun cs_current100 = runFastArm(0.1, true, cs_pad);
  const LatencyRun cs_capture100 = runFastArm(0.1, false, cs_pad);
  for (auto [name, r] : {std::pair{"pad 0, no latency", none}, {"pad 0, 50 ms, capture-time q", capture},
                         {"pad 0, 50 ms, current q", current}, {"pad 0, 100 ms, capture-time q", capture100},
                         {"pad 0, 100 ms, current q", current100}, {"pad 3 cm, 50 ms, current q", cs_current},
                         {"pad 3 cm, 100 ms, current q", cs_current100}, {"pad 3 cm, 100 ms, capture-time q", cs_capture100}})
    std::printf("%-34s frames %2d, arm pixels left: max %5ld mean %7.1f, nearest 'obstacle' %.3f m\n", name,
                r.frames, r.phantom_pixels_max, r.phantom_pixels_mean, r.min_distance_m);
  // Delivery latency_s after capture, stamped with the capture time.
  EXPECT_NEAR(capture.first_delivery_s, 0.05, 1e-9);
  EXPECT_NEAR(capture.first_stamp_s, 0.0, 1e-12);
  EXPECT_NEAR(capture100.first_delivery_s, 0.1, 1e-9);
  EXPECT_GE(capture.frames, 16);
  EXPECT_EQ(none.phantom_pixels_max, 0);
  EXPECT_EQ(capture.phantom_pixels_max, 0);
  EXPECT_EQ(capture100.phantom_pixels_max, 0);
  EXPECT_EQ(cs_capture100.phantom_pixels_max, 0);
  EXPECT_FALSE(std::isfinite(capture.min_distance_m));  // nothing seen near the arm
  // With the current state the arm's trailing edge is left: a thin strip at 50 ms (the
  // collision geometry is a little larger than the visual one), hundreds of pixels at 100 ms,
  // seen as obstacles at the control points.
  EXPECT_GT(current.phantom_pixels_max, 0);
  EXPECT_LT(current.min_distance_m, 0.1);
  EXPECT_GT(current100.phantom_pixels_max, 100);
  EXPECT_LT(current100.min_distance_m, 0.05);
  EXPECT_GT(cs_current100.phantom_pixels_max, 0);
}

// The arm in view of a kinect_v2 camera, no person: the case study's cell (floor, post) and
// self-filter, the arm swept along case study 1's path between its waypoints p1 and p2 (joint
// space, about 0.5 rad/s at the base), 50 ms latency with the capture time's joint state, many
// seeds. The reference of each frame is the same camera's frame of the same scene WITHOUT the
// arm — the same seed, camera and frame, so every background pixel carries the same noise —
// perceived with the same self-filter at the same joint state. The arm hides background and
// the filter removes what lies behind it, so a correct pipeline can only see the true
// obstacles as far or farther with the arm in view: its perceived distance at every control
// point is >= the reference's (nothing within rho where the reference has nothing). Any pixel
// of the arm's own surface left by the filter (noisy rims, mixed pixels along its silhouette,
// latency) that comes nearer than the scene breaks it.
TEST(KinectSelfFilter, TheArmInViewNeverBringsAnObstacleNearer) {
  Scenario sc = loadScenario(std::string(SETIK_SOURCE_DIR) + "/scenarios/case_study_1.yaml");
  sc.people.clear();
  Eigen::VectorXd q_p1(7), q_p2(7);  // case study 1's joint states at p1 and p2 (ideal run)
  q_p1 << 4.481, 1.863, 1.502, 2.073, 4.839, 4.161, 4.88;
  q_p2 << 5.711, 1.751, 1.305, 2.716, 4.743, 4.672, 4.88;
  sc.q0 = q_p1;
  SimulatedCameraConfig cam = sc.cameras[0];
  const SimulatedCameraConfig profile = SimulatedCameraConfig::fromProfile(CameraProfile::KinectV2);
  cam.profile = profile.profile;
  cam.noise = profile.noise;
  cam.latency_s = profile.latency_s;
  DepthCameraSensorOptions so =
      depthSensorOptions(sc.perception, sc.safety.unknown_space, cam.noise.min_range_m, cam.noise.max_range_m);
  // The self-filter on its own: outlier rejection (on in the case studies) would hide isolated
  // pixels the filter leaves, and is a second line of defence, not the filter's excuse.
  so.perception.outliers.enabled = false;
  const double dt = 0.01, sweep_s = 2.4;
  const Eigen::VectorXd qdot = (q_p2 - q_p1) / sweep_s;
  const int kSeeds = 12;
  long frames = 0, violations = 0, phantom_pixels = 0, frames_with_phantoms = 0;
  double worst = std::numeric_limits<double>::infinity();  // min over frames of (with arm − reference)
  double min_with = std::numeric_limits<double>::infinity();
  for (int seed = 1; seed <= kSeeds; ++seed) {
    World world(sc);
    SimulatedDepthSensor camera(cam, static_cast<std::uint64_t>(seed), 0);
    DepthCameraSensor sensor(cam.name, sc.model, camera.camera().camera(), cam.X_BC, sc.controller.control_points, so);
    SimulatedDepthCamera ref_cam(cam, static_cast<std::uint64_t>(seed), 0);
    DepthCameraSensor ref("reference", sc.model, ref_cam.camera(), cam.X_BC, sc.controller.control_points, so);
    Kinematics kin_capture(sc.model);
    // Frames in flight: (sequence, capture-time q).
    std::vector<std::pair<std::uint64_t, Eigen::VectorXd>> captured;
    std::vector<float> ref_reflectivity;
    for (int k = 0; k <= static_cast<int>(sweep_s / dt); ++k) {
      const double t = k * dt;
      world.update(t);
      const std::uint64_t before = camera.framesCaptured();
      camera.update(world, t);
      if (camera.framesCaptured() > before) captured.emplace_back(before, world.q());
      for (const DepthFrame& f : camera.delivered()) {
        auto it = std::find_if(captured.begin(), captured.end(), [&](const auto& c) { return c.first == f.sequence; });
        ASSERT_NE(it, captured.end());
        kin_capture.update(it->second);
        sensor.perceive(f, kin_capture);
        // Objects, then planes: the world's reflectivity without the arm's labels.
        const auto all = world.renderReflectivity();
        const std::size_t n_obj = world.objectShapes().size(), n_planes = world.planes().size();
        ref_reflectivity.assign(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(n_obj));
        ref_reflectivity.insert(ref_reflectivity.end(), all.end() - static_cast<std::ptrdiff_t>(n_planes), all.end());
        ref_cam.capture(world.objectShapes(), world.planes(), f.sequence, ref_reflectivity);
        DepthFrame rf;
        rf.depth = ref_cam.depth();
        rf.capture_time_s = f.capture_time_s;
        rf.sequence = f.sequence;
        ref.perceive(rf, kin_capture);
        // Pixels the filter left that the arm-less frame does not explain: the arm's own.
        const auto& a = sensor.perception().filtered().data;
        const auto& b = ref.perception().filtered().data;
        long phantom = 0;
        for (std::size_t i = 0; i < a.size(); ++i) phantom += a[i] > 0.0f && !(b[i] > 0.0f && a[i] >= b[i] - 1e-6f);
        phantom_pixels += phantom;
        frames_with_phantoms += phantom > 0;
        const auto with = sensor.results();
        const auto without = ref.results();
        ASSERT_EQ(with.size(), without.size());
        for (std::size_t j = 0; j < with.size(); ++j) {
          if (!with[j].found) continue;  // nothing within rho: as far as it can be
          min_with = std::min(min_with, with[j].distance_m);
          const double margin = with[j].distance_m - (without[j].found ? without[j].distance_m : so.perception.distance.rho_m);
          worst = std::min(worst, margin);
          if (margin < 0.0) {
            ++violations;
            ADD_FAILURE() << "seed " << seed << " frame " << f.sequence << " point " << j << ": perceived "
                          << with[j].distance_m << " m with the arm in view, "
                          << (without[j].found ? std::to_string(without[j].distance_m) + " m" : "nothing")
                          << " without (obstacle pixel " << with[j].u << ", " << with[j].v << ")";
          }
        }
        ++frames;
      }
      world.stepArm(qdot, dt);
    }
  }
  std::printf("%d seeds, %ld frames: %ld frames with arm pixels left (%ld pixels), %ld control-point results "
              "nearer than without the arm; nearest perceived %.3f m, worst (with - without) %.4f m\n",
              kSeeds, frames, frames_with_phantoms, phantom_pixels, violations, min_with, worst);
  EXPECT_GE(frames, kSeeds * 70);
  EXPECT_EQ(violations, 0);
  EXPECT_EQ(phantom_pixels, 0);
}

}  // namespace
