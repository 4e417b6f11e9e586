#pragma once
// setik_ros's node (docs/ros.md): one class, its member functions defined by job —
//   setik_ros.cpp         construction (the workers started), the publishers, services and
//                         timers, shutdown, main;
//   node_params.cpp       the ~parameters: the configuration, cameras, topics, the session;
//   node_inputs.cpp       the subscriptions and their callbacks (joint states, depth frames,
//                         camera infos, goals, twists, jogs) and the ~stop/~start services;
//   perception_worker.cpp the perception thread (frames to obstacles);
//   control_worker.cpp    the control thread (one step of the loop per period);
//   status_message.cpp    the ~status message the control thread publishes;
//   visualisation.cpp     the ~markers and /diagnostics timers.
// The threads, and what each reads and writes, are described in setik_ros.cpp.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <setik_msgs/Status.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "command_io.hpp"
#include "conversions.hpp"
#include "session.hpp"
#include "setik/online/control_loop.hpp"
#include "setik/online/joint_state_history.hpp"
#include "setik/online/live_perception.hpp"

namespace setik::ros1 {

// Set by SIGINT/SIGTERM (setik_ros.cpp): the control thread then publishes zero commands and
// stops.
extern std::atomic<bool> g_signal;

class Node {
 public:
  // Reads the parameters, advertises and subscribes, and starts the perception and control
  // threads. Throws setik::Error on a bad parameter or configuration.
  Node();
  // Stops and joins the threads.
  ~Node();

  void requestShutdown() { shutdown_ = true; }
  // The control thread has sent its zero commands and stopped.
  bool done() const { return done_; }

 private:
  static constexpr double kNoFrame = -std::numeric_limits<double>::infinity();  // a stamp before any frame [s]

  struct Camera {
    CameraSession session;
    ros::Subscriber image_sub, info_sub;
    ros::Publisher filtered_pub;
    // guarded by Node::frame_mutex_
    DepthFrame frame;
    bool fresh = false;
    std::string frame_id;
    ros::Time stamp;
    online::CameraIntrinsics intrinsics;
    bool has_info = false;
    long received = 0, overwritten = 0, bad = 0;
    std::string last_error;
  };

  // What the marker and diagnostics timers read: written by the control thread every cycle.
  struct Snapshot {
    ControlOutput out;
    std::vector<Eigen::Vector3d> p_cp;
    std::vector<ObstacleInput> obstacles;
    Eigen::Vector3d p_ee = Eigen::Vector3d::Zero(), target = Eigen::Vector3d::Zero();
    Status status = Status::StateStale;
    double joint_state_age_s = 0, perception_age_s = 0, compute_us = 0;
    online::GoalSource source = online::GoalSource::Configured;
    long cycles = 0, overruns = 0;
  };

  // ------------------------------------------------------------------ setup (node_params.cpp)
  // The ~parameters into the configuration, the cameras, the topics and the session.
  void readParameters();
  // The control loop's period and timeouts from the parameters.
  online::ControlLoopOptions loopOptions() const;

  // ------------------------------------------------------------------ publishers (setik_ros.cpp)
  // The command, ~status, ~markers, /diagnostics, ~session (latched) and ~filtered_depth
  // publishers, the ~stop/~start services and the marker and diagnostics timers.
  void advertise();

  // ------------------------------------------------------------------ inputs (node_inputs.cpp)
  // The joint-state, depth, camera-info, goal, goal-pose, twist and jog subscriptions.
  void subscribe();
  // Pose of `frame` in the base frame; false (with a warning) when tf cannot tell.
  bool toBase(const std::string& frame, Eigen::Isometry3d& X);
  // ~stop: zero commands until ~start; ~start: released.
  bool onStop(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);
  bool onStart(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);
  // What both do: pending_stop_ under goal_mutex_ (the control worker hands it to the loop with
  // the other pending inputs), and the service's answer.
  bool setPendingStop(bool stop, const char* message, std_srvs::Trigger::Response& res);
  // Callbacks: a joint state into the history, a depth frame or camera info into its camera's slot.
  void onJointState(const sensor_msgs::JointState& m);
  void onImage(std::size_t c, const sensor_msgs::Image& m);
  void onInfo(std::size_t c, const sensor_msgs::CameraInfo& m);

  // ------------------------------------------------------------------ perception thread (perception_worker.cpp)
  // Until shutdown: each new frame perceived, its obstacles handed to the control thread.
  void perceptionThread();

