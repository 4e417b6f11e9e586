// Camera calibration that checks itself, on images synthesized from known poses
// (tests/support/marker_scene.hpp) and on exact projections with Gaussian noise. The truth is
// the pose the images were made from; the uncertainty is checked against the spread of the
// actual errors over many noisy trials.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <random>

#include "setik/error.hpp"
#include "setik/perception/camera_calibration.hpp"
#include "setik/sim/simulated_camera.hpp"
#include "support/marker_scene.hpp"

using namespace setik;
using namespace setik::test_support;
using Eigen::Isometry3d;
using Eigen::Vector3d;

namespace {

constexpr double kDeg = M_PI / 180;

CameraModel pinhole() { return CameraModel(960, 720, 900, 900, 479.5, 359.5); }

// A marker facing the camera (its z towards the camera), tilted by `tilt_rad` about a random
// in-plane axis, spun about its normal, at `distance_m`.
Isometry3d facing(double tilt_rad, double distance_m, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  Isometry3d X = Isometry3d::Identity();
  const Eigen::Matrix3d flip = Eigen::AngleAxisd(M_PI, Vector3d::UnitX()).toRotationMatrix();
  const Vector3d axis = Vector3d(U(rng), U(rng), 0).normalized();
  X.linear() = Eigen::AngleAxisd(tilt_rad, axis).toRotationMatrix() * flip *
               Eigen::AngleAxisd(M_PI * U(rng), Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = Vector3d(0.05 * U(rng), 0.05 * U(rng), distance_m);
  return X;
}

double positionErrorMm(const CameraCalibration& c, const Isometry3d& X_BC) {
  return 1e3 * (c.X_BC.translation() - X_BC.translation()).norm();
}
double angleErrorDeg(const CameraCalibration& c, const Isometry3d& X_BC) {
  return Eigen::AngleAxisd(c.X_BC.linear().transpose() * X_BC.linear()).angle() / kDeg;
}

CalibrationTarget oneMarker(int id, double size_m) {
  CalibrationTarget t;
  t.markers.push_back({id, size_m, Isometry3d::Identity()});
  return t;
}

TEST(CameraCalibration, FrontalAndNearFrontalSingleMarkersAreRefusedOrRight) {
  // A single marker seen head-on or nearly so: the planar pose ambiguity. Every result is
  // either refused (with the reason) or within 5 mm / 0.5°; none is silently wrong.
  const CameraModel cam = pinhole();
  std::mt19937 rng(31);
  int refused = 0, accepted = 0, ambiguous = 0;
  double worst_accepted_mm = 0;
  for (double tilt : {0.0, 0.0, 0.03, 0.03, 0.04, 0.04, 0.05, 0.05}) {
    const Isometry3d X_CM = facing(tilt, 0.9, rng);
    const Isometry3d X_BC = X_CM.inverse();  // the marker is the base frame
    const auto c = calibrateCamera({synthesize(cam, {markerQuad(7, 0.16, X_CM)}, rng)}, cam, oneMarker(7, 0.16));
    ASSERT_EQ(c.points, 4);
    const double e_mm = positionErrorMm(c, X_BC), e_deg = angleErrorDeg(c, X_BC);
    std::printf("tilt %.2f rad: error %.1f mm %.2f deg, rms %.3f px, alternative rms %.3f px (%.0f mm away), sigma %.1f mm "
                "%.2f deg -> %s\n",
                tilt, e_mm, e_deg, c.rms_px, c.alternative_rms_px, c.alternative_distance_mm, c.sigma_position_mm,
                c.sigma_rotation_deg, c.accepted() ? "accepted" : c.problems.front().c_str());
    ambiguous += c.ambiguous;
    if (c.accepted()) {
      ++accepted;
      worst_accepted_mm = std::max(worst_accepted_mm, e_mm);
      EXPECT_LT(e_mm, 5.0) << tilt;
      EXPECT_LT(e_deg, 0.5) << tilt;
    } else {
      ++refused;
    }
  }
  std::printf("near-frontal single marker: %d refused (%d as ambiguous), %d accepted (worst %.1f mm)\n", refused,
              ambiguous, accepted, worst_accepted_mm);
  EXPECT_GT(refused, 0);
}

TEST(CameraCalibration, TiltedSingleMarkersAreAccepted) {
  const CameraModel cam = pinhole();
  std::mt19937 rng(32);
  int accepted = 0;
  double worst_mm = 0, worst_deg = 0;
  for (int k = 0; k < 5; ++k) {
    const Isometry3d X_CM = facing(0.6 + 0.1 * k, 0.7, rng);
    const auto c = calibrateCamera({synthesize(cam, {markerQuad(7, 0.16, X_CM)}, rng)}, cam, oneMarker(7, 0.16));
    if (!c.accepted()) {
      ADD_FAILURE() << "tilt " << 0.6 + 0.1 * k << ": " << c.problems.front();
      continue;
    }
    ++accepted;
    worst_mm = std::max(worst_mm, positionErrorMm(c, X_CM.inverse()));
    worst_deg = std::max(worst_deg, angleErrorDeg(c, X_CM.inverse()));
  }
  std::printf("tilted single marker (34-57 deg, 0.7 m): %d/5 accepted, worst error %.2f mm %.3f deg\n", accepted,
              worst_mm, worst_deg);
  EXPECT_LT(worst_mm, 5.0);
  EXPECT_LT(worst_deg, 0.5);
}

// Four markers on two faces of a block on the base (one face up, one facing the camera
// side), seen from a camera 1.2 m away.
CalibrationTarget blockOfMarkers() {
  CalibrationTarget t;
  auto pose = [](const Vector3d& p, const Eigen::Matrix3d& R) {
    Isometry3d X = Isometry3d::Identity();
    X.linear() = R;
    X.translation() = p;
    return X;
  };
  const Eigen::Matrix3d up = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d side = Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitY()).toRotationMatrix() *
                               Eigen::AngleAxisd(M_PI / 2, Vector3d::UnitZ()).toRotationMatrix();  // z along +x
  t.markers = {{1, 0.10, pose({-0.07, -0.07, 0}, up)},
               {2, 0.10, pose({0.07, 0.07, 0}, up)},
               {3, 0.10, pose({0.15, -0.07, -0.08}, side)},
               {4, 0.10, pose({0.15, 0.07, -0.08}, side)}};
  return t;
}

Isometry3d cameraForBlock(std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  return sim::lookAt(Vector3d(0.8 + 0.1 * U(rng), 0.3 * U(rng), 0.8 + 0.1 * U(rng)), Vector3d(0.05, 0, -0.04));
}

std::vector<TexturedQuad> blockQuads(const CalibrationTarget& t, const Isometry3d& X_BC) {
  std::vector<TexturedQuad> q;
  for (const auto& m : t.markers) q.push_back(markerQuad(m.id, m.size_m, X_BC.inverse() * m.X_BM));
  return q;
}

TEST(CameraCalibration, SeveralMarkersInSeveralImagesSolveJointly) {
  const CameraModel cam = pinhole();
  const CalibrationTarget t = blockOfMarkers();
  std::mt19937 rng(33);
  double worst_mm = 0, worst_deg = 0;
  for (int trial = 0; trial < 3; ++trial) {
    const Isometry3d X_BC = cameraForBlock(rng);
    std::vector<GrayImage> images;
    for (int k = 0; k < 3; ++k) images.push_back(synthesize(cam, blockQuads(t, X_BC), rng));
    const auto c = calibrateCamera(images, cam, t);
    ASSERT_TRUE(c.accepted()) << c.problems.front();
    EXPECT_FALSE(c.planar);
    EXPECT_EQ(c.points, 3 * 4 * 4);
    EXPECT_EQ(c.images_used, 3);
    EXPECT_EQ(c.ids_seen, (std::vector<int>{1, 2, 3, 4}));
    worst_mm = std::max(worst_mm, positionErrorMm(c, X_BC));
    worst_deg = std::max(worst_deg, angleErrorDeg(c, X_BC));
    std::printf("4 markers in 2 planes, 3 images: error %.2f mm %.3f deg, predicted 1-sigma %.2f mm %.3f deg, rms %.3f px\n",
                positionErrorMm(c, X_BC), angleErrorDeg(c, X_BC), c.sigma_position_mm, c.sigma_rotation_deg, c.rms_px);
  }
  EXPECT_LT(worst_mm, 3.0);
  EXPECT_LT(worst_deg, 0.2);
}

TEST(CameraCalibration, CharucoBoardSolves) {
  const CameraModel cam = pinhole();
  CalibrationTarget t;
  t.board_squares_x = 7, t.board_squares_y = 5, t.board_square_m = 0.04, t.board_marker_m = 0.03;
  std::mt19937 rng(34);
  double worst_mm = 0, worst_deg = 0;
  for (int k = 0; k < 3; ++k) {
    // The board lies face up on the base, centred on its origin (board z points into the board).
    Isometry3d X_B_board = Isometry3d::Identity();
    X_B_board.linear() = Eigen::AngleAxisd(M_PI, Vector3d::UnitX()).toRotationMatrix();
    X_B_board.translation() = Vector3d(-0.14, 0.10, 0);
    t.X_B_board = X_B_board;
    const Isometry3d X_BC = sim::lookAt(Vector3d(0.5 + 0.05 * k, 0.2 - 0.1 * k, 0.6), Vector3d(0, 0, 0));
    const auto c = calibrateCamera({synthesize(cam, {boardQuad(t, X_BC.inverse() * X_B_board)}, rng)}, cam, t);
    ASSERT_TRUE(c.accepted()) << c.problems.front();
    EXPECT_TRUE(c.planar);
    EXPECT_EQ(c.points, (t.board_squares_x - 1) * (t.board_squares_y - 1));
    worst_mm = std::max(worst_mm, positionErrorMm(c, X_BC));
    worst_deg = std::max(worst_deg, angleErrorDeg(c, X_BC));
    std::printf("ChArUco 7x5 (4 cm squares), tilted: error %.2f mm %.3f deg, predicted 1-sigma %.2f mm %.3f deg, "
                "alternative rms %.2f px vs %.3f px\n",
                positionErrorMm(c, X_BC), angleErrorDeg(c, X_BC), c.sigma_position_mm, c.sigma_rotation_deg,
                c.alternative_rms_px, c.rms_px);
  }
  EXPECT_LT(worst_mm, 3.0);
  EXPECT_LT(worst_deg, 0.2);
}

// Exact projections of the target's points at a known X_BC plus Gaussian pixel noise.
std::vector<TargetObservation> noisyProjections(const CameraModel& cam, const CalibrationTarget& t,
                                                const Isometry3d& X_BC, double sigma_px, std::mt19937& rng) {
  std::normal_distribution<double> n(0, sigma_px);
  std::vector<TargetObservation> obs;
  for (const auto& m : t.markers) {
    const double h = m.size_m / 2;
    for (const Vector3d& p_M : {Vector3d(-h, h, 0), Vector3d(h, h, 0), Vector3d(h, -h, 0), Vector3d(-h, -h, 0)}) {
      const Vector3d p_B = m.X_BM * p_M;
      Eigen::Vector2d uv;
      EXPECT_TRUE(cam.project(X_BC.inverse() * p_B, uv));
      obs.push_back({p_B, uv + Eigen::Vector2d(n(rng), n(rng)), 0});
    }
  }
  return obs;
}

TEST(CameraCalibration, PredictedSigmaMatchesTheSpreadOfTheActualErrors) {
  // 400 noisy solves at one pose: per axis, the standard deviation of the actual position and
  // rotation errors must be within a factor 2 of the mean predicted 1-sigma.
  const CameraModel cam = pinhole();
  const CalibrationTarget t = blockOfMarkers();
  std::mt19937 rng(35);
  const Isometry3d X_BC = cameraForBlock(rng);
  Eigen::Array<double, 6, 1> sum_sq = Eigen::Array<double, 6, 1>::Zero(), sum_pred = Eigen::Array<double, 6, 1>::Zero();
  const int n = 400;
  for (int k = 0; k < n; ++k) {
    const auto c = solveCameraPose(noisyProjections(cam, t, X_BC, 0.3, rng), cam);
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = Eigen::AngleAxisd(c.X_BC.linear() * X_BC.linear().transpose()).angle() *
                  Eigen::AngleAxisd(c.X_BC.linear() * X_BC.linear().transpose()).axis();
    e.tail<3>() = c.X_BC.translation() - X_BC.translation();
    sum_sq += e.array().square();
    sum_pred.head<3>() += c.sigma_rotation_B_rad.array();
    sum_pred.tail<3>() += c.sigma_position_B_m.array();
  }
  const Eigen::Array<double, 6, 1> actual = (sum_sq / n).sqrt(), predicted = sum_pred / n;
  const Eigen::Array<double, 6, 1> ratio = actual / predicted;
  std::printf("noise 0.3 px, 16 points, %d trials: actual/predicted sigma, rotation x y z: %.2f %.2f %.2f, position x y z: "
              "%.2f %.2f %.2f (predicted position sigma %.2f %.2f %.2f mm)\n",
              n, ratio[0], ratio[1], ratio[2], ratio[3], ratio[4], ratio[5], 1e3 * predicted[3], 1e3 * predicted[4],
              1e3 * predicted[5]);
  for (int i = 0; i < 6; ++i) {
    EXPECT_GT(ratio[i], 0.5) << i;
    EXPECT_LT(ratio[i], 2.0) << i;
  }
}

TEST(CameraCalibration, PredictedSigmaOnSynthesizedImages) {
  // Same check through detection on synthesized images (fewer trials: the corner noise then
  // comes from image noise and sampling, not from a known Gaussian).
  const CameraModel cam = pinhole();
  const CalibrationTarget t = blockOfMarkers();
  std::mt19937 rng(36);
  const Isometry3d X_BC = cameraForBlock(rng);
  double sum_sq = 0, sum_pred = 0;
  const int n = 12;
  for (int k = 0; k < n; ++k) {
    const auto c = calibrateCamera({synthesize(cam, blockQuads(t, X_BC), rng, 6.0)}, cam, t);
    ASSERT_EQ(c.points, 16);
    sum_sq += (c.X_BC.translation() - X_BC.translation()).squaredNorm();
    sum_pred += c.sigma_position_B_m.squaredNorm();
  }
  const double ratio = std::sqrt(sum_sq / sum_pred);
  std::printf("synthesized images (noise 6 grey levels), %d trials: actual/predicted position error (3-D rms) %.2f, "
              "predicted %.2f mm\n",
              n, ratio, 1e3 * std::sqrt(sum_pred / n));
  EXPECT_GT(ratio, 0.33);
  EXPECT_LT(ratio, 3.0);
}

TEST(CameraCalibration, AWrongMarkerLayoutOrIntrinsicsIsRefused) {
  const CameraModel cam = pinhole();
  const CalibrationTarget t = blockOfMarkers();
  std::mt19937 rng(37);
  const Isometry3d X_BC = cameraForBlock(rng);
  const GrayImage img = synthesize(cam, blockQuads(t, X_BC), rng);
  CalibrationTarget moved = t;
  moved.markers[2].X_BM.translation().x() += 0.05;  // the user measured one marker 5 cm off
  const auto c = calibrateCamera({img}, cam, moved);
  ASSERT_FALSE(c.accepted());
  EXPECT_THAT(c.problems.front(), testing::HasSubstr("reprojection rms"));
  const CameraModel wrong(960, 720, 700, 700, 479.5, 359.5);  // the wrong focal length
  EXPECT_FALSE(calibrateCamera({img}, wrong, t).accepted());
  EXPECT_THAT(solveCameraPose({}, cam).problems.front(), testing::HasSubstr("4 or more"));
  CalibrationTarget none;
  EXPECT_THROW(calibrateCamera({img}, cam, none), Error);
}

}  // namespace

