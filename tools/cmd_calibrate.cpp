// setik calibrate --image IMG [--image IMG2 ...] --camera-info FILE
//                 (--marker-id N --marker-size M [--marker-in-base x,y,z,r,p,y] | --target FILE.yaml)
//                 [--check-depth D.png --urdf R.urdf --q ... [--padding P]] [--out X.yaml]
// Finds the target (ArUco markers or a ChArUco board, at known places in the base frame) in
// every image, solves the camera pose X_BC from all of them at once and writes it (extrinsics
// YAML) only when the solve checks out: fit, planar ambiguity, uncertainty, and — with a depth
// frame — whether the self-filter then removes the arm. Otherwise exit 1 with the reasons.
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "parse.hpp"
#include "robot_options.hpp"
#include "self_filter_options.hpp"
#include "setik/error.hpp"
#include "setik/perception/calibration_check.hpp"
#include "setik/perception/camera_calibration.hpp"
#include "setik/perception/camera_info.hpp"
#include "setik/perception/depth_image.hpp"
#include "setik/perception/extrinsics.hpp"
#include "setik/perception/marker_calibration.hpp"

namespace setik::cli {
namespace {

struct CalibrateOptions {
  std::vector<std::string> images;
  std::string camera_info, marker_in_base, target, out, dictionary = "DICT_4X4_50";
  std::string parent_frame = "base", child_frame = "camera_optical_frame";
  int marker_id = -1;
  double marker_size = 0.0;
  CalibrationOptions checks;
  // Depth check.
  std::string check_depth, q;
  RobotOptions robot;
  SelfFilterOptions filter = {.padding_m = 0.03};
};

Eigen::Isometry3d poseArg(const std::string& text, const std::string& what) {
  const Eigen::VectorXd v = parseVector(text, what);
  if (v.size() != 6) throw Error("", what, "needs 6 values x,y,z,roll,pitch,yaw [m, rad]");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = rotationFromRpy(v[3], v[4], v[5]);
  X.translation() = v.head<3>();
  return X;
}

CalibrationTarget targetOf(const CalibrateOptions& o) {
  if (!o.target.empty()) {
    if (o.marker_id >= 0) throw Error("", "--target", "give either --target or --marker-id/--marker-size");
    return loadCalibrationTarget(o.target);
  }
  if (o.marker_id < 0) throw Error("", "--marker-id", "must be >= 0 (or give --target FILE)");
  if (!(o.marker_size > 0)) throw Error("", "--marker-size", "must be positive [m]");
  CalibrationTarget t;
  t.dictionary = o.dictionary;
  t.markers.push_back({o.marker_id, o.marker_size,
                       o.marker_in_base.empty() ? Eigen::Isometry3d::Identity() : poseArg(o.marker_in_base, "--marker-in-base")});
  t.validate("command line");
  return t;
}

void runCalibrate(const CalibrateOptions& o) {
  const CalibrationTarget target = targetOf(o);
  try {
    o.checks.validate();
  } catch (const Error& e) {
    throw Error("", "options", e.what());
  }
  const CameraModel camera = loadCameraModel(o.camera_info);
  std::vector<GrayImage> images;
  for (const auto& path : o.images) {
    images.push_back(loadGrayImage(path));
    if (images.back().width != camera.width() || images.back().height != camera.height())
      throw Error(path, "", "is " + std::to_string(images.back().width) + "x" + std::to_string(images.back().height) +
                                " but the camera (" + o.camera_info + ") is " + std::to_string(camera.width()) + "x" +
                                std::to_string(camera.height()));
  }
  const CameraCalibration c = calibrateCamera(images, camera, target, o.checks);
  if (c.points == 0) {
    std::string seen;
    for (int id : c.ids_seen) seen += (seen.empty() ? "" : ",") + std::to_string(id);
    std::cerr << "setik: the target (" << target.dictionary << ") was not found in the " << o.images.size()
              << " image(s) (markers seen: " << (seen.empty() ? "none" : seen) << ")\n";
    exitCode() = kExitFailure;
    return;
  }
  const Extrinsics e{o.parent_frame, o.child_frame, c.X_BC};
  std::vector<std::string> problems = c.problems;
  std::string depth_report;
  if (!o.check_depth.empty() && c.accepted()) {
    if (o.robot.urdf.empty() || o.q.empty()) throw Error("", "--check-depth", "needs --urdf and --q too");
    const RobotModelPtr model = loadRobot(o.robot);
    const Eigen::VectorXd q = parseJointPositions(o.q, *model);
    try {
      o.filter.validate();
    } catch (const Error& err) {
      throw Error("", "options", err.what());
    }
    const CalibrationCheck check =
        checkCalibrationWithDepth(model, camera, c.X_BC, q, loadDepthPng(o.check_depth, &camera), o.filter);
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "# depth check (%s): %d arm pixels, %d left outside the filter, offsets p50 %.1f mm p90 %.1f mm, "
                  "%d removed pixels farther than padding + 2 cm from the arm\n",
                  o.check_depth.c_str(), check.near_pixels, check.left_pixels, 1e3 * check.offset_p50_m,
                  1e3 * check.offset_p90_m, check.removed_far_pixels);
    depth_report = std::string(buf) + "# " + check.verdict + "\n";
    if (!check.good_enough) problems.push_back(check.verdict);
  }
  char summary[512];
  std::snprintf(summary, sizeof summary,
                "# %d points in %d of %zu image(s), reprojection rms %.3f px; camera position 1-sigma %.2f mm "
                "(x %.2f y %.2f z %.2f), orientation 1-sigma %.3f deg%s\n",
                c.points, c.images_used, o.images.size(), c.rms_px, c.sigma_position_mm, 1e3 * c.sigma_position_B_m.x(),
                1e3 * c.sigma_position_B_m.y(), 1e3 * c.sigma_position_B_m.z(), c.sigma_rotation_deg,
                c.planar ? "; planar target" : "");
  std::string alt;
  if (c.has_alternative) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "# the other planar pose: rms %.3f px, %.0f mm / %.1f deg away\n", c.alternative_rms_px,
                  c.alternative_distance_mm, c.alternative_angle_deg);
    alt = buf;
  }
  if (!problems.empty()) {
    for (const auto& p : problems) std::cerr << "setik: calibration refused: " << p << "\n";
    std::cerr << summary << alt << depth_report;
    exitCode() = kExitFailure;
    return;
  }
  if (!o.out.empty()) writeExtrinsics(o.out, e);
  std::cout << formatExtrinsics(e) << summary << alt << depth_report;
}

}  // namespace

