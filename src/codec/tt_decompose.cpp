#include "codec/tt_decompose.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/parallel_for.h"

namespace cspz::detail {

namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMap = Eigen::Map<const RowMatrix>;

// The left singular vectors of the m x n row-major matrix `unfolding` whose singular values
// exceed `drop_below` (at least one, at most max_bond), from the eigenvectors of its m x m Gram
// matrix, largest first. The Gram matrix loses singular values below about 1e-8 of the largest,
// far below any tolerance the codec is asked for.
Eigen::MatrixXd leading_left_vectors(const RowMap& unfolding, double drop_below, int max_bond) {
  const Eigen::Index m = unfolding.rows();
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(m, m);
  gram.selfadjointView<Eigen::Lower>().rankUpdate(unfolding);
  gram = gram.selfadjointView<Eigen::Lower>();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(gram);
  const Eigen::VectorXd& lambda = eigen.eigenvalues();  // ascending
  const Eigen::Index limit = std::min<Eigen::Index>({m, unfolding.cols(), max_bond});
  Eigen::Index keep = 0;
  while (keep < limit) {
    const double l = lambda(m - 1 - keep);
    if (!(l > 0.0) || std::sqrt(l) <= drop_below) break;
    ++keep;
  }
  keep = std::max<Eigen::Index>(keep, 1);
  Eigen::MatrixXd u(m, keep);
  for (Eigen::Index c = 0; c < keep; ++c) u.col(c) = eigen.eigenvectors().col(m - 1 - c);
  return u;
}

}  // namespace

TtView TtCores::view() const {
  TtView v;
  v.rank = rank;
  v.shape = shape;
  for (int k = 0; k <= rank; ++k) v.bond[k] = bond[k];
  for (int k = 0; k < rank; ++k) v.cores[k] = cores[static_cast<size_t>(k)].data();
  return v;
}

int64_t TtCores::parameters() const {
  int64_t n = 0;
  for (const auto& c : cores) n += static_cast<int64_t>(c.size());
  return n;
}

TtCores tt_svd_dense(int rank, const Coord& shape, std::span<const double> values, const TtSvdOptions& options) {
  TtCores tt;
  tt.rank = rank;
  tt.shape = shape;
  tt.bond[0] = 1;
  tt.bond[rank] = 1;
  tt.cores.resize(static_cast<size_t>(rank));
  // Invariant: `rest` (or `values` before the first step) is the bond[k] * prod shape[k..] row-major
  // remainder: the grid equals cores 0..k-1 times it.
  std::vector<double> rest;
  const double* current = values.data();
  int64_t columns = 1;
  for (int k = 0; k < rank; ++k) columns *= shape[k];
  for (int k = 0; k + 1 < rank; ++k) {
    const int64_t rows = tt.bond[k] * shape[k];
    columns /= shape[k];
    const RowMap unfolding(current, rows, columns);
    const Eigen::MatrixXd u = leading_left_vectors(unfolding, options.drop_below, options.max_bond);
    const int r = static_cast<int>(u.cols());
    tt.bond[k + 1] = r;
    // Core k: slice i, entry (alpha, beta) = u(alpha * n_k + i, beta).
    std::vector<double>& core = tt.cores[static_cast<size_t>(k)];
    core.resize(static_cast<size_t>(rows * r));
    for (int64_t i = 0; i < shape[k]; ++i) {
      for (int alpha = 0; alpha < tt.bond[k]; ++alpha) {
        for (int beta = 0; beta < r; ++beta) {
          core[static_cast<size_t>((i * tt.bond[k] + alpha) * r + beta)] = u(alpha * shape[k] + i, beta);
        }
      }
    }
    RowMatrix next = u.transpose() * unfolding;  // r x columns: rows (beta), columns (i_{k+1}, ...)
    rest.assign(next.data(), next.data() + next.size());
    current = rest.data();
  }
  // The last core: the remainder, bond[rank-1] x shape[rank-1], as slices of bond x 1.
  const int k = rank - 1;
  std::vector<double>& core = tt.cores[static_cast<size_t>(k)];
  core.resize(static_cast<size_t>(tt.bond[k] * shape[k]));
  for (int64_t i = 0; i < shape[k]; ++i) {
    for (int alpha = 0; alpha < tt.bond[k]; ++alpha) {
      core[static_cast<size_t>(i * tt.bond[k] + alpha)] = current[alpha * shape[k] + i];
    }
  }
  return tt;
}

Result<TtCores> tt_svd(int rank, const Coord& shape, std::span<const float> values, std::span<const uint8_t> forbidden,
                       const TtSvdOptions& options) {
  if (rank < 1 || rank > kMaxRank) return Status::invalid_argument("tt: rank outside [1, 8]");
  int64_t voxels = 1;
  for (int a = 0; a < rank; ++a) voxels *= shape[a];
  if (values.size() != static_cast<size_t>(voxels) || forbidden.size() != values.size()) {
    return Status::invalid_argument("tt: field and mask sizes differ from the grid");
  }
  double free_sum = 0.0;
  int64_t free_count = 0;
  bool any_forbidden = false;
  for (size_t i = 0; i < values.size(); ++i) {
    if (forbidden[i]) {
      any_forbidden = true;
      continue;
    }
    free_sum += values[i];
    ++free_count;
  }
  const double mean = free_count > 0 ? free_sum / static_cast<double>(free_count) : 0.0;
  std::vector<double> filled(values.begin(), values.end());
  for (size_t i = 0; i < values.size(); ++i) {
    if (forbidden[i] && !std::isfinite(filled[i])) filled[i] = mean;
  }
  if (!any_forbidden) return tt_svd_dense(rank, shape, filled, options);
  // Hard imputation: decompose coarsely, fill the forbidden voxels with that TT, and decompose
  // again, 4x finer each round (refilling at the final threshold alone would reproduce the
  // initial fill, a fixed point).
  TtSvdOptions round_options = options;
  TtCores tt;
  for (int round = 0; round <= options.fill_rounds; ++round) {
    round_options.drop_below = options.drop_below * std::pow(4.0, options.fill_rounds - round);
    tt = tt_svd_dense(rank, shape, filled, round_options);
    if (round == options.fill_rounds) break;
    const TtView view = tt.view();
    CSPZ_RETURN_IF_ERROR(parallel_for(tt_slab_count(view), options.threads, [&](int64_t slab) {
      for_each_tt_run_in_slab(view, slab, [&](int64_t first, const double* products, int64_t n) {
        for (int64_t c = 0; c < n; ++c) {
          if (forbidden[static_cast<size_t>(first + c)]) filled[static_cast<size_t>(first + c)] = products[c];
        }
      });
      return Status::ok();
    }));
  }
  return tt;
}

}  // namespace cspz::detail
