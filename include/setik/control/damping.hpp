#pragma once
// Damped least-squares inverse with Baerlocher's dynamic damping (DESIGN.md §2).
//
//   σ* = ‖r‖ / ‖q̇‖_max, with r the level's task-space reference velocity σ̇_d + K σ̃ (that is
//        our choice of "‖σ̃‖": it is what the inverse multiplies) and ‖q̇‖_max the norm of the
//        joint velocity-limit vector (SolverConfig::max_joint_velocity_norm overrides it);
//   λ = 0 if s_min ≥ σ*;  sqrt(s_min (σ* − s_min)) if σ*/2 ≤ s_min < σ*;  σ*/2 if s_min < σ*/2;
//   J^#_DLS r = Σ_i s_i/(s_i² + λ²) v_i u_iᵀ r, components with s_i² + λ² ≤ (tol·s_max)² dropped
//   (rank cutoff: finite when J is singular and σ* is tiny).
// Computed from the eigen-decomposition of J Jᵀ (m×m), preallocated for every row count
// 1..max_rows: solve() does not allocate.
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <vector>

namespace setik {

// Baerlocher's damping factor λ for smallest singular value s_min and threshold σ*.
double baerlocherDamping(double s_min, double sigma_star);

class DampedInverse {
 public:
  DampedInverse(int dof, int max_rows, double rank_tolerance = 1e-9);

  // q̇ = J^#_DLS r for J (m×n, m ≤ max_rows), r (m). damping=false: λ = 0 (rank cutoff only).
  // Returns λ.
  double solve(const Eigen::Ref<const Eigen::MatrixXd>& J, const Eigen::Ref<const Eigen::VectorXd>& r,
               double qdot_max_norm, bool damping, Eigen::Ref<Eigen::VectorXd> qdot);

  double lambda() const { return lambda_; }
  double sMin() const { return s_min_; }       // smallest singular value of the last J (0 if m > rank)
  double sigmaStar() const { return sigma_star_; }
  int rank() const { return rank_; }           // numerical rank of the last J

 private:
  int dof_, max_rows_;
  double tol_;
  double lambda_ = 0, s_min_ = 0, sigma_star_ = 0;
  int rank_ = 0;
  std::vector<Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>> eig_;  // index m-1
  std::vector<Eigen::MatrixXd> JJt_;                                 // index m-1
  Eigen::VectorXd y_, z_;
};

}  // namespace setik
