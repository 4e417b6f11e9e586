#include <gtest/gtest.h>

#include "setik/kinematics.hpp"

TEST(Smoke, JacoStraightUp) {
  auto m = std::make_shared<const setik::RobotModel>(
      setik::RobotModel::fromUrdfFile(std::string(SETIK_SOURCE_DIR) + "/robots/j2s7s300.urdf"));
  setik::Kinematics k(m);
  k.update(Eigen::VectorXd::Constant(7, M_PI));
  EXPECT_NEAR(k.X_B_tip().translation().z(), 1.2605, 1e-3);
}
