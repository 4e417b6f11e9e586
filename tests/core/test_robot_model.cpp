// RobotModel's URDF loader: chain selection, limits, geometry, extensions, and the errors for
// every bad input in tests/data/bad_*.urdf. Expected values come from the URDF texts themselves
// (and the public datasheets they were written from), not from earlier runs of the loader.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "setik/error.hpp"
#include "setik/kinematics.hpp"
#include "setik/robot_model.hpp"
#include "support/bad_input.hpp"

namespace {

using setik::JointType;
using setik::RobotModel;
using setik::ShapeType;
using setik::test_support::errorOf;
using testing::AllOf;
using testing::HasSubstr;

const std::string kData = SETIK_TEST_DATA_DIR;
const std::string kRobots = std::string(SETIK_SOURCE_DIR) + "/robots";
const std::string kJaco = kRobots + "/j2s7s300.urdf";
const std::string kIiwa = kRobots + "/iiwa14.urdf";
const std::string kSpecial = kData + "/special_chain.urdf";
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = M_PI / 180.0;

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// ------------------------------------------------------------------ chain selection

TEST(RobotModel, JacoDefaultsToRootAndSingleLeaf) {
  const auto m = RobotModel::fromUrdfFile(kJaco);
  EXPECT_EQ(m.name(), "j2s7s300");
  EXPECT_EQ(m.baseLink(), "j2s7s300_link_base");
  EXPECT_EQ(m.tipLink(), "j2s7s300_end_effector");
  EXPECT_EQ(m.dof(), 7);
  EXPECT_EQ(m.numLinks(), 9);  // base, link_1..7, end effector
  for (int j = 0; j < 7; ++j) {
    EXPECT_EQ(m.joint(j).name, "j2s7s300_joint_" + std::to_string(j + 1));
    EXPECT_EQ(m.joint(j).link_index, j + 1);
    EXPECT_EQ(m.link(j + 1).joint_index, j);
    EXPECT_EQ(m.jointIndex(m.joint(j).name), j);
  }
  EXPECT_EQ(m.link(8).joint_type, JointType::Fixed);
  EXPECT_EQ(m.link(8).joint_index, -1);
  EXPECT_EQ(m.link(0).joint_name, "");
}

TEST(RobotModel, JacoLimitsFromDesignTable) {
  const auto m = RobotModel::fromUrdfFile(kJaco);
  // Joints 1, 3, 5, 7 continuous: no position limits.
  for (int j : {0, 2, 4, 6}) {
    EXPECT_EQ(m.joint(j).type, JointType::Continuous) << j;
    EXPECT_FALSE(m.joint(j).has_position_limits);
    EXPECT_EQ(m.lowerLimits()[j], -kInf);
    EXPECT_EQ(m.upperLimits()[j], kInf);
  }
  // Joints 2, 4, 6 revolute: 47..313, 30..330, 65..295 deg.
  const double lo[] = {47, 30, 65}, hi[] = {313, 330, 295};
  for (int k = 0; k < 3; ++k) {
    const int j = 1 + 2 * k;
    EXPECT_EQ(m.joint(j).type, JointType::Revolute);
    EXPECT_TRUE(m.joint(j).has_position_limits);
    EXPECT_NEAR(m.lowerLimits()[j], lo[k] * kDeg, 1e-6);
    EXPECT_NEAR(m.upperLimits()[j], hi[k] * kDeg, 1e-6);
  }
  // 36 deg/s for joints 1-4, 48 deg/s for 5-7.
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(m.velocityLimits()[j], (j < 4 ? 36 : 48) * kDeg, 1e-6) << j;
}

TEST(RobotModel, IiwaLimitsFromDatasheet) {
  const auto m = RobotModel::fromUrdfFile(kIiwa);
  EXPECT_EQ(m.baseLink(), "iiwa_link_0");
  EXPECT_EQ(m.tipLink(), "iiwa_link_ee");
  ASSERT_EQ(m.dof(), 7);
  const double range[] = {170, 120, 170, 120, 170, 120, 175};
  const double speed[] = {85, 85, 100, 75, 130, 135, 135};
  for (int j = 0; j < 7; ++j) {
    EXPECT_EQ(m.joint(j).type, JointType::Revolute);
    EXPECT_NEAR(m.lowerLimits()[j], -range[j] * kDeg, 1e-8) << j;
    EXPECT_NEAR(m.upperLimits()[j], range[j] * kDeg, 1e-8) << j;
    EXPECT_NEAR(m.velocityLimits()[j], speed[j] * kDeg, 1e-8) << j;
  }
}

TEST(RobotModel, ShippedRobotsHaveCollisionGeometryOnEveryMovingLink) {
  for (const auto& path : {kJaco, kIiwa}) {
    const auto m = RobotModel::fromUrdfFile(path);
    for (int i = 0; i < m.numLinks(); ++i) {
      if (i + 1 == m.numLinks() && m.link(i).joint_type == JointType::Fixed) continue;  // tip frame
      EXPECT_FALSE(m.link(i).collision.empty()) << path << " " << m.link(i).name;
      EXPECT_FALSE(m.link(i).visual.empty()) << path << " " << m.link(i).name;
    }
  }
}

TEST(RobotModel, ExplicitBaseAndTip) {
  const auto m = RobotModel::fromUrdfFile(kJaco, "j2s7s300_link_2", "j2s7s300_link_5");
  EXPECT_EQ(m.baseLink(), "j2s7s300_link_2");
  EXPECT_EQ(m.tipLink(), "j2s7s300_link_5");
  EXPECT_EQ(m.numLinks(), 4);
  ASSERT_EQ(m.dof(), 3);
  EXPECT_EQ(m.joint(0).name, "j2s7s300_joint_3");
  EXPECT_EQ(m.joint(2).name, "j2s7s300_joint_5");
  EXPECT_EQ(m.link(0).joint_name, "");  // joint 2 lies above the chosen base
  EXPECT_TRUE(m.link(0).X_parent_joint.isApprox(Eigen::Isometry3d::Identity()));
}

TEST(RobotModel, ExplicitBaseOnlyLooksAtTheLeavesBelowIt) {
  // Below wrist_spacer there is one leaf (tool_tip); below link_5 two (tool_tip, finger).
  const auto m = RobotModel::fromUrdfFile(kSpecial, "wrist_spacer");
  EXPECT_EQ(m.baseLink(), "wrist_spacer");
  EXPECT_EQ(m.tipLink(), "tool_tip");
  EXPECT_EQ(m.dof(), 1);
  EXPECT_THAT(errorOf([] { RobotModel::fromUrdfFile(kSpecial, "link_5"); }),
              AllOf(HasSubstr("ambiguous"), HasSubstr("finger"), HasSubstr("tool_tip")));
}

TEST(RobotModel, BaseEqualToTipGivesAZeroJointChain) {
  const auto m = RobotModel::fromUrdfFile(kJaco, "j2s7s300_link_3", "j2s7s300_link_3");
  EXPECT_EQ(m.numLinks(), 1);
  EXPECT_EQ(m.dof(), 0);
}

TEST(RobotModel, AmbiguousTipIsAnErrorListingTheLeaves) {
  const std::string msg = errorOf([] { RobotModel::fromUrdfFile(kSpecial); });
  EXPECT_THAT(msg, AllOf(HasSubstr(kSpecial), HasSubstr("ambiguous"), HasSubstr("tool_tip"),
                         HasSubstr("camera_optical"), HasSubstr("finger")));
  // A base below the branch points leaves one leaf: no ambiguity.
  const auto m = RobotModel::fromUrdfFile(kSpecial, "link_6");
  EXPECT_EQ(m.tipLink(), "tool_tip");
}

TEST(RobotModel, UnknownLinksAreErrors) {
  EXPECT_THAT(errorOf([] { RobotModel::fromUrdfFile(kJaco, "", "no_such_link"); }),
              AllOf(HasSubstr(kJaco), HasSubstr("tip"), HasSubstr("no_such_link")));
  EXPECT_THAT(errorOf([] { RobotModel::fromUrdfFile(kJaco, "no_such_base"); }),
              AllOf(HasSubstr(kJaco), HasSubstr("base"), HasSubstr("no_such_base")));
  const auto m = RobotModel::fromUrdfFile(kJaco);
  EXPECT_FALSE(m.findLink("nope").has_value());
  EXPECT_THAT(errorOf([&] { m.linkIndex("nope"); }), AllOf(HasSubstr("nope"), HasSubstr("j2s7s300_link_base")));
  EXPECT_THAT(errorOf([&] { m.jointIndex("nope"); }), AllOf(HasSubstr("nope"), HasSubstr("j2s7s300_joint_1")));
  EXPECT_EQ(m.linkIndex("j2s7s300_link_4"), 4);
}

TEST(RobotModel, TipNotBelowBaseIsAnError) {
  // Reversed order.
  EXPECT_THAT(errorOf([] { RobotModel::fromUrdfFile(kJaco, "j2s7s300_link_5", "j2s7s300_link_2"); }),
              AllOf(HasSubstr(kJaco), HasSubstr("j2s7s300_link_2"), HasSubstr("not below"),
                    HasSubstr("j2s7s300_link_5")));
  // Sibling branches.
  EXPECT_THAT(errorOf([] { RobotModel::fromUrdfFile(kSpecial, "camera_link", "tool_tip"); }),
              AllOf(HasSubstr("not below"), HasSubstr("camera_link")));
}

// ------------------------------------------------------------------ the special chain

TEST(RobotModel, SpecialChainFollowsTheMainPathAndIgnoresBranches) {
  const auto m = RobotModel::fromUrdfFile(kSpecial, "", "tool_tip");
  const std::vector<std::string> expected = {"world", "mount", "link_1", "link_1_flange", "slider",
                                             "link_3", "link_3_adapter", "link_3_plate", "telescope",
                                             "link_5", "wrist_spacer", "link_6", "tool_tip"};
  ASSERT_EQ(m.numLinks(), static_cast<int>(expected.size()));
  for (int i = 0; i < m.numLinks(); ++i) EXPECT_EQ(m.link(i).name, expected[static_cast<std::size_t>(i)]);
  EXPECT_FALSE(m.findLink("camera_link"));
  EXPECT_FALSE(m.findLink("finger"));
  EXPECT_FALSE(m.findJoint("finger_joint"));
  ASSERT_EQ(m.dof(), 6);
  const JointType types[] = {JointType::Revolute, JointType::Prismatic, JointType::Continuous,
                             JointType::Prismatic, JointType::Revolute, JointType::Revolute};
  for (int j = 0; j < 6; ++j) EXPECT_EQ(m.joint(j).type, types[j]) << j;
}

TEST(RobotModel, AxesAreNormalisedAndOriginsTakeRpy) {
  const auto m = RobotModel::fromUrdfFile(kSpecial, "", "tool_tip");
  const auto& l1 = m.link(m.linkIndex("link_1"));
  EXPECT_TRUE(l1.axis_J.isApprox(Eigen::Vector3d(0.3, -0.5, 0.8).normalized(), 1e-12));
  EXPECT_TRUE(m.link(m.linkIndex("slider")).axis_J.isApprox(Eigen::Vector3d(2, 1, -0.5).normalized(), 1e-12));
  EXPECT_TRUE(m.link(m.linkIndex("link_6")).axis_J.isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));
  // URDF rpy = fixed-axis roll about x, then pitch about y, then yaw about z: R = Rz(y) Ry(p) Rx(r).
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  EXPECT_TRUE(l1.X_parent_joint.linear().isApprox(R, 1e-12));
  EXPECT_TRUE(l1.X_parent_joint.translation().isApprox(Eigen::Vector3d(0.01, 0.02, 0.1), 1e-12));
}

