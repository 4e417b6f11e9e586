#include "setik/control/damping.hpp"

#include <cmath>

namespace setik {

double baerlocherDamping(double s_min, double sigma_star) {
  if (s_min >= sigma_star) return 0.0;
  if (s_min >= 0.5 * sigma_star) return std::sqrt(s_min * (sigma_star - s_min));
  return 0.5 * sigma_star;
}

namespace {
// Singular values come from the eigenvalues of J Jᵀ, accurate to about sqrt(eps)·s_max: the DLS
// rank cutoff is never tighter than that.
constexpr double kMinCutoff = 1e-7;
}  // namespace

DampedInverse::DampedInverse(int dof, int max_rows, double rank_tolerance)
    : dof_(dof), max_rows_(max_rows), tol_(std::max(rank_tolerance, kMinCutoff)) {
  eig_.reserve(static_cast<std::size_t>(max_rows));
  JJt_.reserve(static_cast<std::size_t>(max_rows));
  for (int m = 1; m <= max_rows; ++m) {
    eig_.emplace_back(m);
    JJt_.push_back(Eigen::MatrixXd::Identity(m, m));
    eig_.back().compute(JJt_.back());  // touch every buffer once
  }
  y_ = Eigen::VectorXd::Zero(std::max(max_rows, 1));
  z_ = Eigen::VectorXd::Zero(std::max(max_rows, 1));
}

double DampedInverse::solve(const Eigen::Ref<const Eigen::MatrixXd>& J,
                            const Eigen::Ref<const Eigen::VectorXd>& r, double qdot_max_norm,
                            bool damping, Eigen::Ref<Eigen::VectorXd> qdot) {
  const int m = static_cast<int>(J.rows());
  sigma_star_ = qdot_max_norm > 0.0 ? r.norm() / qdot_max_norm : 0.0;
  if (m == 0) {
    qdot.setZero();
    lambda_ = s_min_ = 0.0;
    rank_ = 0;
    return 0.0;
  }
  if (m == 1) {
    const double s = J.row(0).norm();
    s_min_ = s;
    lambda_ = damping ? baerlocherDamping(s, sigma_star_) : 0.0;
    rank_ = s > 1e-14 ? 1 : 0;
    const double den = s * s + lambda_ * lambda_;
    if (rank_ == 0 || den <= 0.0) {
      qdot.setZero();
    } else {
      qdot = J.row(0).transpose() * (r[0] / den);
    }
    return lambda_;
  }
  Eigen::MatrixXd& A = JJt_[static_cast<std::size_t>(m - 1)];
  auto& eig = eig_[static_cast<std::size_t>(m - 1)];
  A.noalias() = J * J.transpose();
  eig.compute(A);
  const auto& ev = eig.eigenvalues();  // ascending
  const auto& U = eig.eigenvectors();
  const double s_max = std::sqrt(std::max(ev[m - 1], 0.0));
  s_min_ = std::sqrt(std::max(ev[0], 0.0));
  const double cutoff = tol_ * s_max;
  rank_ = 0;
  for (int i = 0; i < m; ++i)
    if (std::sqrt(std::max(ev[i], 0.0)) > cutoff && s_max > 1e-14) ++rank_;
  if (rank_ < m) s_min_ = 0.0;  // rank-deficient (includes m > n): the smallest s is zero
  lambda_ = damping ? baerlocherDamping(s_min_, sigma_star_) : 0.0;
  auto y = y_.head(m);
  auto z = z_.head(m);
  y.noalias() = U.transpose() * r;
  for (int i = 0; i < m; ++i) {
    const double s = std::sqrt(std::max(ev[i], 0.0));
    z[i] = (s > cutoff && s_max > 1e-14) ? y[i] / (s * s + lambda_ * lambda_) : 0.0;
  }
  y.noalias() = U * z;
  qdot.noalias() = J.transpose() * y;
  return lambda_;
}

}  // namespace setik
