#pragma once
// Test/benchmark support: the simulated Kinect v2 frame (512×424) of a person standing beside
// the arm's outstretched hand, the perception benchmark's scene. The arm is either the project's
// primitive model (robots/j2s7s300.urdf) or Kinova's official description with its COLLADA
// meshes (robots/kinova_description). A second Kinect views the same scene from the other
// side of the arm, the person behind it (the two-camera case).
#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "perception_scene.hpp"
#include "setik/control_point.hpp"
#include "setik/kinematics.hpp"

namespace setik::test_support {

struct KinectPersonScene {
  RobotModelPtr model;
  CameraModel camera = kinectV2Ir();
  Eigen::Isometry3d X_BC, X_BC2;  // the two cameras' poses in the base frame
  Eigen::VectorXd q{7};
  DepthImage depth, depth2;       // their frames [m]
  std::vector<ControlPoint> points;  // the paper's three

  explicit KinectPersonScene(bool meshes) {
    UrdfLoadOptions o;
    o.package_path = {SETIK_SOURCE_DIR "/robots"};
    model = std::make_shared<const RobotModel>(
        meshes ? RobotModel::fromUrdfFile(SETIK_SOURCE_DIR "/robots/kinova_description/urdf/j2s7s300.urdf",
                                          "j2s7s300_link_base", "j2s7s300_end_effector", o)
               : RobotModel::fromUrdfFile(SETIK_SOURCE_DIR "/robots/j2s7s300.urdf"));
    q << 4.71, 2.84, 0, 0.75, 4.62, 4.48, 4.88;
    Kinematics kin(model);
    kin.update(q);
    points = paperControlPoints(*model);
    const Eigen::Vector3d hand = kin.X_B_tip().translation();
    const Eigen::Vector3d eye(1.5, 1.0, 1.0);
    X_BC = lookAt(eye, Eigen::Vector3d(0, 0, 0.45));
    X_BC2 = lookAt(Eigen::Vector3d(-0.9, 1.3, 1.3), Eigen::Vector3d(0.1, -0.2, 0.45));
    const Eigen::Vector3d view = (hand - eye).normalized(), side = view.cross(Eigen::Vector3d::UnitZ()).normalized();
    // Person: torso capsule (r 0.18 m, 0.8 m + caps) and head, standing beside the hand.
    const Eigen::Vector3d torso = hand - 0.33 * side + 0.2 * view + Eigen::Vector3d(0, 0, -0.15);
    const std::vector<Shape> person{Shape::capsule(0.18, 0.8, translation(torso)),
                                    Shape::sphere(0.11, translation(torso + Eigen::Vector3d(0, 0, 0.72)))};
    DepthRenderer r(camera);
    for (int c = 0; c < 2; ++c) {
      const Eigen::Isometry3d X_CB = (c == 0 ? X_BC : X_BC2).inverse();
      r.begin();
      drawRobot(r, kin, X_CB, true);
      for (std::size_t i = 0; i < person.size(); ++i)
        r.draw(person[i], X_CB * person[i].X_parent_shape, static_cast<int>(i));
      r.drawPlane(Plane::fromPointNormal({0, 0, -0.01}, {0, 0, 1}).transformed(X_CB), 10);
      r.drawPlane(Plane::fromPointNormal({-1.5, 0, 0}, {1, 0, 0}).transformed(X_CB), 11);
      r.finish();
      (c == 0 ? depth : depth2) = r.depth();
    }
  }
};

}  // namespace setik::test_support
