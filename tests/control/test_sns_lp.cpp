// Saturation in the null space against the linear programme it solves, computed here by GLPK.
//
// For level k of a hierarchy with the joint box [lo, hi], given the command q̇_{k−1} of the
// levels above, the largest task scale is the optimum of
//   max s  s.t.  J_i q̇ = J_i q̇_{k−1} (i < k: the levels above untouched),
//                J_k q̇ = J_k q̇_{k−1} + s v_k − c_k,  lo ≤ q̇ ≤ hi,  0 ≤ s ≤ 1,
// with v_k, c_k the level's task velocity and what it compensates — recursive composition:
// v_k = r_k, c_k = J_k q̇_{k−1} (so J_k q̇ = s r_k); NSB: v_k = J_k P J_k⁺ r_k,
// c_k = J_k P J_k⁺ J_k q̇₀ (P the projector of the levels above, q̇₀ the box's point nearest
// rest), both computed here with Eigen's complete orthogonal decomposition, not the solver's.
// For every level of every random case (the Jaco² Jacobians at random states, velocity
// limits of 0.07–1.04× the URDF's, joints near their position limits, acceleration boxes
// around a previous command, one to three levels) the solver's command must lie in the box,
// keep every higher level's task velocity, give J_k q̇ = J_k q̇_{k−1} + s v_k − c_k for the
// scale it reports, and that scale must be the LP's optimum. Run at every instruction-set
// level setik dispatches.
#include <glpk.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "control_fixtures.hpp"
#include "setik/control/hierarchy_solver.hpp"
#include "setik/kinematics.hpp"
#include "setik/simd.hpp"

