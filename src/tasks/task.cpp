#include "setik/tasks/task.hpp"

#include "setik/error.hpp"

namespace setik {

const Thresholds& Task::thresholds() const {
  throw Error("task " + name_, "thresholds", "an equality task has no thresholds");
}

void Task::computeError(const TaskContext& ctx, const Eigen::Ref<const Eigen::VectorXd>& value,
                        Eigen::Ref<Eigen::VectorXd> error) const {
  error = ctx.goal.desired - value;
}

void SetBasedTask::computeError(const TaskContext&, const Eigen::Ref<const Eigen::VectorXd>&,
                                Eigen::Ref<Eigen::VectorXd> error) const {
  error.setZero();
}

}  // namespace setik
