// setik_ros_sim — setik's simulator as a ROS robot and depth camera, driven by a scenario file
// (docs/ros.md, "The fake robot"):
//   arm      (a steady-clock thread at ~rate_hz, 100 Hz) each tick takes one command from the
//            queue of received commands and integrates it with the scenario's arm model
//            (World / ArmSimulator: velocity limits, actuator lag) for one period — each
//            command is a pulse of one period, as on the Kinova driver: when commands stop,
//            the arm stops — then publishes the joint state (the arm's joints, plus the
//            finger names a Kinova driver adds) and the true distance of every control point
//            to the nearest solid (~true_distances, for tests);
//   cameras  (a second thread) every camera of the scenario at its rate renders the World
//            (objects, the people at their timeline's time, the arm's visual geometry) with
//            Kinect noise (SimulatedDepthCamera) and publishes depth (16UC1, mm) and
//            camera_info stamped with the capture time, ~camera_latency_s later;
//   tf       the cameras' poses as static transforms from the arm's base link.
// The people follow their timeline in ROS time from the simulator's start. Services
// ~enable_camera and ~enable_joint_states (std_srvs/SetBool) stop and resume publishing, to
// test the node's reaction to a dead camera or driver. The scenario's `faults:` are not used.
#include <geometry_msgs/TransformStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_srvs/SetBool.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <atomic>
#include <chrono>
#include <deque>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>

#include "command_io.hpp"
#include "conversions.hpp"
#include "setik/error.hpp"
#include "setik/sim/scenario_loader.hpp"
#include "setik/sim/simulated_camera.hpp"
#include "setik/sim/world.hpp"