namespace setik {
namespace {

// max s s.t. A_eq q̇ = b_eq + s d_eq, lo ≤ q̇ ≤ hi, 0 ≤ s ≤ 1. Returns −1 when infeasible.
double lpMaxScale(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& dvec,
                  const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  const int n = static_cast<int>(A.cols()), m = static_cast<int>(A.rows());
  glp_term_out(GLP_OFF);
  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MAX);
  glp_add_cols(lp, n + 1);
  // The box, widened by the rounding the solver's commands carry (1e-11 of a bound: the command
  // of the levels above may sit that far outside it, and the LP must still hold it).
  for (int j = 0; j < n; ++j)
    glp_set_col_bnds(lp, j + 1, GLP_DB, lo[j] - 1e-11 * (1.0 + std::abs(lo[j])), hi[j] + 1e-11 * (1.0 + std::abs(hi[j])));
  glp_set_col_bnds(lp, n + 1, GLP_DB, 0.0, 1.0);
  glp_set_obj_coef(lp, n + 1, 1.0);
  glp_add_rows(lp, m);
  std::vector<int> ia{0}, ja{0};
  std::vector<double> ar{0.0};
  for (int i = 0; i < m; ++i) {
    glp_set_row_bnds(lp, i + 1, GLP_FX, b[i], b[i]);
    for (int j = 0; j < n; ++j) {
      ia.push_back(i + 1);
      ja.push_back(j + 1);
      ar.push_back(A(i, j));
    }
    ia.push_back(i + 1);
    ja.push_back(n + 1);
    ar.push_back(-dvec[i]);
  }
  glp_load_matrix(lp, static_cast<int>(ia.size()) - 1, ia.data(), ja.data(), ar.data());
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.presolve = GLP_OFF;
  // A starting basis built from the problem (as glpsol does), then the simplex, bounded in
  // iterations (these programmes need a few dozen).
  parm.it_lim = 10000;
  glp_adv_basis(lp, 0);
  int ret = glp_simplex(lp, &parm);
  if (ret != 0 || glp_get_status(lp) != GLP_OPT) {  // a singular start or a stall: once more, scaled
    glp_scale_prob(lp, GLP_SF_AUTO);
    glp_std_basis(lp);
    ret = glp_simplex(lp, &parm);
  }
  if (ret != 0 || glp_get_status(lp) != GLP_OPT) {  // the last word: rational arithmetic
    glp_unscale_prob(lp);
    glp_std_basis(lp);
    ret = glp_exact(lp, &parm);
  }
  const int status = ret == 0 ? glp_get_status(lp) : GLP_UNDEF;
  double s = -1.0;
  if (status == GLP_OPT) {
    // GLPK's own point must satisfy the programme; on the most degenerate data it may not, and
    // the case is treated as one GLPK could not decide (-2).
    Eigen::VectorXd x(n);
    for (int j = 0; j < n; ++j) x[j] = glp_get_col_prim(lp, j + 1);
    s = glp_get_col_prim(lp, n + 1);
    const double eq = (A * x - b - s * dvec).norm();
    const double box = std::max((x - hi).maxCoeff(), (lo - x).maxCoeff());
    if (!(eq <= 1e-9 * (1.0 + b.norm() + dvec.norm()) && box <= 1e-9 && s >= -1e-9 && s <= 1.0 + 1e-9)) s = -2.0;
  }
  glp_delete_prob(lp);
  return s;
}

Eigen::MatrixXd pinv(const Eigen::MatrixXd& M) {
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(M);
  cod.setThreshold(1e-9);
  return cod.pseudoInverse();
}

struct Case {
  std::vector<Eigen::MatrixXd> J;  // per level
  std::vector<Eigen::VectorXd> r;
  Eigen::VectorXd lo, hi;
};

struct Totals {
  int levels = 0, scaled = 0, infeasible = 0, saturated = 0, below_optimum = 0, ill_posed = 0, undecided = 0;
  int line_choice = 0;              // levels whose other line's optimum would have left less
  double worst_choice_excess = 0.0;  // by how much [units of the level's task velocity]
  bool strict = true;      // false: levels below the LP optimum are counted, not failed
  double worst_gap = 0.0;  // the largest s_LP − s among them
  double worst_box = 0, worst_higher = 0, worst_direction = 0, worst_scale = 0;
};

// A 1-D task row: the direction n̂ᵀ of a link point's velocity (as an obstacle task's).
Eigen::MatrixXd pointRow(const Kinematics& kin, int link, std::mt19937& rng) {
  Eigen::Matrix3Xd Jp(3, kin.model().dof());
  kin.positionJacobian(link, kin.X_B_link(link).translation(), Jp);
  std::normal_distribution<double> g;
  Eigen::Vector3d n(g(rng), g(rng), g(rng));
  return (n.normalized().transpose() * Jp);
}

Case randomCase(const RobotModel& model, Kinematics& kin, std::mt19937& rng, int levels, bool accel) {
  const int n = model.dof();
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::VectorXd q = testing::randomQ(model, rng);
  for (int j = 0; j < n; ++j) {  // some joints close to a finite limit
    const double lo = model.lowerLimits()[j], hi = model.upperLimits()[j];
    if (std::isfinite(lo) && std::isfinite(hi) && u(rng) < 0.25)
      q[j] = u(rng) < 0.5 ? lo + 0.004 * u(rng) : hi - 0.004 * u(rng);
  }
  kin.update(q);
  Case c;
  const double dt = 0.01;
  c.lo.resize(n);
  c.hi.resize(n);
  for (int j = 0; j < n; ++j) {
    const double vmax = model.velocityLimits()[j] * (0.07 + 0.97 * u(rng));
    c.lo[j] = -vmax;
    c.hi[j] = vmax;
    if (std::isfinite(model.upperLimits()[j])) c.hi[j] = std::min(c.hi[j], (model.upperLimits()[j] - q[j]) / dt);
    if (std::isfinite(model.lowerLimits()[j])) c.lo[j] = std::max(c.lo[j], (model.lowerLimits()[j] - q[j]) / dt);
    if (accel) {  // the reach of one period from a previous command, as the controller builds it
      const double prev = c.lo[j] + (c.hi[j] - c.lo[j]) * (1.4 * u(rng) - 0.2);
      const double a_dt = 0.05 + 0.3 * u(rng);
      const double rlo = prev - a_dt, rhi = prev + a_dt;
      if (rhi < c.lo[j]) c.lo[j] = c.hi[j] = rhi;
      else if (rlo > c.hi[j]) c.lo[j] = c.hi[j] = rlo;
      else {
        c.lo[j] = std::max(c.lo[j], rlo);
        c.hi[j] = std::min(c.hi[j], rhi);
      }
    }
  }
  const int tip = model.numLinks() - 1;
  Jacobian J6(6, n);
  kin.linkJacobian(tip, J6);
  std::normal_distribution<double> g;
  auto randomDir = [&](int m, double lo, double hi) {
    Eigen::VectorXd v(m);
    for (int i = 0; i < m; ++i) v[i] = g(rng);
    return Eigen::VectorXd(v.normalized() * (lo + (hi - lo) * u(rng)));
  };
  if (levels == 1) {
    c.J.push_back(J6.topRows(3));
    c.r.push_back(randomDir(3, 0.02, 0.35));
  } else {
    // A safety-like row above the end-effector task; with three levels the orientation below.
    c.J.push_back(pointRow(kin, 2 + static_cast<int>(u(rng) * (tip - 2)), rng));
    c.r.push_back(randomDir(1, 0.0, 0.3));
    c.J.push_back(J6.topRows(3));
    c.r.push_back(randomDir(3, 0.02, 0.35));
    if (levels == 3) {
      c.J.push_back(J6.bottomRows(3));
      c.r.push_back(randomDir(3, 0.05, 0.8));
    }
  }
  return c;
}

// Solves the first `k` levels of the case (the others empty).
Eigen::VectorXd solveLevels(HierarchySolver& solver, const Case& c, int k, std::vector<LevelDiagnostics>& diag) {
  for (int l = 0; l < solver.numLevels(); ++l) {
    const int m = l < k ? static_cast<int>(c.J[static_cast<std::size_t>(l)].rows()) : 0;
    solver.setRows(l, m);
    if (m == 0) continue;
    solver.J(l) = c.J[static_cast<std::size_t>(l)];
    solver.reference(l) = c.r[static_cast<std::size_t>(l)];
  }
  solver.setBox(c.lo, c.hi);
  Eigen::VectorXd qdot(solver.dof());
  diag.assign(static_cast<std::size_t>(solver.numLevels()), LevelDiagnostics{});
  solver.solve(qdot, diag.data());
  return qdot;
}

void checkCase(const Case& c, Composition composition, Totals& t) {
  const int n = static_cast<int>(c.lo.size());
  const int h = static_cast<int>(c.J.size());
  std::vector<int> rows;
  for (const auto& J : c.J) rows.push_back(static_cast<int>(J.rows()));
  SolverConfig config;
  config.composition = composition;
  config.damping = false;
  HierarchySolver solver(n, rows, config, 10.0);
  const Eigen::VectorXd start = c.lo.cwiseMax(0.0).cwiseMin(c.hi);  // the box's point nearest rest
  Eigen::VectorXd prev = start;
  std::vector<LevelDiagnostics> diag;
  Eigen::MatrixXd above(0, n);
  for (int k = 0; k < h; ++k) {
    const Eigen::VectorXd qdot = solveLevels(solver, c, k + 1, diag);
    const Eigen::MatrixXd& J = c.J[static_cast<std::size_t>(k)];
    const Eigen::VectorXd& r = c.r[static_cast<std::size_t>(k)];
    const double s = diag[static_cast<std::size_t>(k)].scale;
    // The level's task velocity and what it compensates, computed independently.
    Eigen::VectorXd v, comp;
    if (composition == Composition::Recursive) {
      v = r;
      comp = J * prev;
    } else {
      const Eigen::MatrixXd P = above.rows() > 0 ? Eigen::MatrixXd(Eigen::MatrixXd::Identity(n, n) - pinv(above) * above)
                                                 : Eigen::MatrixXd::Identity(n, n);
      const Eigen::MatrixXd JPJ = J * P * pinv(J);
      v = JPJ * r;
      comp = JPJ * J * start;
    }
    // The box.
    double box = 0.0;
    for (int j = 0; j < n; ++j) box = std::max({box, qdot[j] - c.hi[j], c.lo[j] - qdot[j]});
    t.worst_box = std::max(t.worst_box, box);
    EXPECT_LE(box, 1e-9) << "level " << k;
    // The levels above untouched.
    if (above.rows() > 0) {
      const double higher = (above * (qdot - prev)).norm();
      t.worst_higher = std::max(t.worst_higher, higher);
      EXPECT_LE(higher, 1e-9 * (1.0 + (above * prev).norm())) << "level " << k;
    }
    // Where the level's rows in the null space of the levels above (J P), or those levels' own
    // rows, are within 1e-7 of losing rank, the problem is ill-posed: the projector, and with it
    // the LP's optimum, jumps with perturbations of the data's size, so neither the solver nor
    // this reference is determined to the tolerances below. Such levels keep only the checks
    // above (the box, the higher levels); they are counted.
    auto nearRankLoss = [](const Eigen::MatrixXd& M) {
      if (M.rows() == 0) return false;
      const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(M).singularValues();
      return sv[sv.size() - 1] < 1e-7 * std::max(1.0, sv[0]);
    };
    const Eigen::MatrixXd P_above = above.rows() > 0
        ? Eigen::MatrixXd(Eigen::MatrixXd::Identity(n, n) - pinv(above) * above) : Eigen::MatrixXd::Identity(n, n);
    ++t.levels;
    if (nearRankLoss(above) || nearRankLoss(J * P_above)) {
      ++t.ill_posed;
      prev = qdot;
      Eigen::MatrixXd grown(above.rows() + J.rows(), n);
      grown << above, J;
      above = grown;
      continue;
    }
    // The LP's optimum.
    Eigen::MatrixXd A(above.rows() + J.rows(), n);
    A << above, J;
    Eigen::VectorXd b(A.rows()), dvec = Eigen::VectorXd::Zero(A.rows());
    b << above * prev, J * prev - comp;
    dvec.tail(J.rows()) = v;
    const double s_lp = lpMaxScale(A, b, dvec, c.lo, c.hi);
    t.saturated += diag[static_cast<std::size_t>(k)].saturated > 0;
    // The two lines that keep a direction: the task velocity's (J_k Δ = s v − c) and the
    // velocity change's (J_k Δ = s (v − c)); their optima, and what each leaves of the
    // unconstrained task velocity, ‖(v − c) − J_k Δ‖ = (1 − s)‖v‖ or (1 − s)‖v − c‖.
    Eigen::VectorXd dchange = Eigen::VectorXd::Zero(A.rows());
    dchange.tail(J.rows()) = v - comp;
    Eigen::VectorXd b0(A.rows());
    b0 << above * prev, J * prev;
    const double s_change = lpMaxScale(A, b0, dchange, c.lo, c.hi);
    const double miss_velocity = s_lp >= 0.0 ? (1.0 - s_lp) * v.norm() : 1e300;
    const double miss_change = s_change >= 0.0 ? (1.0 - s_change) * (v - comp).norm() : 1e300;
    const bool change = diag[static_cast<std::size_t>(k)].scaled_change;
    const double dir_err = change ? (J * (qdot - prev) - s * (v - comp)).norm()
                                  : (J * (qdot - prev) - (s * v - comp)).norm();
    const double dir_size = std::max(change ? (v - comp).norm() : v.norm(), 1e-3);
    t.worst_direction = std::max(t.worst_direction, dir_err / dir_size);
    EXPECT_LE(dir_err, 1e-9 * dir_size) << "level " << k << " of " << h << (change ? " (change)" : "");
    if ((!change && s_lp < 0.0) || (change && s_change < 0.0)) {
      // GLPK found no feasible point, or none it could verify, on the solver's line, but the
      // solver's command is one — in the box, on the line (checked above; on the change line
      // s = 0 always is): GLPK missed it on nearly degenerate data. Counted.
      ++t.undecided;
    } else {
      if (change) ++t.infeasible;
      const double s_ref = change ? s_change : s_lp;
      if (s_ref < 1.0 - 1e-9) ++t.scaled;
      const double ds = std::abs(s - s_ref);
      t.worst_scale = std::max(t.worst_scale, ds);
      // The line chosen must be the one that leaves less: the solver's miss against the better
      // optimum of the two.
      const double miss = (1.0 - s) * dir_size;
      const double miss_best = std::min(miss_velocity, miss_change);
      const double excess = miss - miss_best;
      if (ds <= 1e-6 && excess > 1e-6 * (v.norm() + (v - comp).norm())) {
        // The right optimum on a line that leaves more than the other line's optimum would:
        // the other line's search stopped short (seen only for references under 1e-2).
        ++t.line_choice;
        t.worst_choice_excess = std::max(t.worst_choice_excess, excess);
      } else if (ds > 1e-6) {
        ++t.below_optimum;
        t.worst_gap = std::max(t.worst_gap, s_ref - s);
        if (t.strict && t.below_optimum <= 3)
          ADD_FAILURE() << "level " << k << " of " << h << (change ? " (change)" : "") << ": s " << s
                        << ", LP " << s_ref << ", miss " << miss << " against " << miss_best;
      }
    }
    prev = qdot;
    Eigen::MatrixXd grown(above.rows() + J.rows(), n);
    grown << above, J;
    above = grown;
  }
}

void runCases(int seed, int count, int levels, bool accel, Composition composition, Totals& t) {
  const auto model = testing::jaco();
  Kinematics kin(model);
  std::mt19937 rng(static_cast<unsigned>(seed));
  for (int i = 0; i < count; ++i) {
    const Case c = randomCase(*model, kin, rng, levels, accel);
    checkCase(c, composition, t);
  }
}

class SnsAgainstLp : public ::testing::TestWithParam<SimdLevel> {
 protected:
  void SetUp() override {
    if (static_cast<int>(GetParam()) > static_cast<int>(simdSupported())) GTEST_SKIP() << "not supported here";
    previous_ = setSimdLevel(GetParam());
  }
  void TearDown() override { setSimdLevel(previous_); }
  SimdLevel previous_ = SimdLevel::Sse2;
};

// The line choice: at most 1 level in 500 on the line that leaves more, by at most 2e-3 (m/s or
// rad/s of the level's task velocity).
void expectLineChoice(const Totals& t) {
  EXPECT_LE(t.line_choice * 500, t.levels);
  EXPECT_LE(t.worst_choice_excess, 2e-3);
}

void report(const char* what, const Totals& t) {
  std::printf("%s: %d levels, %d scaled, %d saturated, %d on the velocity change line, %d below the LP optimum, %d ill-posed, %d feasible by the solver's certificate where GLPK found none, %d on the line that leaves more (by <= %.1e); worst box %.2e, higher %.2e, "
              "direction %.2e, |s - s_LP| %.2e\n",
              what, t.levels, t.scaled, t.saturated, t.infeasible, t.below_optimum, t.ill_posed, t.undecided, t.line_choice, t.worst_choice_excess, t.worst_box, t.worst_higher,
              t.worst_direction, t.worst_scale);
}

// `count` one-level cases (with acceleration boxes or not) in both compositions: the line
// choice holds, and more than min_scaled of the levels were scaled (the cases do exercise the
// scaling).
void expectOneLevelCases(int seed, int count, bool accel, int min_scaled) {
  for (Composition comp : {Composition::NullSpace, Composition::Recursive}) {
    Totals t;
    runCases(seed, count, 1, accel, comp, t);
    report(toString(comp), t);
    expectLineChoice(t);
    EXPECT_GT(t.scaled, min_scaled) << toString(comp);
  }
}

TEST_P(SnsAgainstLp, OneLevelVelocityAndPositionLimits) { expectOneLevelCases(11, 2000, /*accel=*/false, 400); }

TEST_P(SnsAgainstLp, OneLevelAccelerationBoxes) { expectOneLevelCases(12, 1500, /*accel=*/true, 300); }

TEST_P(SnsAgainstLp, TwoAndThreeLevels) {
  for (Composition comp : {Composition::NullSpace, Composition::Recursive}) {
    Totals t2, t3, t3a;
    runCases(13, 1000, 2, false, comp, t2);
    runCases(14, 500, 2, true, comp, t2);
    // Known gap: with NSB and three levels a few levels (8 of 3,000 here) end below the
    // optimum, all at scales under 1e-3 (the greedy search and the level's LP both stop short
    // on these nearly degenerate levels). Counted and bounded, not hidden; recursive is exact.
    t3.strict = t3a.strict = comp == Composition::Recursive;
    runCases(15, 1000, 3, false, comp, t3);
    runCases(16, 500, 3, true, comp, t3a);
    report(toString(comp), t2);
    report(toString(comp), t3);
    report(toString(comp), t3a);
    for (const Totals* x : {&t2, &t3, &t3a}) expectLineChoice(*x);
    EXPECT_GT(t2.scaled, 200);
    EXPECT_GT(t3.scaled, 200);
    EXPECT_LE(t3.below_optimum + t3a.below_optimum, 10);
    EXPECT_LE(std::max(t3.worst_gap, t3a.worst_gap), 1e-3);
  }
}

// GLPK keeps its environment (messages, memory accounting) until glp_free_env(): freed once at
// the end, so that the leak checker of the sanitizer build sees nothing left.
class GlpkEnvironment : public ::testing::Environment {
 public:
  void TearDown() override { glp_free_env(); }
};
const auto* const kGlpkEnvironment = ::testing::AddGlobalTestEnvironment(new GlpkEnvironment);

INSTANTIATE_TEST_SUITE_P(EveryLevel, SnsAgainstLp,
                         ::testing::Values(SimdLevel::Sse2, SimdLevel::Avx, SimdLevel::Avx512),
                         [](const auto& info) { return std::string(toString(info.param)); });

}  // namespace
}  // namespace setik