  // ------------------------------------------------------------------ control thread (control_worker.cpp)
  // Until the zero commands after shutdown are sent: one control step per period.
  void controlThread();
  // The goals, twists, jogs and stop received since the last cycle into the loop.
  void applyPendingGoals(online::ControlLoop& loop);

  // ------------------------------------------------------------------ ~status (status_message.cpp)
  // The status message's names and arrays, sized once.
  void prepareStatus(setik_msgs::Status& s) const;
  // The status of the step just taken, stamped `sent`.
  void fillStatus(setik_msgs::Status& s, const ros::Time& sent, const std::vector<double>& camera_stamps_s) const;

  // ------------------------------------------------------------------ markers, diagnostics (visualisation.cpp)
  // The snapshot sized once; the control points and walls the markers draw.
  void prepareSnapshot();
  // Timers: ~markers (when subscribed) and /diagnostics, from the snapshot.
  void publishMarkers();
  void publishDiagnostics();

  struct WallMarker {
    int task;
    Eigen::Vector3d normal_B, point_B;
  };

  ros::NodeHandle nh_, pnh_;
  ros::Time epoch_;
  online::OnlineConfig config_;
  Session session_;
  double rate_hz_ = 100, js_timeout_s_ = 0.02, command_timeout_s_ = 0.1, tf_timeout_s_ = 0.05;
  double marker_rate_hz_ = 10, diagnostics_rate_hz_ = 1;
  int status_every_ = 1, shutdown_zero_cycles_ = 10;
  bool publish_filtered_ = true;
  std::string base_frame_, joint_state_topic_, command_topic_, goal_topic_, goal_pose_topic_, twist_topic_, jog_topic_;
  CommandType command_type_ = CommandType::Kinova;
  std::vector<std::string> command_joints_;
  std::vector<int> command_order_;
  std::vector<std::unique_ptr<Camera>> cameras_;

  std::optional<online::ControlLoop> loop_;              // control thread only
  std::optional<online::LivePerception> perception_;     // perception thread only
  std::optional<JointStateMap> jsmap_;                   // joint-state callback only
  Eigen::VectorXd q_scratch_;

  std::mutex state_mutex_;  // history_, q_latest_, js_*
  std::condition_variable state_cv_;  // a joint state arrived
  std::optional<online::JointStateHistory> history_;
  Eigen::VectorXd q_latest_;
  double js_stamp_s_ = 0.0;
  ros::Time js_stamp_;
  bool js_new_ = false;

  std::mutex frame_mutex_;  // the cameras' frame slots
  std::condition_variable frame_cv_;

  std::mutex obstacle_mutex_;
  std::vector<ObstacleInput> obstacles_shared_;
  std::vector<double> camera_stamps_shared_;  // per camera: capture time of its newest perceived frame [s]
  bool obstacles_new_ = false;

  std::mutex goal_mutex_;
  std::optional<Eigen::Vector3d> pending_target_;
  std::optional<Eigen::Quaterniond> pending_rotation_;
  std::optional<std::pair<Eigen::Vector3d, Eigen::Vector3d>> pending_twist_;
  bool pending_twist_tip_frame_ = false;
  double pending_twist_time_ = 0.0, pending_jog_time_ = 0.0;
  std::optional<Eigen::VectorXd> pending_jog_;
  bool pending_stop_ = false;
  struct AppliedInputs {  // control thread only: what applyPendingGoals gave the loop since the last status
    std::uint8_t inputs = 0;  // setik_msgs::Status::INPUT_* bits
    Eigen::Vector3d target = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
    std::optional<Eigen::Quaterniond> rotation;
    Eigen::VectorXd jog;
    double twist_time_s = 0.0, jog_time_s = 0.0;  // their receive times [s since the epoch]
  } applied_;

  std::mutex snap_mutex_;
  Snapshot snap_;
  std::vector<std::pair<int, int>> cp_task_;  // (control point, its obstacle task)
  std::vector<WallMarker> walls_;
  ros::WallTime last_diag_wall_;
  long last_diag_cycles_ = 0;

  std::atomic<long> frames_perceived_{0}, frames_without_state_{0}, tf_failures_{0};
  std::atomic<double> perception_ms_{0.0};

  std::optional<CommandPublisher> command_;
  ros::Publisher status_pub_, marker_pub_, diag_pub_, session_pub_;
  ros::Subscriber js_sub_, goal_sub_, goal_pose_sub_, twist_sub_, jog_sub_;
  ros::ServiceServer stop_srv_, start_srv_;
  ros::WallTimer marker_timer_, diag_timer_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_;

  std::atomic<bool> shutdown_{false}, done_{false};
  std::thread perception_thread_, control_thread_;
};

}  // namespace setik::ros1
