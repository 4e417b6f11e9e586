// Fuzz target: the URDF loader must turn any byte string into a model or a setik::Error.
#include <cstddef>
#include <cstdint>
#include <string>

#include "setik/error.hpp"
#include "setik/kinematics.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  try {
    auto model = std::make_shared<const setik::RobotModel>(setik::RobotModel::fromUrdfString(xml, "fuzz"));
    setik::Kinematics kin(model);
    kin.update(Eigen::VectorXd::Zero(model->dof()));
  } catch (const setik::Error&) {
  }
  return 0;
}