namespace setik::ros1 {

namespace {

using Clock = std::chrono::steady_clock;

std::string defaultScenario() {
  for (const char* p : {SETIK_INSTALLED_SCENARIO, SETIK_SOURCE_SCENARIO})
    if (std::filesystem::exists(p)) return p;
  return SETIK_SOURCE_SCENARIO;
}

template <class T>
T param(ros::NodeHandle& pnh, const std::string& name, const T& fallback) {
  T v;
  return pnh.getParam(name, v) ? v : fallback;
}

struct SimCamera {
  std::unique_ptr<sim::SimulatedDepthCamera> camera;
  ros::Publisher image_pub, info_pub;
  std::string frame_id;
  sensor_msgs::Image image;
  sensor_msgs::CameraInfo info;
  double period_s = 1.0 / 30.0;
  double next_s = 0.0;
  std::uint64_t frames = 0;
};

}  // namespace

class SimNode {
 public:
  SimNode() : pnh_("~") {
    scenario_ = sim::loadScenario(param<std::string>(pnh_, "scenario", defaultScenario()));
    for (const std::string& w : scenario_.warnings) ROS_WARN("setik_ros_sim: %s", w.c_str());
    world_.emplace(scenario_);
    const RobotModel& model = *scenario_.model;
    rate_hz_ = param(pnh_, "rate_hz", scenario_.control_rate_hz);
    if (!(rate_hz_ >= 1 && rate_hz_ <= 2000)) throw Error("~rate_hz", "", "must be within [1, 2000] Hz");
    latency_s_ = param(pnh_, "camera_latency_s", 0.0);
    if (!(latency_s_ >= 0 && latency_s_ < 1)) throw Error("~camera_latency_s", "", "must be within [0, 1) s");
    buffer_ = static_cast<std::size_t>(std::max(1, param(pnh_, "command_buffer", 2000)));
    const auto command_joints = param<std::vector<std::string>>(pnh_, "command_joints", {});
    const CommandType type = parseCommandType(param<std::string>(pnh_, "command_type", "kinova"), "~command_type");
    const std::string command_topic = param<std::string>(pnh_, "command_topic", "/j2s7s300_driver/in/joint_velocity");
    const std::string js_topic = param<std::string>(pnh_, "joint_state_topic", "/j2s7s300_driver/out/joint_state");
    const auto extra = param<std::vector<std::string>>(
        pnh_, "extra_joint_names", {"j2s7s300_joint_finger_1", "j2s7s300_joint_finger_2", "j2s7s300_joint_finger_3"});

    for (const auto& j : model.joints()) js_.name.push_back(j.name);
    for (const auto& n : extra) js_.name.push_back(n);
    js_.position.assign(js_.name.size(), 0.0);
    js_.velocity.assign(js_.name.size(), 0.0);
    js_.effort.assign(js_.name.size(), 0.0);
    truth_.data.assign(scenario_.controller.control_points.size(), 0.0);
    js_pub_ = nh_.advertise<sensor_msgs::JointState>(js_topic, 10);
    truth_pub_ = pnh_.advertise<std_msgs::Float64MultiArray>("true_distances", 10);
    commands_.emplace(nh_, command_topic, type, jointOrder(model, command_joints, "~command_joints"), model.dof(),
                      [this](const Eigen::VectorXd& qdot) {
                        std::lock_guard<std::mutex> lock(queue_mutex_);
                        if (queue_.size() < buffer_) queue_.push_back(qdot);
                        else ++commands_dropped_;
                        ++commands_received_;
                      });

    std::vector<geometry_msgs::TransformStamped> tfs;
    for (std::size_t c = 0; c < scenario_.cameras.size(); ++c) {
      const sim::SimulatedCameraConfig& cfg = scenario_.cameras[c];
      auto cam = std::make_unique<SimCamera>();
      cam->camera = std::make_unique<sim::SimulatedDepthCamera>(cfg, scenario_.seed, c);
      cam->frame_id = cfg.name + "_ir_optical_frame";
      cam->image_pub = nh_.advertise<sensor_msgs::Image>("/" + cfg.name + "/sd/image_depth_rect", 2);
      cam->info_pub = nh_.advertise<sensor_msgs::CameraInfo>("/" + cfg.name + "/sd/camera_info", 2);
      cam->period_s = 1.0 / cfg.rate_hz;
      online::CameraIntrinsics in{cfg.width, cfg.height, cfg.fx, cfg.fy, cfg.cx, cfg.cy, cfg.distortion};
      intrinsicsToCameraInfo(in, cam->info);
      cam->info.header.frame_id = cam->image.header.frame_id = cam->frame_id;
      geometry_msgs::TransformStamped t;
      t.header.stamp = ros::Time::now();
      t.header.frame_id = model.baseLink();
      t.child_frame_id = cam->frame_id;
      t.transform = toTransform(cfg.X_BC);
      tfs.push_back(t);
      cameras_.push_back(std::move(cam));
    }
    tf_.sendTransform(tfs);
    camera_srv_ = pnh_.advertiseService("enable_camera", &SimNode::onEnableCamera, this);
    js_srv_ = pnh_.advertiseService("enable_joint_states", &SimNode::onEnableJointStates, this);

    start_ = ros::Time::now();
    pnh_.setParam("start_time", start_.toSec());
    ROS_INFO("setik_ros_sim: %s, %zu camera(s), %zu people; t = 0 at %.3f; commands (%s) on %s, joint states on %s",
             scenario_.name.c_str(), cameras_.size(), scenario_.people.size(), start_.toSec(), toString(type),
             command_topic.c_str(), js_topic.c_str());
    arm_thread_ = std::thread([this] { armThread(); });
    camera_thread_ = std::thread([this] { cameraThread(); });
  }

  ~SimNode() {
    running_ = false;
    if (arm_thread_.joinable()) arm_thread_.join();
    if (camera_thread_.joinable()) camera_thread_.join();
    ROS_INFO("setik_ros_sim: %ld commands received, %ld dropped (buffer full)", commands_received_, commands_dropped_);
  }

 private:
  double simTime() const { return (ros::Time::now() - start_).toSec(); }

  bool onEnableCamera(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
    return enable(camera_on_, "camera", req, res);
  }
  bool onEnableJointStates(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
    return enable(js_on_, "joint states", req, res);
  }
  // A SetBool service turning one output on or off (a test's fault: a silent camera or arm).
  bool enable(std::atomic<bool>& on, const char* what, std_srvs::SetBool::Request& req,
              std_srvs::SetBool::Response& res) {
    on = req.data;
    res.success = true;
    res.message = std::string(what) + (req.data ? " publishing" : " silent");
    ROS_INFO("setik_ros_sim: %s at t = %.3f", res.message.c_str(), simTime());
    return true;
  }

