#pragma once
// HierarchySolver — solves one hierarchy of equality levels (no set-based logic):
// fill each level's rows (J_l, reference r_l = σ̇_d + K σ̃), then solve().
//   NSB:       q̇ = Σ_l N_{1,l−1} J_l^#_DLS r_l
//   Recursive: q̇_l = q̇_{l−1} + (J_l N_{1,l−1})^#_DLS (r_l − J_l q̇_{l−1})
// N from NullSpaceProjector (exact), damping from DampedInverse (Baerlocher). Empty levels
// are skipped. All buffers sized at construction; solve() does not allocate.
#include <Eigen/Core>
#include <vector>

#include "setik/control/damping.hpp"
#include "setik/control/projector.hpp"
#include "setik/control/solver_config.hpp"

namespace setik {

struct LevelDiagnostics {
  int rows = 0;          // rows solved at this level in the chosen hierarchy
  double damping = 0.0;  // λ used
  double s_min = 0.0;    // smallest singular value of the level's (projected) Jacobian
  int rank = 0;          // numerical rank of it
};

class HierarchySolver {
 public:
  // max_rows[l]: the most rows level l can hold.
  HierarchySolver(int dof, std::vector<int> max_rows, const SolverConfig& config,
                  double qdot_max_norm);

  int dof() const { return dof_; }
  int numLevels() const { return static_cast<int>(max_rows_.size()); }
  int maxRows(int level) const { return max_rows_[level]; }

  // Level inputs: set the row count, then write rows 0..rows−1.
  void setRows(int level, int rows);
  int rows(int level) const { return rows_[level]; }
  Eigen::Block<Eigen::MatrixXd> J(int level) { return J_[level].topRows(rows_[level]); }
  Eigen::VectorBlock<Eigen::VectorXd> reference(int level) { return r_[level].head(rows_[level]); }

  // Solve; writes q̇ (n) and per-level diagnostics (size numLevels(), may be null).
  void solve(Eigen::Ref<Eigen::VectorXd> qdot, LevelDiagnostics* diagnostics);

 private:
  int dof_;
  std::vector<int> max_rows_, rows_;
  SolverConfig config_;
  double qdot_max_norm_;
  std::vector<Eigen::MatrixXd> J_, Jp_;  // per level: rows, projected rows (recursive)
  std::vector<Eigen::VectorXd> r_, rr_;
  std::vector<DampedInverse> dls_;
  NullSpaceProjector projector_;
  Eigen::VectorXd qdot_l_;
};

}  // namespace setik
