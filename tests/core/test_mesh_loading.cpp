// URDF meshes: package:// resolution, STL/COLLADA loading through Assimp, <mesh scale>, the
// errors for missing packages and files, and Kinova's official j2s7s300 description
// (robots/kinova_description). Expected values are independent of the loader: the bounding
// boxes and triangle counts come from the table in robots/kinova_description/README.md
// (measured there on the STL files), the STL twins are a second encoding of the same geometry
// (the COLLADA up-axis question does not arise for them), and the kinematics are compared
// with the project's hand-written robots/j2s7s300.urdf.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "setik/error.hpp"
#include "setik/kinematics.hpp"
#include "setik/mesh_loader.hpp"
#include "setik/robot_model.hpp"
#include "support/bad_input.hpp"

namespace {

using namespace setik;
using test_support::errorOf;
using testing::AllOf;
using testing::HasSubstr;
namespace fs = std::filesystem;

const std::string kRobots = std::string(SETIK_SOURCE_DIR) + "/robots";
const std::string kKinova = kRobots + "/kinova_description";
const std::string kKinovaUrdf = kKinova + "/urdf/j2s7s300.urdf";

struct Row {
  const char* mesh;
  int triangles;
  Eigen::Vector3d lo, hi;
};
// robots/kinova_description/README.md, "Meshes" table (m, link frame, 4 decimals).
const Row kTable[] = {
    {"base", 17068, {-0.0413, -0.0413, 0.0000}, {0.0413, 0.0413, 0.1568}},
    {"shoulder", 8202, {-0.0413, -0.0413, -0.1599}, {0.0413, 0.0413, 0.0000}},
    {"arm_half_1", 6420, {-0.0413, -0.2049, -0.0435}, {0.0413, 0.0413, 0.0414}},
    {"arm_half_2", 6420, {-0.0413, -0.0413, -0.2461}, {0.0413, 0.0436, 0.0000}},
    {"forearm", 7006, {-0.0413, -0.0413, -0.0430}, {0.0413, 0.2072, 0.0200}},
    {"wrist_spherical_1", 7746, {-0.0315, -0.0316, -0.1351}, {0.0315, 0.0475, 0.0000}},
    {"wrist_spherical_2", 7746, {-0.0315, -0.0315, -0.0474}, {0.0315, 0.1036, 0.0317}},
    {"hand_3finger", 27908, {-0.0464, -0.0508, -0.1210}, {0.0464, 0.0543, 0.0000}},
    {"finger_proximal", 2710, {-0.0073, -0.0213, -0.0115}, {0.0506, 0.0052, 0.0115}},
    {"finger_distal", 1942, {-0.0095, -0.0146, -0.0113}, {0.0437, 0.0055, 0.0113}},
    {"ring_big", 452, {-0.0444, -0.0446, -0.0115}, {0.0444, 0.0446, 0.0115}},
    {"ring_small", 452, {-0.0340, -0.0339, -0.0098}, {0.0340, 0.0339, 0.0098}},
};

TEST(MeshLoading, KinovaMeshesMatchTheirPublishedBoundsInBothFormats) {
  for (const Row& row : kTable) {
    for (const char* ext : {".dae", ".STL"}) {
      const auto m = loadMeshFile(kKinova + "/meshes/" + row.mesh + ext);
      SCOPED_TRACE(std::string(row.mesh) + ext);
      EXPECT_EQ(static_cast<int>(m->triangles().size()), row.triangles);
      EXPECT_LT((m->boundsMin() - row.lo).cwiseAbs().maxCoeff(), 0.6e-4) << m->boundsMin().transpose();
      EXPECT_LT((m->boundsMax() - row.hi).cwiseAbs().maxCoeff(), 0.6e-4) << m->boundsMax().transpose();
      EXPECT_GT(m->signedVolume(), 0.0);  // closed and wound counter-clockwise from outside
    }
    // The COLLADA file and its STL twin hold the same surface: every vertex of one lies on the
    // other (float rounding aside).
    const auto dae = loadMeshFile(kKinova + "/meshes/" + row.mesh + ".dae");
    const auto stl = loadMeshFile(kKinova + "/meshes/" + row.mesh + ".STL");
    double worst = 0;
    for (std::size_t i = 0; i < dae->vertices().size(); i += 7)
      worst = std::max(worst, stl->surfaceDistance(dae->vertices()[i].cast<double>()));
    EXPECT_LT(worst, 1e-6) << row.mesh;
  }
}

TEST(MeshLoading, PackageUrisResolveThroughThePackagePath) {
  const std::string uri = "package://kinova_description/meshes/base.STL";
  const std::string want = kKinova + "/meshes/base.STL";
  // A directory that contains the package, or the package directory itself.
  EXPECT_TRUE(fs::equivalent(resolveMeshUri(uri, "/", {"/nonexistent", kRobots}), want));
  EXPECT_TRUE(fs::equivalent(resolveMeshUri(uri, "/", {kKinova}), want));
  // A package directory under another name, recognised by its package.xml.
  const fs::path dir = fs::temp_directory_path() / ("setik_pkg_" + std::to_string(::getpid()));
  fs::create_directories(dir / "meshes");
  fs::copy_file(want, dir / "meshes/base.STL", fs::copy_options::overwrite_existing);
  fs::copy_file(kKinova + "/package.xml", dir / "package.xml", fs::copy_options::overwrite_existing);
  EXPECT_TRUE(fs::equivalent(resolveMeshUri(uri, "/", {dir.string()}), dir / "meshes/base.STL"));
  // ROS_PACKAGE_PATH, colon-separated.
  ::setenv("ROS_PACKAGE_PATH", ("/nonexistent::" + kRobots).c_str(), 1);
  EXPECT_EQ(rosPackagePath(), (std::vector<std::string>{"/nonexistent", kRobots}));
  ::unsetenv("ROS_PACKAGE_PATH");
  EXPECT_TRUE(rosPackagePath().empty());
  // Relative paths start at the URDF's directory; file:// is a path.
  EXPECT_TRUE(fs::equivalent(resolveMeshUri("../meshes/base.STL", kKinova + "/urdf", {}), want));
  EXPECT_TRUE(fs::equivalent(resolveMeshUri("file://" + want, "/", {}), want));
  EXPECT_THAT(errorOf([&] { resolveMeshUri(uri, "/", {}); }),
              AllOf(HasSubstr("package 'kinova_description' not found"), HasSubstr("--package-path")));
  EXPECT_THAT(errorOf([&] { resolveMeshUri("package://kinova_description/meshes/nope.stl", "/", {kRobots}); }),
              HasSubstr("file not found"));
  EXPECT_THAT(errorOf([&] { resolveMeshUri("http://example.invalid/x.stl", "/", {}); }), HasSubstr("unsupported URI"));
  EXPECT_THAT(errorOf([&] { resolveMeshUri("package://nopath", "/", {}); }), HasSubstr("package://PACKAGE/path"));
  fs::remove_all(dir);
}

// A one-link URDF around a mesh element, written next to nothing (absolute paths or packages).
std::string meshUrdf(const std::string& mesh_element) {
  return "<robot name='r'><link name='a'><visual><geometry>" + mesh_element +
         "</geometry></visual></link><link name='b'/><joint name='j' type='fixed'><parent link='a'/>"
         "<child link='b'/></joint></robot>";
}

TEST(MeshLoading, UrdfMeshScaleAndErrorsNameUrdfLinkAndUri) {
  UrdfLoadOptions o;
  o.package_path = {kRobots};
  o.use_ros_package_path = false;
  const auto plain = RobotModel::fromUrdfString(
      meshUrdf("<mesh filename='package://kinova_description/meshes/forearm.STL'/>"), "t.urdf", "", "", o);
  const auto scaled = RobotModel::fromUrdfString(
      meshUrdf("<mesh filename='package://kinova_description/meshes/forearm.STL' scale='2 1 0.5'/>"), "t.urdf", "", "",
      o);
  ASSERT_EQ(plain.link(0).visual.size(), 1u);
  ASSERT_EQ(plain.link(0).visual[0].type, ShapeType::Mesh);
  const Eigen::Vector3d s(2, 1, 0.5);
  EXPECT_TRUE(scaled.link(0).visual[0].mesh->boundsMin().isApprox(
      plain.link(0).visual[0].mesh->boundsMin().cwiseProduct(s), 1e-6));
  EXPECT_TRUE(scaled.link(0).visual[0].mesh->boundsMax().isApprox(
      plain.link(0).visual[0].mesh->boundsMax().cwiseProduct(s), 1e-6));

  UrdfLoadOptions none;
  none.use_ros_package_path = false;
  EXPECT_THAT(errorOf([&] {
                RobotModel::fromUrdfString(meshUrdf("<mesh filename='package://kinova_description/meshes/base.dae'/>"),
                                           "my.urdf", "", "", none);
              }),
              AllOf(HasSubstr("my.urdf"), HasSubstr("link 'a'"), HasSubstr("package://kinova_description/meshes/base.dae"),
                    HasSubstr("not found")));
  EXPECT_THAT(errorOf([&] {
                RobotModel::fromUrdfString(meshUrdf("<mesh filename='package://kinova_description/meshes/gone.dae'/>"),
                                           "my.urdf", "", "", o);
              }),
              AllOf(HasSubstr("my.urdf"), HasSubstr("link 'a'"), HasSubstr("gone.dae"), HasSubstr("file not found")));
  // A file that is not a mesh.
  EXPECT_THAT(errorOf([&] {
                RobotModel::fromUrdfString(meshUrdf("<mesh filename='file://" + kKinova + "/package.xml'/>"), "my.urdf",
                                           "", "", o);
              }),
              AllOf(HasSubstr("link 'a'"), HasSubstr("package.xml")));
  // load_meshes = false skips them.
  UrdfLoadOptions skip = none;
  skip.load_meshes = false;
  EXPECT_TRUE(RobotModel::fromUrdfString(meshUrdf("<mesh filename='package://nowhere/x.dae'/>"), "my.urdf", "", "", skip)
                  .link(0)
                  .visual.empty());
}

RobotModel kinova() {
  UrdfLoadOptions o;
  o.package_path = {kRobots};
  return RobotModel::fromUrdfFile(kKinovaUrdf, "j2s7s300_link_base", "j2s7s300_end_effector", o);
}

TEST(MeshLoading, OfficialKinovaUrdfHasMeshGeometryOnEveryArmLink) {
  const RobotModel m = kinova();
  ASSERT_EQ(m.dof(), 7);
  ASSERT_EQ(m.numLinks(), 9);
  for (int i = 0; i < 8; ++i) {
    const ChainLink& l = m.link(i);
    SCOPED_TRACE(l.name);
    ASSERT_FALSE(l.visual.empty());
    ASSERT_FALSE(l.collision.empty());
    for (const Shape& s : l.visual) EXPECT_EQ(s.type, ShapeType::Mesh);
    // Arm links 1..7 carry their ring as a second visual; the link mesh is also the collision.
    EXPECT_EQ(l.visual.size(), i == 0 ? 1u : (i == 7 ? 2u + 6u : 2u));
    EXPECT_EQ(l.collision.size(), i == 7 ? 1u + 6u : 1u);
    // One mesh file, one copy: the visual and collision shapes share it.
    EXPECT_EQ(l.visual[0].mesh.get(), l.collision[0].mesh.get());
  }
  // The three fingers (off the chain) hang from link 7 at rest: proximal then distal, posed by
  // their joint origins (joint_finger_tip origin 0.044, -0.003, 0 in the proximal's frame).
  const ChainLink& l7 = m.link(7);
  const Eigen::Isometry3d X_7_f1 = l7.visual[2].X_parent_shape, X_7_t1 = l7.visual[3].X_parent_shape;
  EXPECT_TRUE(X_7_f1.translation().isApprox(Eigen::Vector3d(0.00279, 0.03126, -0.11467), 1e-9));
  EXPECT_TRUE((X_7_f1.inverse() * X_7_t1).translation().isApprox(Eigen::Vector3d(0.044, -0.003, 0), 1e-9));
  EXPECT_FALSE(m.link(8).visual.size());  // the end-effector frame has no geometry
  EXPECT_TRUE(m.hasGeometry());
  UrdfLoadOptions bare;
  bare.load_meshes = false;
  bare.use_ros_package_path = false;
  EXPECT_FALSE(RobotModel::fromUrdfFile(kKinovaUrdf, "j2s7s300_link_base", "j2s7s300_end_effector", bare).hasGeometry());
}

TEST(MeshLoading, OfficialKinovaKinematicsAgreeWithTheShippedUrdf) {
  auto official = std::make_shared<const RobotModel>(kinova());
  auto shipped = std::make_shared<const RobotModel>(RobotModel::fromUrdfFile(kRobots + "/j2s7s300.urdf"));
  ASSERT_EQ(official->dof(), shipped->dof());
  for (int j = 0; j < official->dof(); ++j) {
    EXPECT_EQ(official->joint(j).name, shipped->joint(j).name);
    EXPECT_EQ(official->joint(j).type, shipped->joint(j).type);
    const std::pair<double, double> limits[] = {{official->lowerLimits()[j], shipped->lowerLimits()[j]},
                                                 {official->upperLimits()[j], shipped->upperLimits()[j]},
                                                 {official->velocityLimits()[j], shipped->velocityLimits()[j]}};
    for (const auto& [a, b] : limits) {
      if (std::isinf(a) || std::isinf(b)) EXPECT_EQ(a, b) << j;
      else EXPECT_NEAR(a, b, 1e-6) << j;
    }
  }
  Kinematics ka(official), kb(shipped);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(0.0, 2 * M_PI);
  double worst_p = 0, worst_r = 0;
  for (int k = 0; k < 200; ++k) {
    Eigen::VectorXd q(7);
    for (int j = 0; j < 7; ++j) q[j] = std::clamp(U(rng), official->lowerLimits()[j], official->upperLimits()[j]);
    ka.update(q);
    kb.update(q);
    for (int i = 0; i < official->numLinks(); ++i) {
      const int ib = shipped->linkIndex(official->link(i).name);
      worst_p = std::max(worst_p, (ka.X_B_link(i).translation() - kb.X_B_link(ib).translation()).norm());
      worst_r = std::max(worst_r, Eigen::AngleAxisd(ka.X_B_link(i).linear().transpose() * kb.X_B_link(ib).linear()).angle());
    }
  }
  std::printf("official vs shipped j2s7s300, 200 random q, all 9 chain frames: worst %.2e m, %.2e rad\n", worst_p, worst_r);
  EXPECT_LT(worst_p, 1e-6);
  EXPECT_LT(worst_r, 1e-6);
}

}  // namespace
