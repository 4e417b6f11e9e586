// `setik distances` end to end on a synthetic frame (Jaco2 at Home + a sphere beside the
// hand + floor). WriteFixture also serves tests/script_distances.sh: with
// SETIK_DISTANCES_FIXTURE_DIR set it writes the inputs there and stops.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "setik/control_point.hpp"
#include "setik/perception/depth_image.hpp"
#include "setik/perception/extrinsics.hpp"
#include "support/perception_scene.hpp"

using namespace setik;
using namespace setik::test_support;
using Eigen::Isometry3d;
using Eigen::Vector3d;
namespace fs = std::filesystem;

namespace {
const char* kCameraInfo = R"(image_width: 512
image_height: 424
camera_name: kinect2_ir
camera_matrix:
  rows: 3
  cols: 3
  data: [366.38346288148574, 0, 255.64531890330468, 0, 367.14380707081017, 203.98020160452000, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0.10952761399998089, -0.31461678804886056, 0.0, 0.0, 0.1]
)";

// Writes depth.png, camera_info.yaml, extrinsics.yaml and expected.json (analytic distance
// of the hand control point to the sphere, with the quantization bound + 1 mm rounding).
nlohmann::json writeFixture(const fs::path& dir) {
  fs::create_directories(dir);
  std::ofstream(dir / "camera_info.yaml") << kCameraInfo;
  const CameraModel cam = kinectV2Ir();
  auto model = std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(SETIK_SOURCE_DIR "/robots/j2s7s300.urdf"));
  Kinematics kin(model);
  Eigen::VectorXd q(7);
  q << 4.71, 2.84, 0, 0.75, 4.62, 4.48, 4.88;
  kin.update(q);
  const auto cps = paperControlPoints(*model);
  const Vector3d hand = kin.X_B_link(cps[2].link_index).translation();
  const Vector3d eye(1.4, 0.9, 0.9);
  const Isometry3d X_BC = lookAt(eye, hand);
  const Vector3d view = (hand - eye).normalized(), side = view.cross(Vector3d::UnitZ()).normalized();
  const Vector3d C = hand + 0.35 * side + 0.25 * view;
  const double R = 0.12;
  DepthRenderer r(cam);
  r.begin();
  drawRobot(r, kin, X_BC.inverse(), true);
  r.draw(Shape::sphere(R), X_BC.inverse() * translation(C), 0);
  // A back wall 1.5 m behind the hand (farther than rho from every control point).
  r.drawPlane(Plane::fromPointNormal(hand + 1.5 * view, -view).transformed(X_BC.inverse()), 1);
  r.finish();
  writeDepthPng((dir / "depth.png").string(), r.depth());
  Extrinsics e{"j2s7s300_link_base", "kinect2_ir_optical_frame", X_BC};
  writeExtrinsics((dir / "extrinsics.yaml").string(), e);
  const Vector3d P = kin.X_B_link(cps[2].link_index) * cps[2].p_link;
  const Vector3d S = C + R * (P - C).normalized();
  const double cos_theta = (P - C).normalized().dot((eye - S).normalized());
  const double bound = std::sqrt(0.5) * (X_BC.inverse() * S).z() / cam.fx() / cos_theta + 0.0015;  // + mm rounding
  nlohmann::json expected = {{"name", cps[2].name}, {"distance_m", (P - C).norm() - R}, {"bound_m", bound},
                             {"q", "4.71,2.84,0,0.75,4.62,4.48,4.88"}};
  std::ofstream(dir / "expected.json") << expected.dump(2);
  return expected;
}

std::string run(const std::string& cmd, int& status) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  status = pclose(p);
  return out;
}
}  // namespace

TEST(DistancesCli, WriteFixture) {
  if (const char* dir = std::getenv("SETIK_DISTANCES_FIXTURE_DIR")) {
    writeFixture(dir);
    return;
  }
  const fs::path dir = fs::temp_directory_path() / ("setik_distances_cli_" + std::to_string(::getpid()));
  const nlohmann::json expected = writeFixture(dir);
  const std::string cli = SETIK_CLI;
  if (cli.empty()) GTEST_SKIP() << "the setik program is not built";
  int status = 0;
  const std::string cmd = cli + " distances --depth " + (dir / "depth.png").string() + " --camera-info " +
                          (dir / "camera_info.yaml").string() + " --extrinsics " + (dir / "extrinsics.yaml").string() +
                          " --urdf " SETIK_SOURCE_DIR "/robots/j2s7s300.urdf --q " + expected["q"].get<std::string>() +
                          " --overlay " + (dir / "overlay.png").string() + " --mask " + (dir / "mask.png").string();
  const std::string out = run(cmd, status);
  ASSERT_EQ(status, 0) << out;
  const nlohmann::json j = nlohmann::json::parse(out);
  ASSERT_EQ(j["control_points"].size(), 3u);
  const nlohmann::json& hand = j["control_points"][2];
  EXPECT_EQ(hand["name"], expected["name"]);
  ASSERT_TRUE(hand["found"].get<bool>());
  const double d = hand["distance_m"].get<double>();
  EXPECT_GE(d, expected["distance_m"].get<double>() - 0.0015);
  EXPECT_LE(d, expected["distance_m"].get<double>() + expected["bound_m"].get<double>());
  EXPECT_EQ(hand["closest_point_base_m"].size(), 3u);
  EXPECT_EQ(hand["pixel"].size(), 2u);
  for (const char* k : {"filter", "distances", "total"}) EXPECT_TRUE(j["timing_ms"][k].is_number()) << k;
  EXPECT_TRUE(fs::file_size(dir / "overlay.png") > 1000);
  EXPECT_TRUE(fs::file_size(dir / "mask.png") > 100);
  fs::remove_all(dir);
}
