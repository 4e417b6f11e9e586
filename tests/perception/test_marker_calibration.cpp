// ArUco calibration on images synthesized from a known marker pose (tests/support/marker_scene.hpp:
// every camera pixel's ray, distortion exact, is intersected with the marker plane and the
// generated marker texture is sampled, 3×3 samples per pixel; then blur and noise).
// Required: position within 5 mm and orientation within 0.5°.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "setik/error.hpp"
#include "setik/perception/extrinsics.hpp"
#include "setik/perception/marker_calibration.hpp"
#include "support/marker_scene.hpp"

using namespace setik;
using test_support::markerQuad;
using test_support::synthesize;
using test_support::writePng;
using Eigen::Isometry3d;
using Eigen::Vector3d;
namespace fs = std::filesystem;

namespace {
Isometry3d markerPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  Isometry3d X = Isometry3d::Identity();
  // Facing the camera (marker z towards the camera = camera -z), tilted up to ~35°.
  const Eigen::Matrix3d facing = Eigen::AngleAxisd(M_PI, Vector3d::UnitX()).toRotationMatrix();
  const Vector3d axis = Vector3d(U(rng), U(rng), 0.3 * U(rng)).normalized();
  X.linear() = Eigen::AngleAxisd(0.6 * std::abs(U(rng)), axis).toRotationMatrix() * facing *
               Eigen::AngleAxisd(M_PI * U(rng), Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Vector3d(0.15 * U(rng), 0.1 * U(rng), 0.9 + 0.3 * U(rng));
  return X;
}

double angleDeg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle() * 180 / M_PI;
}

// Marker `id` (side size_m) at `poses` random poses (their translations scaled by
// distance_scale), imaged with the given noise: each detected pose within 5 mm and 0.5° of the
// true one, its reprojection rms below max_rms_px (when finite). Prints the worst errors.
void expectPosesRecovered(const CameraModel& cam, std::mt19937& rng, int id, double size_m, int poses,
                          double distance_scale, double noise, double max_rms_px, const char* label) {
  double worst_t = 0, worst_r = 0;
  for (int k = 0; k < poses; ++k) {
    Isometry3d X_CM = markerPose(rng);
    X_CM.translation() *= distance_scale;
    const GrayImage img = synthesize(cam, {markerQuad(id, size_m, X_CM)}, rng, noise);
    const MarkerPose got = detectMarkerPose(img, cam, id, size_m);
    ASSERT_TRUE(got.found) << "pose " << k;
    const double dt = (got.X_CM.translation() - X_CM.translation()).norm();
    const double dr = angleDeg(got.X_CM.linear(), X_CM.linear());
    worst_t = std::max(worst_t, dt), worst_r = std::max(worst_r, dr);
    EXPECT_LT(dt, 0.005) << "pose " << k;
    EXPECT_LT(dr, 0.5) << "pose " << k;
    if (std::isfinite(max_rms_px)) {
      EXPECT_LT(got.reprojection_rms_px, max_rms_px);
    }
  }
  std::printf("%s: worst position error %.2f mm, worst rotation error %.3f deg\n", label, 1e3 * worst_t, worst_r);
}
}  // namespace

TEST(MarkerCalibration, RecoversKnownPosesPinhole) {
  const CameraModel cam(960, 720, 900, 900, 479.5, 359.5);
  std::mt19937 rng(21);
  expectPosesRecovered(cam, rng, 7, 0.16, 5, 1.0, 4.0, 1.0, "pinhole");
}

TEST(MarkerCalibration, RecoversKnownPosesWithKinectDistortion) {
  // Kinect v2 IR intrinsics with its real distortion; the marker larger so that it spans
  // enough pixels at 512×424.
  const CameraModel cam(512, 424, 366.94757270064110, 364.79117165721783, 242.98551682775121, 207.69853575457685,
                        {9.6558110377123016e-02, -2.8298244017989416e-01, 1.5889951609432634e-04,
                         -5.0751483524871712e-04, 1.0523948765859192e-01});
  std::mt19937 rng(22);
  expectPosesRecovered(cam, rng, 3, 0.25, 6, 0.8, 2.0, std::numeric_limits<double>::infinity(), "kinect distortion");
}

