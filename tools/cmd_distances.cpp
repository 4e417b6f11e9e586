// setik distances --depth D.png --camera-info C.yaml --extrinsics X.yaml --urdf R.urdf --q ...
//                 [--base L --tip L --package-path DIR]
// Self-filters one depth frame and prints the depth-space minimum distance of the paper's
// control points as one JSON object.
#include <chrono>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "robot_options.hpp"
#include "self_filter_options.hpp"
#include "setik/error.hpp"
#include "setik/perception/camera_info.hpp"
#include "setik/perception/depth_image.hpp"
#include "setik/perception/distance_overlay.hpp"
#include "setik/perception/extrinsics.hpp"
#include "setik/perception/obstacle_perception.hpp"

namespace setik::cli {
namespace {

struct DistancesOptions {
  std::string depth, camera_info, extrinsics, q, mask, overlay, calib_depth;
  RobotOptions robot;
  double rho = 0.5, min_depth = 0.0, max_depth = 0.0;
  SelfFilterOptions filter;
};

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

void runDistances(const DistancesOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const CameraModel camera = loadCameraModel(o.camera_info);
  DepthLoadOptions load;
  if (!o.calib_depth.empty()) load.depth_shift_mm = loadKinect2DepthShift(o.calib_depth);
  const DepthImage depth = loadDepthPng(o.depth, &camera, load);
  const Extrinsics X = loadExtrinsics(o.extrinsics);
  const RobotModelPtr model = loadRobot(o.robot);
  const Eigen::VectorXd q = parseJointPositions(o.q, *model);
  ObstaclePerceptionOptions opt;
  opt.distance.rho_m = o.rho;
  opt.distance.min_valid_depth_m = o.min_depth;
  if (o.max_depth > 0) opt.distance.max_valid_depth_m = o.max_depth;
  opt.filter = o.filter;
  try {
    opt.distance.validate();
    opt.filter.validate();
  } catch (const Error& e) {
    throw Error("", "options", e.what());
  }
  ObstaclePerception perception(model, camera, X.X_parent_child, paperControlPoints(*model), opt);
  const auto results = perception.process(q, depth);
  nlohmann::json out;
  out["control_points"] = nlohmann::json::array();
  std::vector<std::string> names;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const PointDistance& r = results[i];
    names.push_back(perception.controlPoints()[i].name);
    nlohmann::json p;
    p["name"] = names.back();
    p["found"] = r.found;
    if (r.found) {
      p["distance_m"] = r.distance_m;
      p["closest_point_camera_m"] = vec(r.p_C_obstacle);
      p["closest_point_base_m"] = vec(r.p_B_obstacle);
      p["pixel"] = {r.u, r.v};
    } else {
      p["distance_m"] = nullptr;
      p["closest_point_camera_m"] = nullptr;
      p["closest_point_base_m"] = nullptr;
      p["pixel"] = nullptr;
    }
    out["control_points"].push_back(p);
  }
  if (!o.mask.empty()) writeMaskPng(o.mask, perception.mask());
  if (!o.overlay.empty()) writeDistanceOverlay(o.overlay, camera, perception.filtered(), names, results);
  const double total = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  out["timing_ms"] = {{"filter", perception.filterMs()}, {"distances", perception.distanceMs()}, {"total", total}};
  std::cout << out.dump(2) << "\n";
}

}  // namespace

void addDistances(CLI::App& app) {
  auto o = std::make_shared<DistancesOptions>();
  CLI::App* cmd = app.add_subcommand(
      "distances", "Self-filter a depth frame and print the control points' minimum obstacle distances (JSON)");
  cmd->add_option("--depth", o->depth, "16-bit PNG depth image [mm]")->required();
  cmd->add_option("--camera-info", o->camera_info,
                  "intrinsics: ROS camera_info YAML or iai_kinect2 calib_ir.yaml (512x424)")->required();
  cmd->add_option("--extrinsics", o->extrinsics, "X_BC YAML (camera pose in the robot base frame)")->required();
  addRobotOptions(*cmd, o->robot);
  cmd->add_option("--q", o->q, "joint positions v1,...,vn [rad]")->required();
  cmd->add_option("--rho", o->rho, "half side of the region of surveillance [m]")->capture_default_str();
  addSelfFilterOptions(*cmd, o->filter);
  cmd->add_option("--min-depth", o->min_depth, "depths <= this are invalid [m]")->capture_default_str();
  cmd->add_option("--max-depth", o->max_depth, "depths above this are invalid [m] (0: no limit)")->capture_default_str();
  cmd->add_option("--calib-depth", o->calib_depth, "iai_kinect2 calib_depth.yaml (depthShift applied)");
  cmd->add_option("--mask", o->mask, "write the self-filter mask (255 = robot) as PNG");
  cmd->add_option("--overlay", o->overlay, "write a picture of the filtered depth with the points (PNG)");
  cmd->callback([o] { runDistances(*o); });
}

}  // namespace setik::cli