TEST(RobotModel, LimitsOfTheSpecialChain) {
  const auto m = RobotModel::fromUrdfFile(kSpecial, "", "tool_tip");
  EXPECT_EQ(m.lowerLimits()[1], -0.1);  // prismatic [m]
  EXPECT_EQ(m.upperLimits()[1], 0.25);
  EXPECT_EQ(m.velocityLimits()[1], 0.3);  // [m/s]
  EXPECT_EQ(m.lowerLimits()[2], -kInf);   // continuous, its <limit> has only effort and velocity
  EXPECT_EQ(m.upperLimits()[2], kInf);
  EXPECT_EQ(m.velocityLimits()[2], 2.5);
  EXPECT_EQ(m.lowerLimits()[0], -2.5);
  EXPECT_EQ(m.upperLimits()[0], 2.0);
  EXPECT_EQ(m.velocityLimits()[5], 4.0);
}

TEST(RobotModel, GeometryPrimitivesAndMeshesAreParsed) {
  const auto m = RobotModel::fromUrdfFile(kSpecial, "", "tool_tip");
  // mount: a mesh visual (a path relative to the URDF), box collision.
  const auto& mount = m.link(m.linkIndex("mount"));
  ASSERT_EQ(mount.visual.size(), 1u);
  EXPECT_EQ(mount.visual[0].type, ShapeType::Mesh);
  ASSERT_EQ(mount.collision.size(), 1u);
  EXPECT_EQ(mount.collision[0].type, ShapeType::Box);
  EXPECT_TRUE(mount.collision[0].box_size_m.isApprox(Eigen::Vector3d(0.2, 0.15, 0.1)));
  EXPECT_TRUE(mount.collision[0].X_parent_shape.translation().isApprox(Eigen::Vector3d(0, 0, 0.05)));
  // link_1: cylinders with an rpy origin.
  const auto& l1 = m.link(m.linkIndex("link_1"));
  ASSERT_EQ(l1.visual.size(), 1u);
  ASSERT_EQ(l1.collision.size(), 1u);
  EXPECT_EQ(l1.visual[0].type, ShapeType::Cylinder);
  EXPECT_DOUBLE_EQ(l1.visual[0].radius_m, 0.04);
  EXPECT_DOUBLE_EQ(l1.visual[0].length_m, 0.2);
  EXPECT_DOUBLE_EQ(l1.collision[0].radius_m, 0.05);
  EXPECT_DOUBLE_EQ(l1.collision[0].length_m, 0.22);
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  EXPECT_TRUE(l1.collision[0].X_parent_shape.linear().isApprox(R, 1e-12));
  // link_1_flange: a sphere.
  const auto& fl = m.link(m.linkIndex("link_1_flange"));
  ASSERT_EQ(fl.collision.size(), 1u);
  EXPECT_EQ(fl.collision[0].type, ShapeType::Sphere);
  EXPECT_DOUBLE_EQ(fl.collision[0].radius_m, 0.03);
  // slider: boxes without an <origin>.
  const auto& sl = m.link(m.linkIndex("slider"));
  ASSERT_EQ(sl.visual.size(), 1u);
  EXPECT_TRUE(sl.visual[0].box_size_m.isApprox(Eigen::Vector3d(0.05, 0.06, 0.07)));
  EXPECT_TRUE(sl.visual[0].X_parent_shape.isApprox(Eigen::Isometry3d::Identity()));
  // Links without geometry.
  EXPECT_TRUE(m.link(m.linkIndex("link_3")).collision.empty());
}

