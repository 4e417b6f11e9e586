// setik's forward kinematics and geometric Jacobians against Orocos KDL (an independent
// implementation, fed by kdl_parser from the same URDF text) and against central finite
// differences of setik's own forward kinematics.
//
// Every shipped robot (robots/*.urdf, default base and tip) and the special test chain
// (tests/data/special_chain.urdf: prismatic, fixed-in-between, tilted-axis joints, rpy origins,
// branches) is checked on kConfigs random configurations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "setik/kinematics.hpp"

namespace {

constexpr int kConfigs = 1000;
constexpr double kTolKdl = 1e-9;   // FK [m], rotation entries [-], Jacobian entries
constexpr double kTolFd = 1e-6;    // finite differences with step kStepFd
constexpr double kStepFd = 1e-6;  // [rad] or [m]

struct ChainCase {
  std::string label;
  std::string path;
  std::string base;  // empty: setik's default (the root)
  std::string tip;   // empty: setik's default (the single leaf)
};

// Short names in test listings (gtest would otherwise print the struct's bytes).
void PrintTo(const ChainCase& c, std::ostream* os) { *os << c.label; }

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<ChainCase> allCases() {
  std::vector<ChainCase> cases;
  std::vector<std::filesystem::path> robots;
  for (const auto& e : std::filesystem::directory_iterator(std::string(SETIK_SOURCE_DIR) + "/robots"))
    if (e.path().extension() == ".urdf") robots.push_back(e.path());
  std::sort(robots.begin(), robots.end());
  for (const auto& p : robots) cases.push_back({p.stem().string(), p.string(), "", ""});
  const std::string special = std::string(SETIK_TEST_DATA_DIR) + "/special_chain.urdf";
  cases.push_back({"special_full", special, "", "tool_tip"});
  cases.push_back({"special_midbase_branch", special, "link_1_flange", "finger"});
  cases.push_back({"special_camera_branch", special, "mount", "camera_optical"});
  return cases;
}

std::string caseName(const testing::TestParamInfo<ChainCase>& info) { return info.param.label; }

Eigen::Isometry3d toEigen(const KDL::Frame& F) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    X.translation()[r] = F.p(r);
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = F.M(r, c);
  }
  return X;
}

// Angular velocity w with exp([w]x) = R (the rotation vector of R).
Eigen::Vector3d rotationVector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

// setik's kinematics and KDL's Jacobian solver on the same chain, with the buffers of both,
// set to the same joint vector by update().
struct SetikAndKdl {
  SetikAndKdl(const setik::RobotModelPtr& model, const KDL::Chain& chain)
      : kin(model), jac_solver(chain), q_kdl(chain.getNrOfJoints()), J_kdl(chain.getNrOfJoints()), J(6, model->dof()) {}
  void update(const Eigen::VectorXd& q) {
    q_kdl.data = q;
    kin.update(q);
  }
  setik::Kinematics kin;
  KDL::ChainJntToJacSolver jac_solver;
  KDL::JntArray q_kdl;
  KDL::Jacobian J_kdl;
  setik::Jacobian J;  // setik's, to compare with J_kdl
};

class KdlKinematics : public testing::TestWithParam<ChainCase> {
 protected:
  void SetUp() override {
    const ChainCase& c = GetParam();
    model_ = std::make_shared<const setik::RobotModel>(setik::RobotModel::fromUrdfFile(c.path, c.base, c.tip));
    KDL::Tree tree;
    ASSERT_TRUE(kdl_parser::treeFromString(readFile(c.path), tree)) << c.path;
    ASSERT_TRUE(tree.getChain(model_->baseLink(), model_->tipLink(), chain_))
        << model_->baseLink() << " -> " << model_->tipLink();
    // Same chain shape: KDL has one segment per chain link after the base, and the same
    // movable joints in the same order.
    ASSERT_EQ(static_cast<int>(chain_.getNrOfSegments()), model_->numLinks() - 1);
    ASSERT_EQ(static_cast<int>(chain_.getNrOfJoints()), model_->dof());
    for (int i = 1; i < model_->numLinks(); ++i)
      ASSERT_EQ(chain_.getSegment(static_cast<unsigned>(i - 1)).getName(), model_->link(i).name);
  }

