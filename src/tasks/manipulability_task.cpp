#include "setik/tasks/manipulability_task.hpp"

#include "task_util.hpp"

namespace setik {

void ManipulabilityTaskConfig::validate(const TaskSetup& setup, const std::string& source,
                                        const std::string& field) const {
  const RobotModel& model = setup.robot();
  detail::requireFinite(physical_minimum, source, detail::sub(field, "physical_minimum"));
  detail::requireFinite(safety_minimum, source, detail::sub(field, "safety_minimum"));
  if (physical_minimum < 0.0)
    throw Error(source, detail::sub(field, "physical_minimum"), "must be >= 0, got " + detail::num(physical_minimum));
  Thresholds::lowerOnly(physical_minimum, safety_minimum, epsilon).validate(source, field);
  if (!std::isfinite(fd_step_rad) || fd_step_rad <= 0.0 || fd_step_rad > 0.1)
    throw Error(source, detail::sub(field, "fd_step_rad"), "must be in (0, 0.1], got " + detail::num(fd_step_rad));
  if (gradient == GradientMethod::Analytic)
    for (const auto& j : model.joints())
      if (j.type == JointType::Prismatic)
        throw Error(source, detail::sub(field, "gradient"),
                    "the analytic gradient needs revolute joints only; joint '" + j.name +
                        "' is prismatic (use finite_difference)");
  const int rows = position_only ? 3 : 6;
  if (model.dof() < rows)
    throw Error(source, detail::sub(field, "position_only"),
                "w = sqrt(det(J Jᵀ)) needs at least " + std::to_string(rows) + " joints, the chain has " +
                    std::to_string(model.dof()));
}

std::unique_ptr<Task> ManipulabilityTaskConfig::build(const TaskSetup& setup) const {
  return std::make_unique<ManipulabilityTask>(*this, setup.model);
}

void ManipulabilityTaskConfig::readOwnYaml(detail::YamlReader& r, const TaskSetup&) {
  const std::string g = r.string("gradient", gradient == GradientMethod::Analytic ? "analytic" : "finite_difference");
  if (g == "analytic") gradient = GradientMethod::Analytic;
  else if (g == "finite_difference") gradient = GradientMethod::FiniteDifference;
  else r.fail("gradient", "unknown gradient '" + g + "' (analytic, finite_difference)");
}

double manipulability(const Eigen::Ref<const Eigen::MatrixXd>& J) {
  const Eigen::MatrixXd JJt = J * J.transpose();
  const double det = JJt.determinant();
  return det > 0.0 ? std::sqrt(det) : 0.0;
}

ManipulabilityTask::ManipulabilityTask(const ManipulabilityTaskConfig& config, RobotModelPtr model)
    : SetBasedTask(config.name, config.gain_per_s,
                   Thresholds::lowerOnly(config.physical_minimum, config.safety_minimum, config.epsilon)),
      link_(detail::resolveLink(*model, config.link, "ManipulabilityTask " + config.name, "link")),
      rows_(config.position_only ? 3 : 6),
      gradient_(config.gradient),
      fd_step_(config.fd_step_rad) {
  const int n = model->dof();
  J6_ = Jacobian::Zero(6, n);
  J_ = Eigen::MatrixXd::Zero(rows_, n);
  JJt_ = Eigen::MatrixXd::Zero(rows_, rows_);
  Jpinv_ = Eigen::MatrixXd::Zero(rows_, n);
  dJ_ = Eigen::MatrixXd::Zero(rows_, n);
  M_ = Eigen::MatrixXd::Zero(rows_, rows_);
  llt_ = Eigen::LLT<Eigen::MatrixXd>(rows_);
  q_scratch_ = Eigen::VectorXd::Zero(n);
  kin_scratch_ = std::make_unique<Kinematics>(std::move(model));
}

ManipulabilityTask::~ManipulabilityTask() = default;

double ManipulabilityTask::evaluate(const Kinematics& kin) {
  kin.linkJacobian(link_, J6_);
  J_ = J6_.topRows(rows_);
  JJt_.noalias() = J_ * J_.transpose();
  llt_.compute(JJt_);
  if (llt_.info() != Eigen::Success) return 0.0;
  // det(JJᵀ) = Π L_ii²  ⇒  w = Π L_ii
  double w = 1.0;
  for (int i = 0; i < rows_; ++i) w *= llt_.matrixLLT()(i, i);
  return w;
}

void ManipulabilityTask::computeValue(const TaskContext& ctx, Eigen::Ref<Eigen::VectorXd> value) {
  w_ = evaluate(ctx.kin);
  value[0] = w_;
}

void ManipulabilityTask::computeJacobian(const TaskContext& ctx, Eigen::Ref<Eigen::MatrixXd> J) {
  const int n = static_cast<int>(J.cols());
  const bool analytic_ok = gradient_ == GradientMethod::Analytic && w_ > 1e-12 &&
                           llt_.info() == Eigen::Success;
  if (!analytic_ok) {
    // Central differences on the scratch kinematics.
    for (int i = 0; i < n; ++i) {
      q_scratch_ = ctx.kin.q();
      q_scratch_[i] += fd_step_;
      kin_scratch_->update(q_scratch_);
      const double wp = evaluate(*kin_scratch_);
      q_scratch_[i] -= 2.0 * fd_step_;
      kin_scratch_->update(q_scratch_);
      const double wm = evaluate(*kin_scratch_);
      J(0, i) = (wp - wm) / (2.0 * fd_step_);
    }
    evaluate(ctx.kin);  // restore the buffers of the current q
    return;
  }
  // Analytic: ∂w/∂q_i = w Σ_{r,c} M(r,c) ∂J(r,c)/∂q_i with M = (J Jᵀ)⁻¹ J.
  Jpinv_ = J_;
  llt_.solveInPlace(Jpinv_);
  const Kinematics& kin = ctx.kin;
  const Eigen::Vector3d p_E = kin.X_B_link(link_).translation();
  // Columns of joints that do not move the link are zero in J_: detect them from J6_.
  for (int i = 0; i < n; ++i) {
    double g = 0.0;
    if (J6_.col(i).squaredNorm() > 0.0) {
      const Eigen::Vector3d z_i = kin.axis_B(i);
      const Eigen::Vector3d dpE = z_i.cross(p_E - kin.p_B_joint(i));
      for (int j = 0; j < n; ++j) {
        if (J6_.col(j).squaredNorm() == 0.0) continue;
        const Eigen::Vector3d z_j = kin.axis_B(j);
        Eigen::Vector3d dlin, dang;
        if (i < j) {
          dang = z_i.cross(z_j);
          dlin = dang.cross(p_E - kin.p_B_joint(j)) + z_j.cross(z_i.cross(p_E - kin.p_B_joint(j)));
        } else {
          dang.setZero();
          dlin = z_j.cross(dpE);
        }
        g += Jpinv_.col(j).head<3>().dot(dlin);
        if (rows_ == 6) g += Jpinv_.col(j).tail<3>().dot(dang);
      }
    }
    J(0, i) = w_ * g;
  }
}

}  // namespace setik
