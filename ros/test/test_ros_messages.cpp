// The ROS side's plain pieces, without a master: the kinova_msgs/JointVelocity wire format
// against kinova-ros's (MD5 from its generated code, byte layout from the definition), depth
// and camera-info conversions against hand-built messages, the joint-name mapping, the
// command messages, the session description and the replay's bad-input errors.
#include <gtest/gtest.h>
#include <kinova_msgs/JointVelocity.h>
#include <ros/serialization.h>
#include <rosbag/bag.h>
#include <setik_msgs/Status.h>
#include <std_msgs/String.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "bag_replay.hpp"
#include "conversions.hpp"
#include "session.hpp"
#include "setik/error.hpp"

using namespace setik;
using namespace setik::ros1;
namespace fs = std::filesystem;

namespace {

RobotModelPtr jaco() {
  static RobotModelPtr m = std::make_shared<const RobotModel>(
      RobotModel::fromUrdfFile(std::string(SETIK_SOURCE_DIR) + "/robots/j2s7s300.urdf"));
  return m;
}

sensor_msgs::Image image16(int w, int h, const std::vector<std::uint16_t>& mm, bool big_endian) {
  sensor_msgs::Image img;
  img.width = static_cast<unsigned>(w);
  img.height = static_cast<unsigned>(h);
  img.encoding = "16UC1";
  img.is_bigendian = big_endian;
  img.step = static_cast<unsigned>(2 * w + 4);  // padded rows
  img.data.assign(img.step * img.height, 0xAB);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const std::uint16_t x = mm[static_cast<std::size_t>(v * w + u)];
      std::uint8_t* p = img.data.data() + v * img.step + 2 * u;
      p[big_endian ? 0 : 1] = static_cast<std::uint8_t>(x >> 8);
      p[big_endian ? 1 : 0] = static_cast<std::uint8_t>(x & 0xFF);
    }
  return img;
}

}  // namespace

TEST(KinovaJointVelocity, IsWireCompatibleWithKinovaRos) {
  // kinova-ros's kinova_msgs/JointVelocity: float32 joint1 .. joint7; MD5 from its generated
  // code (the same in rosserial and roseus copies of it).
  EXPECT_STREQ(ros::message_traits::MD5Sum<kinova_msgs::JointVelocity>::value(), "bf16c4e5154848a0767d1aaab0a4796b");
  EXPECT_STREQ(ros::message_traits::DataType<kinova_msgs::JointVelocity>::value(), "kinova_msgs/JointVelocity");
  kinova_msgs::JointVelocity v;
  v.joint1 = 1.5f;
  v.joint4 = -36.0f;
  v.joint7 = 48.0f;
  std::vector<std::uint8_t> buf(ros::serialization::serializationLength(v));
  ASSERT_EQ(buf.size(), 28u);  // 7 float32, nothing else
  ros::serialization::OStream out(buf.data(), static_cast<std::uint32_t>(buf.size()));
  ros::serialization::serialize(out, v);
  float f[7];
  std::memcpy(f, buf.data(), 28);  // little-endian float32 in field order (x86)
  EXPECT_EQ(f[0], 1.5f);
  EXPECT_EQ(f[3], -36.0f);
  EXPECT_EQ(f[6], 48.0f);
}

TEST(Conversions, Depth16InMillimetresEitherByteOrderAndPaddedRows) {
  const std::vector<std::uint16_t> mm = {0, 1, 1000, 4500, 65535, 1234};
  for (bool be : {false, true}) {
    DepthImage d;
    depthFromImage(image16(3, 2, mm, be), d);
    ASSERT_EQ(d.width, 3);
    ASSERT_EQ(d.height, 2);
    EXPECT_EQ(d.at(0, 0), 0.0f);
    EXPECT_FLOAT_EQ(d.at(1, 0), 0.001f);
    EXPECT_FLOAT_EQ(d.at(2, 0), 1.0f);
    EXPECT_FLOAT_EQ(d.at(0, 1), 4.5f);
    EXPECT_FLOAT_EQ(d.at(1, 1), 65.535f);
    EXPECT_FLOAT_EQ(d.at(2, 1), 1.234f);
  }
  // And back: millimetres, rounded.
  DepthImage d;
  d.resize(2, 1);
  d.at(0, 0) = 1.2344f;
  d.at(1, 0) = NAN;
  sensor_msgs::Image img;
  depthToImage16(d, img);
  DepthImage back;
  depthFromImage(img, back);
  EXPECT_FLOAT_EQ(back.at(0, 0), 1.234f);
  EXPECT_EQ(back.at(1, 0), 0.0f);
}

