#include "codec/tt_round.h"

#include <Eigen/Dense>
#include <algorithm>

namespace cspz::detail {

namespace {

// Core k stores entry (i, alpha, beta) at (i * ra + alpha) * rb + beta: its left unfolding
// (rows i * ra + alpha, columns beta) is that row-major matrix; its right unfolding has rows
// alpha and columns i * rb + beta.
Eigen::MatrixXd left_unfolding(const std::vector<double>& core, int64_t n, int ra, int rb) {
  Eigen::MatrixXd m(n * ra, rb);
  for (int64_t row = 0; row < n * ra; ++row) {
    for (int beta = 0; beta < rb; ++beta) m(row, beta) = core[static_cast<size_t>(row * rb + beta)];
  }
  return m;
}

std::vector<double> from_left_unfolding(const Eigen::MatrixXd& m) {
  std::vector<double> core(static_cast<size_t>(m.size()));
  for (Eigen::Index row = 0; row < m.rows(); ++row) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) core[static_cast<size_t>(row * m.cols() + c)] = m(row, c);
  }
  return core;
}

Eigen::MatrixXd right_unfolding(const std::vector<double>& core, int64_t n, int ra, int rb) {
  Eigen::MatrixXd m(ra, n * rb);
  for (int64_t i = 0; i < n; ++i) {
    for (int alpha = 0; alpha < ra; ++alpha) {
      for (int beta = 0; beta < rb; ++beta)
        m(alpha, i * rb + beta) = core[static_cast<size_t>((i * ra + alpha) * rb + beta)];
    }
  }
  return m;
}

// REQUIRES: m.cols() == n * rb.
std::vector<double> from_right_unfolding(const Eigen::MatrixXd& m, int64_t n, int rb) {
  const auto ra = static_cast<int>(m.rows());
  std::vector<double> core(static_cast<size_t>(m.size()));
  for (int64_t i = 0; i < n; ++i) {
    for (int alpha = 0; alpha < ra; ++alpha) {
      for (int beta = 0; beta < rb; ++beta)
        core[static_cast<size_t>((i * ra + alpha) * rb + beta)] = m(alpha, i * rb + beta);
    }
  }
  return core;
}

}  // namespace

TtCores tt_round(const TtCores& input, double drop_below, int max_bond) {
  TtCores tt = input;
  const int d = tt.rank;
  // Right to left: cores 1..d-1 right-orthonormal, what they held moved into core 0.
  for (int k = d - 1; k >= 1; --k) {
    const size_t ku = static_cast<size_t>(k);
    const Eigen::MatrixXd r = right_unfolding(tt.cores[ku], tt.shape[k], tt.bond[k], tt.bond[k + 1]);
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(r.transpose());
    const Eigen::Index m = std::min(r.rows(), r.cols());
    const Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(r.cols(), m);
    const Eigen::MatrixXd upper = qr.matrixQR().topRows(m).triangularView<Eigen::Upper>();
    tt.cores[ku] = from_right_unfolding(q.transpose(), tt.shape[k], tt.bond[k + 1]);
    const Eigen::MatrixXd left = left_unfolding(tt.cores[ku - 1], tt.shape[k - 1], tt.bond[k - 1], tt.bond[k]);
    tt.cores[ku - 1] = from_left_unfolding(left * upper.transpose());
    tt.bond[k] = static_cast<int>(m);
  }
  // Left to right: truncated SVDs of each core's left unfolding, the rest pushed right. Jacobi:
  // an unfolding has at most kMaxTtBondRank columns, where it is accurate and quick (Eigen's
  // BDCSVD runs it itself below 16 columns), and it compiles in well under half the time.
  for (int k = 0; k + 1 < d; ++k) {
    const size_t ku = static_cast<size_t>(k);
    const Eigen::MatrixXd left = left_unfolding(tt.cores[ku], tt.shape[k], tt.bond[k], tt.bond[k + 1]);
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(left, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::VectorXd& sigma = svd.singularValues();
    Eigen::Index keep = 0;
    while (keep < sigma.size() && keep < max_bond && sigma(keep) > drop_below) ++keep;
    keep = std::max<Eigen::Index>(keep, 1);
    tt.cores[ku] = from_left_unfolding(svd.matrixU().leftCols(keep));
    const Eigen::MatrixXd carry = sigma.head(keep).asDiagonal() * svd.matrixV().leftCols(keep).transpose();
    const Eigen::MatrixXd right = right_unfolding(tt.cores[ku + 1], tt.shape[k + 1], tt.bond[k + 1], tt.bond[k + 2]);
    tt.cores[ku + 1] = from_right_unfolding(carry * right, tt.shape[k + 1], tt.bond[k + 2]);
    tt.bond[k + 1] = static_cast<int>(keep);
  }
  return tt;
}

}  // namespace cspz::detail
