// Loads an installed robot URDF with the installed setik library and prints the tip pose.
// Usage: setik_consumer URDF [q1,q2,...]   (default: every joint at pi)
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>

#include <setik/error.hpp>
#include <setik/kinematics.hpp>
#include <setik/robot_model.hpp>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: setik_consumer URDF [q1,q2,...]\n";
    return 2;
  }
  try {
    auto model = std::make_shared<const setik::RobotModel>(setik::RobotModel::fromUrdfFile(argv[1]));
    Eigen::VectorXd q = Eigen::VectorXd::Constant(model->dof(), 3.141592653589793);
    if (argc > 2) {
      std::stringstream ss(argv[2]);
      std::string item;
      for (int j = 0; j < model->dof() && std::getline(ss, item, ','); ++j) q[j] = std::stod(item);
    }
    setik::Kinematics kin(model);
    kin.update(q);
    const Eigen::Isometry3d& X = kin.X_B_tip();
    std::printf("robot %s, %d joints, tip %s\n", model->name().c_str(), model->dof(), model->tipLink().c_str());
    std::printf("tip_position %.6f %.6f %.6f\n", X.translation().x(), X.translation().y(), X.translation().z());
    for (int r = 0; r < 3; ++r)
      std::printf("tip_rotation %.6f %.6f %.6f\n", X.linear()(r, 0), X.linear()(r, 1), X.linear()(r, 2));
  } catch (const setik::Error& e) {
    std::cerr << "setik_consumer: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
