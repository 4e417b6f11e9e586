#include "setik/control/hierarchy_solver.hpp"

#include <numeric>

#include "setik/error.hpp"

namespace setik {

namespace {
int maxOf(const std::vector<int>& v) {
  int m = 1;
  for (int x : v) m = std::max(m, x);
  return m;
}
}  // namespace

HierarchySolver::HierarchySolver(int dof, std::vector<int> max_rows, const SolverConfig& config,
                                 double qdot_max_norm)
    : dof_(dof),
      max_rows_(std::move(max_rows)),
      rows_(max_rows_.size(), 0),
      config_(config),
      qdot_max_norm_(qdot_max_norm),
      projector_(dof, maxOf(max_rows_), config.rank_tolerance),
      qdot_l_(Eigen::VectorXd::Zero(dof)) {
  for (int m : max_rows_) {
    if (m < 0) throw Error("HierarchySolver", "max_rows", "must be >= 0");
    J_.push_back(Eigen::MatrixXd::Zero(m, dof));
    Jp_.push_back(Eigen::MatrixXd::Zero(config.composition == Composition::Recursive ? m : 0, dof));
    r_.push_back(Eigen::VectorXd::Zero(m));
    rr_.push_back(Eigen::VectorXd::Zero(config.composition == Composition::Recursive ? m : 0));
    dls_.emplace_back(dof, std::max(m, 1), config.rank_tolerance);
  }
}

void HierarchySolver::setRows(int level, int rows) {
  if (rows < 0 || rows > max_rows_[static_cast<std::size_t>(level)])
    throw Error("HierarchySolver", "rows", "level " + std::to_string(level) + " holds at most " +
                                               std::to_string(max_rows_[static_cast<std::size_t>(level)]));
  rows_[static_cast<std::size_t>(level)] = rows;
}

void HierarchySolver::solve(Eigen::Ref<Eigen::VectorXd> qdot, LevelDiagnostics* diagnostics) {
  projector_.reset();
  qdot.setZero();
  const int h = numLevels();
  int last = -1;
  for (int l = 0; l < h; ++l)
    if (rows_[static_cast<std::size_t>(l)] > 0) last = l;
  for (int l = 0; l < h; ++l) {
    const std::size_t L = static_cast<std::size_t>(l);
    const int m = rows_[L];
    LevelDiagnostics d;
    d.rows = m;
    if (m > 0) {
      auto J = J_[L].topRows(m);
      auto r = r_[L].head(m);
      DampedInverse& dls = dls_[L];
      if (config_.composition == Composition::NullSpace) {
        dls.solve(J, r, qdot_max_norm_, config_.damping, qdot_l_);
        projector_.apply(qdot_l_);
      } else {
        auto Jp = Jp_[L].topRows(m);
        auto rr = rr_[L].head(m);
        Jp = J;
        projector_.applyRight(Jp);
        rr = r;
        rr.noalias() -= J * qdot;
        dls.solve(Jp, rr, qdot_max_norm_, config_.damping, qdot_l_);
      }
      qdot += qdot_l_;
      if (l != last) projector_.addRows(J);
      d.damping = dls.lambda();
      d.s_min = dls.sMin();
      d.rank = dls.rank();
    }
    if (diagnostics) diagnostics[l] = d;
  }
}

}  // namespace setik