TEST(Conversions, Depth32InMetresAndBadImages) {
  DepthImage d;
  d.resize(3, 1);
  d.at(0, 0) = 0.75f;
  d.at(1, 0) = 2.0f;
  sensor_msgs::Image img;
  depthToImage32(d, img);
  const float nan = NAN, inf = INFINITY;
  std::memcpy(img.data.data() + 4, &nan, 4);
  std::memcpy(img.data.data() + 8, &inf, 4);
  DepthImage back;
  depthFromImage(img, back);
  EXPECT_FLOAT_EQ(back.at(0, 0), 0.75f);
  EXPECT_EQ(back.at(1, 0), 0.0f);  // NaN: no return
  EXPECT_EQ(back.at(2, 0), 0.0f);
  auto message = [](const sensor_msgs::Image& m) {
    DepthImage x;
    try {
      depthFromImage(m, x);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  sensor_msgs::Image bad = img;
  bad.encoding = "rgb8";
  EXPECT_NE(message(bad).find("encoding"), std::string::npos);
  bad = img;
  bad.data.resize(5);
  EXPECT_NE(message(bad).find("data"), std::string::npos);
  bad = img;
  bad.step = 4;
  EXPECT_NE(message(bad).find("step"), std::string::npos);
}

TEST(Conversions, CameraInfoIntrinsics) {
  sensor_msgs::CameraInfo info;
  info.width = 512;
  info.height = 424;
  info.K = {366.38, 0, 255.65, 0, 367.14, 203.98, 0, 0, 1};
  info.distortion_model = "plumb_bob";
  info.D = {0.09, -0.27, 0.0, 0.0, 0.09};
  const online::CameraIntrinsics in = intrinsicsFromCameraInfo(info);
  EXPECT_EQ(in.width, 512);
  EXPECT_DOUBLE_EQ(in.fx, 366.38);
  EXPECT_DOUBLE_EQ(in.cy, 203.98);
  EXPECT_EQ(in.distortion.size(), 5u);
  sensor_msgs::CameraInfo round;
  intrinsicsToCameraInfo(in, round);
  EXPECT_EQ(intrinsicsFromCameraInfo(round), in);
  info.D.assign(5, 0.0);  // a rectified image (iai_kinect2's image_depth_rect)
  EXPECT_TRUE(intrinsicsFromCameraInfo(info).distortion.empty());
  info.distortion_model = "equidistant";
  info.D = {0.1, 0.0, 0.0, 0.0};
  EXPECT_THROW(intrinsicsFromCameraInfo(info), Error);
  info.D.assign(5, 0.0);
  info.binning_x = 2;
  EXPECT_THROW(intrinsicsFromCameraInfo(info), Error);
}

TEST(Conversions, JointStateNamesAreMatchedAndExtraNamesIgnored) {
  JointStateMap map(*jaco());
  sensor_msgs::JointState js;
  for (int j = 7; j >= 1; --j) js.name.push_back("j2s7s300_joint_" + std::to_string(j));  // reversed
  js.name.push_back("j2s7s300_joint_finger_1");
  for (int j = 7; j >= 1; --j) js.position.push_back(0.1 * j);
  js.position.push_back(99.0);
  Eigen::VectorXd q(7);
  ASSERT_TRUE(map.read(js, q));
  for (int j = 0; j < 7; ++j) EXPECT_DOUBLE_EQ(q[j], 0.1 * (j + 1));
  js.position[0] = NAN;
  EXPECT_FALSE(map.read(js, q));
  js.name.erase(js.name.begin() + 2);  // joint 5 missing
  js.position.erase(js.position.begin() + 2);
  js.position[0] = 0.7;
  EXPECT_FALSE(map.read(js, q));
  EXPECT_EQ(map.missing(), "j2s7s300_joint_5");
  EXPECT_THROW(jointOrder(*jaco(), {"j2s7s300_joint_1", "nope"}, "~command_joints"), Error);
  EXPECT_THROW(jointOrder(*jaco(), {"j2s7s300_joint_1", "j2s7s300_joint_1"}, "~command_joints"), Error);
  EXPECT_EQ(jointOrder(*jaco(), {}, "x").size(), 7u);
}

TEST(Session, RoundTripsThroughYaml) {
  Session s;
  s.config_source = "/etc/setik/cell.yaml";
  s.config_yaml = "controller:\n  hierarchy: []\n# a comment: with colon\n";
  s.urdf = "<robot name='x'/>\n";
  s.base_link = "b";
  s.tip_link = "t";
  s.control_rate_hz = 125;
  s.joint_state_timeout_s = 0.016;
  s.command_joints = {"a", "b"};
  s.joint_state_topic = "/js";
  CameraSession c;
  c.depth_topic = "/d";
  c.info_topic = "/i";
  c.from_tf = false;
  c.X_BC.translation() << 1, 2, 3;
  c.X_BC.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  s.cameras.push_back(c);
  s.waypoints = {{0.1, 0.2, 0.3}, {-0.1, 0, 0.5}};
  s.waypoint_laps = 2;
  const Session r = Session::fromYaml(s.toYaml(), "test");
  EXPECT_EQ(r.config_yaml, s.config_yaml);
  EXPECT_EQ(r.urdf, s.urdf);
  EXPECT_EQ(r.command_joints, s.command_joints);
  EXPECT_DOUBLE_EQ(r.control_rate_hz, 125);
  ASSERT_EQ(r.cameras.size(), 1u);
  EXPECT_FALSE(r.cameras[0].from_tf);
  EXPECT_TRUE(r.cameras[0].X_BC.isApprox(c.X_BC, 1e-12));
  ASSERT_EQ(r.waypoints.size(), 2u);
  EXPECT_EQ(r.waypoints[1], s.waypoints[1]);
  EXPECT_EQ(r.waypoint_laps, 2);
  EXPECT_THROW(Session::fromYaml("just: text", "test"), Error);
}

TEST(Replay, BadBagsAreClearErrors) {
  ros::Time::init();
  const fs::path dir = fs::temp_directory_path() / ("setik_replay_bad_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string not_bag = (dir / "not.bag").string();
  std::ofstream(not_bag) << "hello";
  auto message = [](const std::string& path) {
    try {
      replayBag(path);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(not_bag).find("cannot be read as a ROS bag"), std::string::npos) << message(not_bag);
  EXPECT_NE(message((dir / "missing.bag").string()).find("missing.bag"), std::string::npos);
  // A bag of one string message on `topic`.
  auto stringBag = [&](const std::string& name, const std::string& topic, const std::string& text) {
    const std::string path = (dir / name).string();
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    std_msgs::String s;
    s.data = text;
    bag.write(topic, ros::Time(1.0), s);
    return path;
  };
  // A bag without the node's session.
  const std::string no_session = stringBag("no_session.bag", "/chatter", "x");
  EXPECT_NE(message(no_session).find("no setik_ros session"), std::string::npos) << message(no_session);
  // A session that is not one.
  const std::string bad_session = stringBag("bad_session.bag", "/setik_ros/session", "setik_session: 99\n");
  EXPECT_NE(message(bad_session).find("version"), std::string::npos) << message(bad_session);
  fs::remove_all(dir);
}