namespace {
TEST(CameraCalibration, SmallDistantMarkersAreFlaggedAmbiguousOrRefused) {
  // A small marker far away at a moderate tilt: IPPE's two poses are distinct and both fit
  // within the noise — the textbook planar ambiguity.
  const CameraModel cam = pinhole();
  std::mt19937 rng(38);
  int ambiguous = 0, refused = 0;
  for (double tilt : {0.15, 0.2, 0.25, 0.3, 0.35, 0.4}) {
    const Isometry3d X_CM = facing(tilt, 1.6, rng);
    const auto c = calibrateCamera({synthesize(cam, {markerQuad(5, 0.06, X_CM)}, rng)}, cam, oneMarker(5, 0.06));
    ASSERT_EQ(c.points, 4);
    const double e_mm = positionErrorMm(c, X_CM.inverse());
    std::printf("6 cm marker at 1.6 m, tilt %.2f: error %.1f mm, rms %.3f px, alternative %.3f px %.0f mm / %.1f deg away, "
                "sigma %.1f mm -> %s\n",
                tilt, e_mm, c.rms_px, c.alternative_rms_px, c.alternative_distance_mm, c.alternative_angle_deg,
                c.sigma_position_mm, c.accepted() ? "accepted" : c.problems.front().c_str());
    ambiguous += c.ambiguous;
    refused += !c.accepted();
    if (c.accepted()) EXPECT_LT(e_mm, 5.0);
  }
  std::printf("small distant marker: %d/6 refused, %d flagged ambiguous\n", refused, ambiguous);
  EXPECT_GE(ambiguous, 4);
}
}  // namespace