TEST(RobotModel, JacoLinkWithTwoCollisionShapes) {
  const auto m = RobotModel::fromUrdfFile(kJaco);
  const auto& l7 = m.link(7);
  ASSERT_EQ(l7.collision.size(), 2u);
  EXPECT_EQ(l7.collision[0].type, ShapeType::Cylinder);
  EXPECT_EQ(l7.collision[1].type, ShapeType::Box);
  EXPECT_TRUE(l7.collision[1].box_size_m.isApprox(Eigen::Vector3d(0.113, 0.125, 0.141)));
}

TEST(RobotModel, ExtensionsLoad) {
  // gazebo, transmission, a mesh, safety_controller, mimic, foreign namespaced elements and
  // attributes: all present in the special chain, all must load (the mesh path is relative to
  // the source's directory).
  const std::string xml = readFile(kSpecial);
  for (const char* tag : {"<gazebo", "<transmission", "<mesh", "<mimic", "<safety_controller", "vendor:"})
    ASSERT_THAT(xml, HasSubstr(tag));
  EXPECT_NO_THROW(RobotModel::fromUrdfString(xml, kSpecial, "", "tool_tip"));
  EXPECT_NO_THROW(RobotModel::fromUrdfFile(kSpecial, "link_1_flange", "finger"));
}

