#include "setik/kinematics.hpp"

#include "setik/error.hpp"

namespace setik {

Kinematics::Kinematics(RobotModelPtr model) : model_(std::move(model)) {
  if (!model_) throw Error("Kinematics", "model", "is null");
  const int n = model_->dof();
  q_ = Eigen::VectorXd::Zero(n);
  X_B_link_.assign(static_cast<std::size_t>(model_->numLinks()), Eigen::Isometry3d::Identity());
  axis_B_ = Eigen::Matrix3Xd::Zero(3, n);
  p_B_joint_ = Eigen::Matrix3Xd::Zero(3, n);
  int last = -1;
  for (const auto& l : model_->links()) {
    if (l.joint_index >= 0) last = l.joint_index;
    last_joint_of_link_.push_back(last);
  }
  update(q_);
}

void Kinematics::update(const Eigen::Ref<const Eigen::VectorXd>& q) {
  if (q.size() != q_.size())
    throw Error("Kinematics::update", "q", "size " + std::to_string(q.size()) + ", expected " +
                                              std::to_string(q_.size()));
  q_ = q;
  const auto& links = model_->links();
  X_B_link_[0].setIdentity();
  for (std::size_t i = 1; i < links.size(); ++i) {
    const ChainLink& l = links[i];
    Eigen::Isometry3d X_B_J = X_B_link_[i - 1] * l.X_parent_joint;
    if (l.joint_index >= 0) {
      const double qi = q_[l.joint_index];
      axis_B_.col(l.joint_index) = X_B_J.linear() * l.axis_J;
      p_B_joint_.col(l.joint_index) = X_B_J.translation();
      if (l.joint_type == JointType::Prismatic) {
        X_B_J.translation() += X_B_J.linear() * (l.axis_J * qi);
      } else {
        X_B_J.linear() = X_B_J.linear() * Eigen::AngleAxisd(qi, l.axis_J).toRotationMatrix();
      }
    }
    X_B_link_[i] = X_B_J;
  }
}

int Kinematics::lastJointMoving(int link) const {
  if (link < 0 || link >= model_->numLinks())
    throw Error("Kinematics", "link", "index " + std::to_string(link) + " is outside the chain's " +
                                          std::to_string(model_->numLinks()) + " links");
  return last_joint_of_link_[static_cast<std::size_t>(link)];
}

void Kinematics::positionJacobian(int link, const Eigen::Vector3d& p_B,
                                  Eigen::Ref<Eigen::Matrix3Xd> Jp) const {
  const int last = lastJointMoving(link);
  const auto& joints = model_->joints();
  for (int j = 0; j < q_.size(); ++j) {
    if (j > last) {
      Jp.col(j).setZero();
    } else if (joints[static_cast<std::size_t>(j)].type == JointType::Prismatic) {
      Jp.col(j) = axis_B_.col(j);
    } else {
      Jp.col(j) = axis_B_.col(j).cross(p_B - p_B_joint_.col(j));
    }
  }
}

void Kinematics::pointJacobian(int link, const Eigen::Vector3d& p_B, Eigen::Ref<Jacobian> J) const {
  const int last = lastJointMoving(link);
  const auto& joints = model_->joints();
  for (int j = 0; j < q_.size(); ++j) {
    if (j > last) {
      J.col(j).setZero();
    } else if (joints[static_cast<std::size_t>(j)].type == JointType::Prismatic) {
      J.col(j).head<3>() = axis_B_.col(j);
      J.col(j).tail<3>().setZero();
    } else {
      J.col(j).head<3>() = axis_B_.col(j).cross(p_B - p_B_joint_.col(j));
      J.col(j).tail<3>() = axis_B_.col(j);
    }
  }
}

void Kinematics::linkJacobian(int link, Eigen::Ref<Jacobian> J) const {
  pointJacobian(link, X_B_link(link).translation(), J);
}

}  // namespace setik