TEST(MarkerCalibration, CliWritesCameraPoseInBase) {
  const std::string cli = SETIK_CLI;
  if (cli.empty()) GTEST_SKIP() << "the setik program is not built";
  const fs::path dir = fs::temp_directory_path() / ("setik_calibrate_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const CameraModel cam(960, 720, 900, 900, 479.5, 359.5);
  std::ofstream(dir / "cam.yaml") << "image_width: 960\nimage_height: 720\ncamera_matrix: {rows: 3, cols: 3, data: "
                                     "[900, 0, 479.5, 0, 900, 359.5, 0, 0, 1]}\ndistortion_model: plumb_bob\n"
                                     "distortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}\n";
  std::mt19937 rng(23);
  const Isometry3d X_CM = markerPose(rng);
  writePng(synthesize(cam, {markerQuad(11, 0.16, X_CM)}, rng, 4.0), dir / "img.png");
  // Marker on the base: 0.1 m in front of the base origin, rotated 90° about z.
  const double mx = 0.1, my = -0.05, mz = 0.02, yaw = M_PI / 2;
  Isometry3d X_BM = Isometry3d::Identity();
  X_BM.linear() = rotationFromRpy(0, 0, yaw);
  X_BM.translation() = Vector3d(mx, my, mz);
  const Isometry3d X_BC_true = X_BM * X_CM.inverse();
  char args[256];
  std::snprintf(args, sizeof args, "%g,%g,%g,0,0,%.17g", mx, my, mz, yaw);
  const std::string cmd = cli + " calibrate --image " + (dir / "img.png").string() + " --camera-info " +
                          (dir / "cam.yaml").string() + " --marker-id 11 --marker-size 0.16 --marker-in-base " + args +
                          " --out " + (dir / "X.yaml").string() + " > " + (dir / "stdout.txt").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const Extrinsics e = loadExtrinsics((dir / "X.yaml").string());
  EXPECT_LT((e.X_parent_child.translation() - X_BC_true.translation()).norm(), 0.005);
  EXPECT_LT(angleDeg(e.X_parent_child.linear(), X_BC_true.linear()), 0.5);
  // Wrong id: exit 1 with a message; bad size: exit 2.
  const std::string base = cli + " calibrate --image " + (dir / "img.png").string() + " --camera-info " +
                           (dir / "cam.yaml").string();
  EXPECT_EQ(WEXITSTATUS(std::system((base + " --marker-id 12 --marker-size 0.16 2>/dev/null >/dev/null").c_str())), 1);
  EXPECT_EQ(WEXITSTATUS(std::system((base + " --marker-id 11 --marker-size -1 2>/dev/null >/dev/null").c_str())), 2);
  EXPECT_EQ(WEXITSTATUS(std::system((base + " --marker-id 11 --marker-size 0.16 --dictionary NOPE 2>/dev/null >/dev/null").c_str())), 2);
  fs::remove_all(dir);
}

TEST(MarkerCalibration, BadInputs) {
  const CameraModel cam(64, 48, 50, 50, 32, 24);
  EXPECT_THROW(detectMarkerPose(GrayImage(64, 48, 0), cam, 1, -0.1), Error);
  EXPECT_THROW(detectMarkerPose(GrayImage(32, 48, 0), cam, 1, 0.1), Error);
  EXPECT_THROW(detectMarkerPose(GrayImage(64, 48, 0), cam, 1, 0.1, "DICT_NOPE"), Error);
  EXPECT_FALSE(detectMarkerPose(GrayImage(64, 48, 200), cam, 1, 0.1).found);
  EXPECT_THROW(loadGrayImage("/nonexistent/img.png"), Error);
  EXPECT_THROW(generateMarkerImage(50, 100, 10), Error);  // DICT_4X4_50 has ids 0..49
}