  void armThread() {
    const RobotModel& model = *scenario_.model;
    const double dt = 1.0 / rate_hz_;
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(dt));
    Eigen::VectorXd qdot = Eigen::VectorXd::Zero(model.dof());
    const auto& cps = scenario_.controller.control_points;
    auto next = Clock::now() + period;
    while (running_ && ros::ok()) {
      std::this_thread::sleep_until(next);
      // One tick per period; after a stall, the missed ticks are run at once (the arm's time
      // stays with the wall clock), each with its own command pulse.
      int ticks = 0;
      while (Clock::now() >= next && ticks < 50) {
        next += period;
        ++ticks;
      }
      for (int k = 0; k < ticks; ++k) {
        {
          std::lock_guard<std::mutex> lock(queue_mutex_);
          if (!queue_.empty()) {
            qdot = queue_.front();
            queue_.pop_front();
          } else {
            qdot.setZero();  // no command for this period: the arm stops
          }
        }
        std::lock_guard<std::mutex> lock(world_mutex_);
        world_->stepArm(qdot, dt);
      }
      const ros::Time now = ros::Time::now();
      {
        std::lock_guard<std::mutex> lock(world_mutex_);
        world_->update((now - start_).toSec());
        for (int j = 0; j < model.dof(); ++j) {
          js_.position[static_cast<std::size_t>(j)] = world_->q()[j];
          js_.velocity[static_cast<std::size_t>(j)] = world_->armSimulator().qdot()[j];
        }
        for (std::size_t i = 0; i < cps.size(); ++i)
          truth_.data[i] = world_->distanceToObstacles(world_->arm().X_B_link(cps[i].link_index) * cps[i].p_link);
      }
      if (!js_on_) continue;
      js_.header.stamp = now;
      ++js_.header.seq;
      js_pub_.publish(js_);
      truth_pub_.publish(truth_);
    }
  }

  void cameraThread() {
    std::vector<Shape> shapes;
    std::vector<Plane> planes;
    while (running_ && ros::ok()) {
      // The camera due first.
      SimCamera* due = nullptr;
      for (auto& c : cameras_)
        if (!due || c->next_s < due->next_s) due = c.get();
      if (!due) return;
      const double wait = due->next_s - simTime();
      if (wait > 0) {
        std::this_thread::sleep_for(std::chrono::duration<double>(std::min(wait, 0.05)));
        continue;
      }
      const double t_c = simTime();
      due->next_s += due->period_s;
      if (due->next_s < t_c) due->next_s = t_c + due->period_s;  // fell behind: skip frames
      if (!camera_on_) continue;
      {
        std::lock_guard<std::mutex> lock(world_mutex_);
        world_->update(t_c);
        const auto s = world_->renderShapes();
        shapes.assign(s.begin(), s.end());
        planes.assign(world_->planes().begin(), world_->planes().end());
      }
      due->camera->capture(shapes, planes, due->frames++);
      const ros::Time stamp = start_ + ros::Duration(t_c);
      depthToImage16(due->camera->depth(), due->image);
      due->image.header.stamp = due->info.header.stamp = stamp;
      const double publish_at = t_c + latency_s_;
      while (simTime() < publish_at && running_) std::this_thread::sleep_for(std::chrono::microseconds(500));
      due->image_pub.publish(due->image);
      due->info_pub.publish(due->info);
    }
  }

  ros::NodeHandle nh_, pnh_;
  sim::Scenario scenario_;
  std::mutex world_mutex_;
  std::optional<sim::World> world_;
  double rate_hz_ = 100, latency_s_ = 0;
  ros::Time start_;

  std::mutex queue_mutex_;
  std::deque<Eigen::VectorXd> queue_;
  std::size_t buffer_ = 2000;
  long commands_received_ = 0, commands_dropped_ = 0;
  std::optional<CommandSubscriber> commands_;

  sensor_msgs::JointState js_;
  std_msgs::Float64MultiArray truth_;
  ros::Publisher js_pub_, truth_pub_;
  std::vector<std::unique_ptr<SimCamera>> cameras_;
  tf2_ros::StaticTransformBroadcaster tf_;
  ros::ServiceServer camera_srv_, js_srv_;
  std::atomic<bool> running_{true}, camera_on_{true}, js_on_{true};
  std::thread arm_thread_, camera_thread_;
};

}  // namespace setik::ros1

int main(int argc, char** argv) {
  ros::init(argc, argv, "setik_ros_sim");
  try {
    ros::NodeHandle nh;
    setik::ros1::SimNode node;
    ros::AsyncSpinner spinner(1);
    spinner.start();
    ros::waitForShutdown();
  } catch (const setik::Error& e) {
    ROS_FATAL("setik_ros_sim: %s", e.what());
    std::fprintf(stderr, "setik_ros_sim: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