TEST(RobotModel, FromStringNamesItsSourceInErrors) {
  EXPECT_THAT(errorOf([] { RobotModel::fromUrdfString("<robot name='x'><link name='a'>", "my-source"); }),
              AllOf(HasSubstr("my-source"), HasSubstr("malformed XML")));
  const auto m = RobotModel::fromUrdfString(readFile(kJaco), "jaco-string");
  EXPECT_EQ(m.dof(), 7);
}

// ------------------------------------------------------------------ bad files

struct BadFile {
  const char* file;
  std::vector<const char*> reason;  // every one must appear in the message
};

void PrintTo(const BadFile& b, std::ostream* os) { *os << b.file; }

class BadUrdf : public testing::TestWithParam<BadFile> {};

TEST_P(BadUrdf, GivesSetikErrorNamingFileAndReason) {
  const std::string path = kData + "/" + GetParam().file;
  ASSERT_TRUE(std::ifstream(path).good()) << path;
  const std::string msg = errorOf([&] { RobotModel::fromUrdfFile(path, "", ""); });
  EXPECT_THAT(msg, HasSubstr(path));
  for (const char* r : GetParam().reason) EXPECT_THAT(msg, HasSubstr(r));
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "one line: " << msg;
  // The same content through fromUrdfString names the given source.
  const std::string msg2 = errorOf([&] { RobotModel::fromUrdfString(readFile(path), "from-string"); });
  EXPECT_THAT(msg2, HasSubstr("from-string"));
}

