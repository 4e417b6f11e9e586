// What setik_ros receives, on the spinner's callback threads: joint states into the history
// and the newest-state slot, depth frames and camera infos into one slot per camera (taken by
// the perception thread), goals, goal poses, twists and joint jogs (in the base frame, through
// tf) into the pending slot the control thread applies, and the ~stop/~start services.
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TwistStamped.h>
#include <ros/ros.h>
#include <std_msgs/Float64MultiArray.h>
#include <tf2/exceptions.h>

#include <mutex>
#include <string>
#include <utility>

#include "setik/error.hpp"
#include "setik_ros_node.hpp"

namespace setik::ros1 {

void Node::subscribe() {
  js_sub_ = nh_.subscribe<sensor_msgs::JointState>(joint_state_topic_, 10, [this](const sensor_msgs::JointState::ConstPtr& m) { onJointState(*m); },
                                                   ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
  for (std::size_t c = 0; c < cameras_.size(); ++c) {
    Camera& cam = *cameras_[c];
    cam.image_sub = nh_.subscribe<sensor_msgs::Image>(cam.session.depth_topic, 2,
                                                      [this, c](const sensor_msgs::Image::ConstPtr& m) { onImage(c, *m); },
                                                      ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
    cam.info_sub = nh_.subscribe<sensor_msgs::CameraInfo>(cam.session.info_topic, 2,
                                                          [this, c](const sensor_msgs::CameraInfo::ConstPtr& m) { onInfo(c, *m); });
  }
  goal_sub_ = pnh_.subscribe<geometry_msgs::PointStamped>(goal_topic_, 2, [this](const geometry_msgs::PointStamped::ConstPtr& m) {
    Eigen::Isometry3d X;
    if (!toBase(m->header.frame_id, X)) return;
    std::lock_guard<std::mutex> lock(goal_mutex_);
    pending_target_ = X * Eigen::Vector3d(m->point.x, m->point.y, m->point.z);
    pending_rotation_.reset();
  });
  goal_pose_sub_ = pnh_.subscribe<geometry_msgs::PoseStamped>(goal_pose_topic_, 2, [this](const geometry_msgs::PoseStamped::ConstPtr& m) {
    Eigen::Isometry3d X;
    if (!toBase(m->header.frame_id, X)) return;
    const auto& p = m->pose;
    std::lock_guard<std::mutex> lock(goal_mutex_);
    pending_target_ = X * Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
    pending_rotation_ = Eigen::Quaterniond(X.linear()) * Eigen::Quaterniond(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
  });
  twist_sub_ = pnh_.subscribe<geometry_msgs::TwistStamped>(twist_topic_, 10, [this](const geometry_msgs::TwistStamped::ConstPtr& m) {
    const auto& tw = m->twist;
    Eigen::Vector3d v(tw.linear.x, tw.linear.y, tw.linear.z), w(tw.angular.x, tw.angular.y, tw.angular.z);
    const std::string& frame = m->header.frame_id;
    std::lock_guard<std::mutex> lock(goal_mutex_);
    pending_twist_time_ = secondsSince(ros::Time::now(), epoch_);
    pending_twist_tip_frame_ = frame == config_.model->tipLink();
    if (!pending_twist_tip_frame_) {
      Eigen::Isometry3d X;
      if (!toBase(frame, X)) return;
      v = X.linear() * v;
      w = X.linear() * w;
    }
    pending_twist_ = std::make_pair(v, w);
  });
  jog_sub_ = pnh_.subscribe<std_msgs::Float64MultiArray>(jog_topic_, 10, [this](const std_msgs::Float64MultiArray::ConstPtr& m) {
    if (m->data.size() != command_order_.size()) {
      ROS_WARN_THROTTLE(1.0, "setik_ros: %s has %zu values, expected %zu (command_joints order, rad/s): ignored",
                        jog_topic_.c_str(), m->data.size(), command_order_.size());
      return;
    }
    Eigen::VectorXd qdot = Eigen::VectorXd::Zero(config_.model->dof());
    for (std::size_t k = 0; k < command_order_.size(); ++k) qdot[command_order_[k]] = m->data[k];
    std::lock_guard<std::mutex> lock(goal_mutex_);
    pending_jog_time_ = secondsSince(ros::Time::now(), epoch_);
    pending_jog_ = qdot;
  });
}

// Pose of `frame` in the base frame ("" = base). False (with a warning) when tf cannot tell.
bool Node::toBase(const std::string& frame, Eigen::Isometry3d& X) {
  X = Eigen::Isometry3d::Identity();
  if (frame.empty() || frame == base_frame_) return true;
  try {
    X = toIsometry(tf_.lookupTransform(base_frame_, frame, ros::Time(0), ros::Duration(tf_timeout_s_)).transform);
    return true;
  } catch (const tf2::TransformException& e) {
    ROS_WARN_THROTTLE(1.0, "setik_ros: goal in frame '%s' ignored: %s", frame.c_str(), e.what());
    return false;
  }
}

bool Node::onStop(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  return setPendingStop(true, "stopped: zero commands until ~start", res);
}
bool Node::onStart(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  return setPendingStop(false, "released", res);
}
bool Node::setPendingStop(bool stop, const char* message, std_srvs::Trigger::Response& res) {
  std::lock_guard<std::mutex> lock(goal_mutex_);
  pending_stop_ = stop;
  res.success = true;
  res.message = message;
  return true;
}

void Node::onJointState(const sensor_msgs::JointState& m) {
  if (!jsmap_->read(m, q_scratch_)) {
    ROS_WARN_THROTTLE(2.0, "setik_ros: %s lacks joints [%s] or has non-finite positions: ignored",
                      joint_state_topic_.c_str(), jsmap_->missing().c_str());
    return;
  }
  if (m.header.stamp.isZero())
    ROS_WARN_ONCE("setik_ros: %s has no header.stamp: its receive time is used, which a replay of a bag "
                  "cannot reproduce exactly (the recorder's receive time differs)", joint_state_topic_.c_str());
  const ros::Time stamp = m.header.stamp.isZero() ? ros::Time::now() : m.header.stamp;
  const double t = secondsSince(stamp, epoch_);
  std::lock_guard<std::mutex> lock(state_mutex_);
  if (!history_->push(t, q_scratch_)) return;  // out of order
  q_latest_ = q_scratch_;
  js_stamp_s_ = t;
  js_stamp_ = stamp;
  js_new_ = true;
  state_cv_.notify_all();
}

void Node::onImage(std::size_t c, const sensor_msgs::Image& m) {
  Camera& cam = *cameras_[c];
  std::lock_guard<std::mutex> lock(frame_mutex_);
  try {
    depthFromImage(m, cam.frame.depth);
  } catch (const Error& e) {
    ++cam.bad;
    cam.last_error = e.what();
    ROS_ERROR_THROTTLE(2.0, "setik_ros: %s", e.what());
    return;
  }
  if (cam.fresh) ++cam.overwritten;  // the perception thread did not take the previous one
  cam.frame.capture_time_s = secondsSince(m.header.stamp, epoch_);
  cam.frame.sequence = m.header.seq;
  cam.stamp = m.header.stamp;
  cam.frame_id = m.header.frame_id;
  cam.fresh = true;
  ++cam.received;
  frame_cv_.notify_one();
}

void Node::onInfo(std::size_t c, const sensor_msgs::CameraInfo& m) {
  try {
    const online::CameraIntrinsics in = intrinsicsFromCameraInfo(m);
    std::lock_guard<std::mutex> lock(frame_mutex_);
    cameras_[c]->intrinsics = in;
    cameras_[c]->has_info = true;
  } catch (const Error& e) {
    ROS_ERROR_THROTTLE(2.0, "setik_ros: %s", e.what());
  }
}

}  // namespace setik::ros1
