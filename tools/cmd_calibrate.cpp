// setik calibrate --image IMG --camera-info FILE --marker-id N --marker-size M
//                 [--marker-in-base x,y,z,r,p,y] [--out X.yaml]
// Finds an ArUco marker fixed to the arm base and writes the camera pose X_BC (extrinsics YAML).
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "parse.hpp"
#include "setik/error.hpp"
#include "setik/perception/camera_info.hpp"
#include "setik/perception/extrinsics.hpp"
#include "setik/perception/marker_calibration.hpp"

namespace setik::cli {
namespace {

struct CalibrateOptions {
  std::string image, camera_info, marker_in_base, out, dictionary = "DICT_4X4_50";
  std::string parent_frame = "base", child_frame = "camera_optical_frame";
  int marker_id = -1;
  double marker_size = 0.0;
};

void runCalibrate(const CalibrateOptions& o) {
  if (o.marker_id < 0) throw Error("", "--marker-id", "must be >= 0");
  if (!(o.marker_size > 0)) throw Error("", "--marker-size", "must be positive [m]");
  const CameraModel camera = loadCameraModel(o.camera_info);
  const GrayImage image = loadGrayImage(o.image);
  Eigen::Isometry3d X_BM = Eigen::Isometry3d::Identity();
  if (!o.marker_in_base.empty()) {
    const Eigen::VectorXd v = parseVector(o.marker_in_base, "--marker-in-base");
    if (v.size() != 6) throw Error("", "--marker-in-base", "needs 6 values x,y,z,roll,pitch,yaw [m, rad]");
    X_BM.linear() = rotationFromRpy(v[3], v[4], v[5]);
    X_BM.translation() = v.head<3>();
  }
  MarkerPose pose;
  try {
    pose = detectMarkerPose(image, camera, o.marker_id, o.marker_size, o.dictionary);
  } catch (const Error& e) {
    throw Error(o.image, "", e.what());
  }
  if (!pose.found) {
    std::string seen;
    for (int id : pose.ids_seen) seen += (seen.empty() ? "" : ",") + std::to_string(id);
    std::cerr << "setik: marker " << o.marker_id << " (" << o.dictionary << ") not found in " << o.image
              << " (markers seen: " << (seen.empty() ? "none" : seen) << ")\n";
    exitCode() = kExitFailure;
    return;
  }
  const Extrinsics e{o.parent_frame, o.child_frame, cameraPoseFromMarker(X_BM, pose.X_CM)};
  if (!o.out.empty()) writeExtrinsics(o.out, e);
  std::cout << formatExtrinsics(e);
  std::printf("# marker %d found, reprojection rms %.3f px, marker distance %.3f m\n", o.marker_id,
              pose.reprojection_rms_px, pose.X_CM.translation().norm());
}

}  // namespace

void addCalibrate(CLI::App& app) {
  auto o = std::make_shared<CalibrateOptions>();
  CLI::App* cmd = app.add_subcommand("calibrate", "Camera pose in the arm base frame (X_BC) from an ArUco marker");
  cmd->add_option("--image", o->image, "camera image showing the marker (8-bit or 16-bit IR)")->required();
  cmd->add_option("--camera-info", o->camera_info, "intrinsics: ROS camera_info YAML or iai_kinect2 calib_ir.yaml")->required();
  cmd->add_option("--marker-id", o->marker_id, "marker id")->required();
  cmd->add_option("--marker-size", o->marker_size, "marker side (black square) [m]")->required();
  cmd->add_option("--marker-in-base", o->marker_in_base,
                  "marker pose in the base frame x,y,z,roll,pitch,yaw [m, rad] (default: identity)");
  cmd->add_option("--dictionary", o->dictionary, "ArUco dictionary")->capture_default_str();
  cmd->add_option("--parent-frame", o->parent_frame, "parent frame name written to the YAML")->capture_default_str();
  cmd->add_option("--child-frame", o->child_frame, "child frame name written to the YAML")->capture_default_str();
  cmd->add_option("--out", o->out, "write X_BC YAML here (it is printed in any case)");
  cmd->callback([o] { runCalibrate(*o); });
}

}  // namespace setik::cli