INSTANTIATE_TEST_SUITE_P(
    Files, BadUrdf,
    testing::Values(BadFile{"bad_malformed.urdf", {"malformed XML", "line"}},
                    BadFile{"bad_not_urdf.urdf", {"not a URDF", "<html>"}},
                    BadFile{"bad_loop.urdf", {"'c'", "loop"}},
                    BadFile{"bad_cycle.urdf", {"loop"}},
                    BadFile{"bad_two_roots.urdf", {"root", "base_1", "base_2"}},
                    BadFile{"bad_empty.urdf", {"empty"}},
                    BadFile{"bad_binary.urdf", {"binary"}},
                    BadFile{"bad_missing_limits.urdf", {"j2", "limit"}},
                    BadFile{"bad_floating.urdf", {"free_body", "unsupported joint type"}},
                    BadFile{"bad_nan_origin.urdf", {"j2", "nan"}},
                    BadFile{"bad_nan_rpy.urdf", {"j2", "NaN"}},
                    BadFile{"bad_inf_limit.urdf", {"j1", "inf"}},
                    BadFile{"bad_zero_axis.urdf", {"j1", "axis"}}),
    [](const testing::TestParamInfo<BadFile>& info) {
      std::string s = info.param.file;
      return s.substr(0, s.find('.'));
    });

TEST(RobotModel, MissingFileIsAnError) {
  const std::string path = kData + "/does_not_exist.urdf";
  EXPECT_THAT(errorOf([&] { RobotModel::fromUrdfFile(path); }), AllOf(HasSubstr(path), HasSubstr("cannot open")));
  EXPECT_THAT(errorOf([] { RobotModel::fromUrdfFile(kData); }), AllOf(HasSubstr(kData), HasSubstr("directory")));
}

TEST(Kinematics, RejectsWrongSizeAndNullModel) {
  auto m = std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(kJaco));
  setik::Kinematics kin(m);
  EXPECT_THAT(errorOf([&] { kin.update(Eigen::VectorXd::Zero(6)); }), AllOf(HasSubstr("size 6"), HasSubstr("7")));
  EXPECT_THAT(errorOf([] { setik::Kinematics k(nullptr); }), HasSubstr("null"));
  // A zero-joint chain is a valid (rigid) model.
  auto rigid = std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(kJaco, "j2s7s300_link_7"));
  setik::Kinematics k0(rigid);
  k0.update(Eigen::VectorXd(0));
  EXPECT_TRUE(k0.X_B_tip().translation().isApprox(Eigen::Vector3d(0, 0, -0.16)));
}

TEST(RobotModel, DirectConstructionNeedsALink) {
  EXPECT_THAT(errorOf([] { RobotModel("empty", {}, {}); }), HasSubstr("at least one link"));
}

}  // namespace