void addCalibrate(CLI::App& app) {
  auto o = std::make_shared<CalibrateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate", "Camera pose in the arm base frame (X_BC) from ArUco markers or a ChArUco board, checked");
  cmd->add_option("--image", o->images, "camera image showing the target (8-bit or 16-bit IR); repeat for more images")
      ->required();
  cmd->add_option("--camera-info", o->camera_info, "intrinsics: ROS camera_info YAML or iai_kinect2 calib_ir.yaml")->required();
  cmd->add_option("--marker-id", o->marker_id, "one marker: its id");
  cmd->add_option("--marker-size", o->marker_size, "one marker: its side (black square) [m]");
  cmd->add_option("--marker-in-base", o->marker_in_base,
                  "one marker: its pose in the base frame x,y,z,roll,pitch,yaw [m, rad] (default: identity)");
  cmd->add_option("--target", o->target, "several markers or a ChArUco board with their poses in the base (YAML)");
  cmd->add_option("--dictionary", o->dictionary, "ArUco dictionary (one marker)")->capture_default_str();
  cmd->add_option("--max-rms-px", o->checks.max_rms_px, "refuse a worse reprojection rms [px]")->capture_default_str();
  cmd->add_option("--max-sigma-mm", o->checks.max_sigma_mm, "refuse a larger position 1-sigma [mm]")->capture_default_str();
  cmd->add_option("--max-sigma-deg", o->checks.max_sigma_deg, "refuse a larger orientation 1-sigma [deg]")
      ->capture_default_str();
  cmd->add_option("--check-depth", o->check_depth,
                  "depth frame (16-bit PNG, mm) of the arm at --q: check that the self-filter removes it");
  cmd->add_option("--q", o->q, "joint positions of the depth frame v1,...,vn [rad]");
  addRobotOptions(*cmd, o->robot, /*required=*/false);
  addSelfFilterOptions(*cmd, o->filter);  // of the depth check
  cmd->add_option("--parent-frame", o->parent_frame, "parent frame name written to the YAML")->capture_default_str();
  cmd->add_option("--child-frame", o->child_frame, "child frame name written to the YAML")->capture_default_str();
  cmd->add_option("--out", o->out, "write X_BC YAML here when accepted (it is printed in any case)");
  cmd->callback([o] { runCalibrate(*o); });
}

}  // namespace setik::cli