  // Random joint vector: inside the limits, continuous joints over two turns.
  Eigen::VectorXd randomQ(std::mt19937& rng) const {
    Eigen::VectorXd q(model_->dof());
    for (int j = 0; j < model_->dof(); ++j) {
      const auto& J = model_->joint(j);
      const double lo = J.has_position_limits ? J.lower : -2.0 * M_PI;
      const double hi = J.has_position_limits ? J.upper : 2.0 * M_PI;
      q[j] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    return q;
  }

  setik::RobotModelPtr model_;
  KDL::Chain chain_;
};

TEST_P(KdlKinematics, ForwardKinematicsOfEveryLinkAndTipJacobianMatchKdl) {
  SetikAndKdl s(model_, chain_);
  auto& [kin, jac_solver, q_kdl, J_kdl, J] = s;
  KDL::ChainFkSolverPos_recursive fk(chain_);
  std::mt19937 rng(20240611);
  double max_fk = 0.0, max_jac = 0.0;
  for (int k = 0; k < kConfigs; ++k) {
    const Eigen::VectorXd q = randomQ(rng);
    s.update(q);
    EXPECT_TRUE(kin.X_B_link(0).isApprox(Eigen::Isometry3d::Identity(), 0.0));
    for (int i = 1; i < model_->numLinks(); ++i) {
      KDL::Frame F;
      ASSERT_GE(fk.JntToCart(q_kdl, F, i), 0);
      const Eigen::Isometry3d X_kdl = toEigen(F);
      const double e_p = (kin.X_B_link(i).translation() - X_kdl.translation()).cwiseAbs().maxCoeff();
      const double e_R = (kin.X_B_link(i).linear() - X_kdl.linear()).cwiseAbs().maxCoeff();
      max_fk = std::max({max_fk, e_p, e_R});
      ASSERT_LT(std::max(e_p, e_R), kTolKdl) << "link " << model_->link(i).name << " q=" << q.transpose();
    }
    const Eigen::Isometry3d& X_tip = kin.X_B_tip();
    EXPECT_TRUE(X_tip.isApprox(kin.X_B_link(model_->numLinks() - 1), 0.0));

    ASSERT_GE(jac_solver.JntToJac(q_kdl, J_kdl), 0);
    kin.linkJacobian(model_->numLinks() - 1, J);
    const double e_J = (J - J_kdl.data).cwiseAbs().maxCoeff();
    max_jac = std::max(max_jac, e_J);
    ASSERT_LT(e_J, kTolKdl) << "tip Jacobian, q=" << q.transpose() << "\nsetik\n" << J << "\nKDL\n" << J_kdl.data;
  }
  RecordProperty("max_fk_error", std::to_string(max_fk));
  RecordProperty("max_tip_jacobian_error", std::to_string(max_jac));
  std::cout << "[ " << GetParam().label << " ] max |FK - KDL| = " << max_fk
            << ", max |J_tip - KDL| = " << max_jac << "\n";
}

TEST_P(KdlKinematics, JacobianOfEveryLinkFrameMatchesKdl) {
  SetikAndKdl s(model_, chain_);
  auto& [kin, jac_solver, q_kdl, J_kdl, J] = s;
  std::mt19937 rng(7);
  for (int k = 0; k < kConfigs / 10; ++k) {
    const Eigen::VectorXd q = randomQ(rng);
    s.update(q);
    for (int i = 1; i < model_->numLinks(); ++i) {
      ASSERT_GE(jac_solver.JntToJac(q_kdl, J_kdl, i), 0);
      kin.linkJacobian(i, J);
      ASSERT_LT((J - J_kdl.data).cwiseAbs().maxCoeff(), kTolKdl) << "link " << model_->link(i).name;
    }
    // The base does not move.
    kin.linkJacobian(0, J);
    EXPECT_EQ(J.cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST_P(KdlKinematics, PointJacobianMatchesKdlWithShiftedReferencePoint) {
  SetikAndKdl s(model_, chain_);
  auto& [kin, jac_solver, q_kdl, J_kdl, J] = s;
  Eigen::Matrix3Xd Jp(3, model_->dof());
  std::mt19937 rng(99);
  std::uniform_int_distribution<int> pick_link(1, model_->numLinks() - 1);
  std::uniform_real_distribution<double> coord(-0.3, 0.3);
  double max_err = 0.0;
  for (int k = 0; k < kConfigs; ++k) {
    const Eigen::VectorXd q = randomQ(rng);
    s.update(q);
    const int link = pick_link(rng);
    const Eigen::Vector3d p_L(coord(rng), coord(rng), coord(rng));  // point in the link frame [m]
    const Eigen::Vector3d p_B = kin.X_B_link(link) * p_L;
    kin.pointJacobian(link, p_B, J);
    kin.positionJacobian(link, p_B, Jp);
    ASSERT_GE(jac_solver.JntToJac(q_kdl, J_kdl, link), 0);
    const Eigen::Vector3d shift = p_B - kin.X_B_link(link).translation();
    J_kdl.changeRefPoint(KDL::Vector(shift.x(), shift.y(), shift.z()));
    const double e = (J - J_kdl.data).cwiseAbs().maxCoeff();
    max_err = std::max(max_err, e);
    ASSERT_LT(e, kTolKdl) << "link " << model_->link(link).name << " p_L " << p_L.transpose();
    ASSERT_EQ((Jp - J.topRows<3>()).cwiseAbs().maxCoeff(), 0.0);
  }
  std::cout << "[ " << GetParam().label << " ] max |J_point - KDL| = " << max_err << "\n";
}

TEST_P(KdlKinematics, PointJacobianMatchesFiniteDifferencesOfForwardKinematics) {
  setik::Kinematics kin(model_);
  setik::Kinematics kin_fd(model_);
  const int n = model_->dof();
  setik::Jacobian J(6, n), J_fd(6, n);
  std::mt19937 rng(4242);
  std::uniform_int_distribution<int> pick_link(0, model_->numLinks() - 1);
  std::uniform_real_distribution<double> coord(-0.3, 0.3);
  double max_err = 0.0;
  for (int k = 0; k < kConfigs / 4; ++k) {
    const Eigen::VectorXd q = randomQ(rng);
    kin.update(q);
    const int link = pick_link(rng);
    const Eigen::Vector3d p_L(coord(rng), coord(rng), coord(rng));
    kin.pointJacobian(link, kin.X_B_link(link) * p_L, J);
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += kStepFd;
      qm[j] -= kStepFd;
      kin_fd.update(qp);
      const Eigen::Vector3d p_plus = kin_fd.X_B_link(link) * p_L;
      const Eigen::Matrix3d R_plus = kin_fd.X_B_link(link).linear();
      kin_fd.update(qm);
      const Eigen::Vector3d p_minus = kin_fd.X_B_link(link) * p_L;
      const Eigen::Matrix3d R_minus = kin_fd.X_B_link(link).linear();
      J_fd.col(j).head<3>() = (p_plus - p_minus) / (2 * kStepFd);
      // Base-frame angular velocity: R(q+h) = exp([w]x 2h) R(q-h).
      J_fd.col(j).tail<3>() = rotationVector(R_plus * R_minus.transpose()) / (2 * kStepFd);
    }
    const double e = (J - J_fd).cwiseAbs().maxCoeff();
    max_err = std::max(max_err, e);
    ASSERT_LT(e, kTolFd) << "link " << model_->link(link).name << "\nsetik\n" << J << "\nFD\n" << J_fd;
  }
  std::cout << "[ " << GetParam().label << " ] max |J_point - FD| = " << max_err << "\n";
}

INSTANTIATE_TEST_SUITE_P(Chains, KdlKinematics, testing::ValuesIn(allCases()), caseName);

// The sampled chains must really contain what this file claims to test.
TEST(KdlKinematicsCoverage, SpecialChainHasPrismaticFixedInBetweenAndTiltedAxes) {
  const auto m = setik::RobotModel::fromUrdfFile(std::string(SETIK_TEST_DATA_DIR) + "/special_chain.urdf", "",
                                                 "tool_tip");
  int prismatic = 0, fixed_between = 0, tilted = 0;
  bool seen_movable = false;
  for (int i = 1; i < m.numLinks(); ++i) {
    const auto& l = m.link(i);
    if (l.joint_type == setik::JointType::Prismatic) ++prismatic;
    if (l.joint_type == setik::JointType::Fixed && seen_movable && i + 1 < m.numLinks()) ++fixed_between;
    if (l.joint_type != setik::JointType::Fixed) {
      seen_movable = true;
      const Eigen::Vector3d a = l.axis_J.cwiseAbs();
      if (a.maxCoeff() < 1.0 - 1e-9) ++tilted;
    }
  }
  EXPECT_GE(prismatic, 2);
  EXPECT_GE(fixed_between, 3);
  EXPECT_GE(tilted, 3);
  EXPECT_EQ(m.dof(), 6);
}

TEST(KdlKinematicsCoverage, EveryShippedRobotIsSampled) {
  int n = 0;
  for (const auto& c : allCases())
    if (c.path.find("/robots/") != std::string::npos) ++n;
  EXPECT_GE(n, 2);  // Jaco2 and iiwa14 at least
}

}  // namespace