// ------------------------------------------------------------------ the setik calibrate CLI
#include <filesystem>
#include <fstream>
#include <sstream>

#include "setik/perception/depth_image.hpp"
#include "setik/perception/extrinsics.hpp"
#include "support/perception_scene.hpp"

namespace {
namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The block of markers as a target file, every marker moved by `shift` (a wrong placement).
void writeTarget(const fs::path& file, const CalibrationTarget& t, const Vector3d& shift) {
  std::ofstream out(file);
  out << "markers:\n";
  for (const auto& m : t.markers) {
    const Eigen::Quaterniond q(m.X_BM.linear());
    const Vector3d p = m.X_BM.translation() + shift;
    out << "  - {id: " << m.id << ", size_m: " << m.size_m << ", position: [" << p.x() << ", " << p.y() << ", " << p.z()
        << "], rotation: [" << q.x() << ", " << q.y() << ", " << q.z() << ", " << q.w() << "]}\n";
  }
}

TEST(CameraCalibration, CliRefusesWhatItCannotTrustAndChecksAgainstDepth) {
  const std::string cli = SETIK_CLI;
  if (cli.empty()) GTEST_SKIP() << "the setik program is not built";
  const fs::path dir = fs::temp_directory_path() / ("setik_calib_cli_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "cam.yaml") << "image_width: 960\nimage_height: 720\ncamera_matrix: {rows: 3, cols: 3, data: "
                                     "[900, 0, 479.5, 0, 900, 359.5, 0, 0, 1]}\ndistortion_model: plumb_bob\n"
                                     "distortion_coefficients: {rows: 1, cols: 5, data: [0, 0, 0, 0, 0]}\n";
  const CameraModel cam = pinhole();
  std::mt19937 rng(40);
  auto run = [&](const std::string& args) {
    const std::string cmd = cli + " calibrate --camera-info " + (dir / "cam.yaml").string() + " " + args + " > " +
                            (dir / "out.txt").string() + " 2> " + (dir / "err.txt").string();
    return WEXITSTATUS(std::system(cmd.c_str()));
  };

  // A frontal single marker: refused, exit 1, nothing written.
  writePng(synthesize(cam, {markerQuad(11, 0.16, facing(0.0, 0.9, rng))}, rng), dir / "frontal.png");
  EXPECT_EQ(run("--image " + (dir / "frontal.png").string() + " --marker-id 11 --marker-size 0.16 --out " +
                (dir / "X.yaml").string()),
            1);
  EXPECT_THAT(slurp(dir / "err.txt"), testing::HasSubstr("calibration refused"));
  EXPECT_FALSE(fs::exists(dir / "X.yaml"));

  // Four markers, two images: accepted, accurate; then the depth check on a frame of the arm.
  const CalibrationTarget t = blockOfMarkers();
  const Isometry3d X_BC = cameraForBlock(rng);
  std::string images;
  for (int k = 0; k < 2; ++k) {
    const fs::path p = dir / ("block" + std::to_string(k) + ".png");
    writePng(synthesize(cam, blockQuads(t, X_BC), rng), p);
    images += " --image " + p.string();
  }
  writeTarget(dir / "target.yaml", t, Vector3d::Zero());
  ASSERT_EQ(run(images + " --target " + (dir / "target.yaml").string() + " --out " + (dir / "X.yaml").string()), 0)
      << slurp(dir / "err.txt");
  const Extrinsics e = loadExtrinsics((dir / "X.yaml").string());
  EXPECT_LT((e.X_parent_child.translation() - X_BC.translation()).norm(), 0.003);
  EXPECT_THAT(slurp(dir / "out.txt"), testing::HasSubstr("1-sigma"));

  // The arm (shipped primitive model) seen by the same camera, 0.45 m in front of the block.
  const auto model = std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(SETIK_SOURCE_DIR "/robots/j2s7s300.urdf"));
  Kinematics kin(model);
  Eigen::VectorXd q(7);
  q << 4.71, 2.84, 0, 0.75, 4.62, 4.48, 4.88;
  kin.update(q);
  DepthRenderer r(cam);
  r.begin();
  test_support::drawRobot(r, kin, X_BC.inverse(), true);
  r.finish();
  writeDepthPng((dir / "depth.png").string(), r.depth());
  const std::string check = " --check-depth " + (dir / "depth.png").string() + " --urdf " SETIK_SOURCE_DIR
                            "/robots/j2s7s300.urdf --q 4.71,2.84,0,0.75,4.62,4.48,4.88 --padding 0.02";
  EXPECT_EQ(run(images + " --target " + (dir / "target.yaml").string() + check), 0) << slurp(dir / "err.txt");
  EXPECT_THAT(slurp(dir / "out.txt"), testing::HasSubstr("good enough for the self-filter"));
  // The markers were placed 4 cm from where the target file says: a perfect fit, a wrong pose;
  // the depth frame shows it.
  writeTarget(dir / "shifted.yaml", t, Vector3d(0.0, 0.04, 0.0));
  EXPECT_EQ(run(images + " --target " + (dir / "shifted.yaml").string() + check), 1);
  EXPECT_THAT(slurp(dir / "err.txt"), testing::HasSubstr("NOT good enough"));
  std::printf("%s", slurp(dir / "err.txt").c_str());
  fs::remove_all(dir);
}
}  // namespace
