#include "setik/tasks/link_point.hpp"

#include "task_util.hpp"

namespace setik {

LinkPoint::LinkPoint(const RobotModel& model, const std::string& link, const Eigen::Vector3d& p_link,
                     const std::string& source)
    : LinkPoint(model, detail::resolveLink(model, link, source, "link"), p_link) {}

LinkPoint::LinkPoint(const RobotModel& model, int link_index, const Eigen::Vector3d& p_link)
    : link_(link_index), p_link_(p_link), Jp_(Eigen::Matrix3Xd::Zero(3, model.dof())) {}

}  // namespace setik
