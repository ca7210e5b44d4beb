#include "codec/tt_cross.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace cspz::detail {

namespace {

// A prefix (axes 0..k-1) or a suffix (axes k..rank-1) of a voxel: the other entries are unused.
using Index = Coord;

// Rows of `a` (n x r, n >= r, full column rank) whose r x r submatrix has nearly the largest
// volume: a pivoted LU's pivots, then swaps while some entry of a a[rows]^-1 exceeds 1 + 1e-2.
// *b gets a a[rows]^-1, whose rows `rows` are the identity's.
std::vector<Eigen::Index> maxvol(const Eigen::MatrixXd& a, Eigen::MatrixXd* b) {
  const Eigen::Index r = a.cols();
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
  std::vector<Eigen::Index> rows(static_cast<size_t>(r));
  // P a Q = L U: P's inverse maps the pivot positions 0..r-1 to the rows of a.
  const Eigen::PermutationMatrix<Eigen::Dynamic> inverse = lu.permutationP().inverse();
  for (Eigen::Index j = 0; j < r; ++j) rows[static_cast<size_t>(j)] = inverse.indices()[j];
  for (int iteration = 0; iteration < 200; ++iteration) {
    Eigen::MatrixXd sub(r, r);
    for (Eigen::Index j = 0; j < r; ++j) sub.row(j) = a.row(rows[static_cast<size_t>(j)]);
    *b = sub.transpose().partialPivLu().solve(a.transpose()).transpose();
    Eigen::Index i = 0, j = 0;
    const double largest = b->cwiseAbs().maxCoeff(&i, &j);
    if (largest <= 1.0 + 1e-2) break;
    rows[static_cast<size_t>(j)] = i;
  }
  return rows;
}

// The bond rank that keeps singular values `s` (descending) down to tolerance times their norm.
Eigen::Index bond_rank(const Eigen::VectorXd& s, double tolerance, int max_bond) {
  const double total = s.squaredNorm();
  double dropped = 0.0;
  Eigen::Index r = s.size();
  while (r > 1 && dropped + s(r - 1) * s(r - 1) <= tolerance * tolerance * total) {
    dropped += s(r - 1) * s(r - 1);
    --r;
  }
  return std::min<Eigen::Index>(r, max_bond);
}

class Cross {
 public:
  Cross(int rank, const Coord& shape, const TtSampler& sampler, const TtCrossOptions& options)
      : d_(rank), shape_(shape), sampler_(sampler), options_(options), left_(rank + 1), right_(rank + 1) {
    left_[0] = {Index{}};
    right_[static_cast<size_t>(d_)] = {Index{}};
    std::mt19937_64 rng(options.seed);
    for (int k = d_ - 1; k >= 1; --k) {
      // Distinct random suffixes, each an index of axis k before a suffix of the next set.
      const auto& next = right_[static_cast<size_t>(k + 1)];
      std::vector<Index>& set = right_[static_cast<size_t>(k)];
      const int64_t possible = shape_[k] * static_cast<int64_t>(next.size());
      const auto want = static_cast<size_t>(std::min<int64_t>(options.start_bond, possible));
      for (int attempt = 0; set.size() < want && attempt < 1000; ++attempt) {
        Index s = next[static_cast<size_t>(rng() % next.size())];
        s[k] = static_cast<int64_t>(rng() % static_cast<uint64_t>(shape_[k]));
        if (std::find(set.begin(), set.end(), s) == set.end()) set.push_back(s);
      }
    }
  }

  Result<TtCrossResult> run() {
    TtCrossResult out;
    if (d_ == 1) {
      Eigen::MatrixXd m;
      CSPZ_RETURN_IF_ERROR(fibre(0, &m, &out.evaluations));
      out.cores.rank = 1;
      out.cores.shape = shape_;
      out.cores.bond[0] = out.cores.bond[1] = 1;
      out.cores.cores.assign(1, std::vector<double>(m.data(), m.data() + m.size()));
      out.sweeps = 1;
      return out;
    }
    std::mt19937_64 rng(options_.seed ^ 0x9E3779B97F4A7C15ull);
    std::vector<Coord> check(256);
    for (Coord& v : check) {
      for (int a = 0; a < d_; ++a) v[a] = static_cast<int64_t>(rng() % static_cast<uint64_t>(shape_[a]));
    }
    std::vector<double> before;
    for (int sweep = 1; sweep <= options_.max_sweeps; ++sweep) {
      CSPZ_RETURN_IF_ERROR(left_to_right(&out));
      out.sweeps = sweep;
      std::vector<double> now(check.size());
      const TtView view = out.cores.view();
      double largest = 0.0, moved = 0.0;
      for (size_t i = 0; i < check.size(); ++i) {
        now[i] = tt_product(view, check[i]);
        largest = std::max(largest, std::abs(now[i]));
        if (!before.empty()) moved = std::max(moved, std::abs(now[i] - before[i]));
      }
      const bool same_ranks =
          !before.empty() && std::equal(std::begin(bonds_), std::end(bonds_), std::begin(previous_bonds_));
      if (same_ranks && moved <= options_.tolerance * largest) break;
      before = std::move(now);
      std::copy(std::begin(bonds_), std::end(bonds_), std::begin(previous_bonds_));
      if (sweep < options_.max_sweeps) CSPZ_RETURN_IF_ERROR(right_to_left(&out));
    }
    return out;
  }

 private:
  // The two-site fibre of bond k + 1 (axes k and k + 1; for rank 1, axis 0 alone): rows
  // (left_[k] x axis k), columns (axis k + 1 x right_[k + 2]).
  Status fibre(int k, Eigen::MatrixXd* m, int64_t* evaluations) const {
    const auto& left = left_[static_cast<size_t>(k)];
    const bool two = k + 1 < d_;
    const auto& right = right_[static_cast<size_t>(two ? k + 2 : k + 1)];
    const int64_t n0 = shape_[k], n1 = two ? shape_[k + 1] : 1;
    const auto rows = static_cast<Eigen::Index>(static_cast<int64_t>(left.size()) * n0);
    const auto cols = static_cast<Eigen::Index>(n1 * static_cast<int64_t>(right.size()));
    std::vector<Coord> voxels(static_cast<size_t>(rows * cols));
    size_t at = 0;
    for (Eigen::Index c = 0; c < cols; ++c) {  // column-major, as Eigen keeps m
      const Index& suffix = right[static_cast<size_t>(c % static_cast<Eigen::Index>(right.size()))];
      const int64_t j = c / static_cast<Eigen::Index>(right.size());
      for (Eigen::Index r = 0; r < rows; ++r) {
        Coord v = suffix;
        const Index& prefix = left[static_cast<size_t>(r / n0)];
        for (int a = 0; a < k; ++a) v[a] = prefix[a];
        v[k] = r % n0;
        if (two) v[k + 1] = j;
        voxels[at++] = v;
      }
    }
    m->resize(rows, cols);
    CSPZ_RETURN_IF_ERROR(sampler_(voxels, std::span<double>(m->data(), static_cast<size_t>(m->size()))));
    *evaluations += static_cast<int64_t>(voxels.size());
    if (!m->allFinite())
      return Status::invalid_argument("the sampled function is not finite at a voxel the cross asked");
    return Status::ok();
  }

  Status left_to_right(TtCrossResult* out) {
    TtCores& tt = out->cores;
    tt.rank = d_;
    tt.shape = shape_;
    tt.bond[0] = tt.bond[d_] = 1;
    tt.cores.assign(static_cast<size_t>(d_), {});
    for (int k = 0; k + 1 < d_; ++k) {
      Eigen::MatrixXd m;
      CSPZ_RETURN_IF_ERROR(fibre(k, &m, &out->evaluations));
      const Eigen::BDCSVD<Eigen::MatrixXd> svd(m, Eigen::ComputeThinU);
      const Eigen::Index r = bond_rank(svd.singularValues(), options_.tolerance, options_.max_bond);
      Eigen::MatrixXd b;
      const std::vector<Eigen::Index> rows = maxvol(svd.matrixU().leftCols(r), &b);
      // Core k: b, row (alpha, i) = alpha * n_k + i, as slices i of r_k x r rows.
      const int64_t n = shape_[k];
      const int64_t bond = static_cast<int64_t>(left_[static_cast<size_t>(k)].size());
      std::vector<double>& core = tt.cores[static_cast<size_t>(k)];
      core.assign(static_cast<size_t>(n * bond * r), 0.0);
      for (int64_t alpha = 0; alpha < bond; ++alpha) {
        for (int64_t i = 0; i < n; ++i) {
          for (Eigen::Index beta = 0; beta < r; ++beta)
            core[static_cast<size_t>((i * bond + alpha) * r + beta)] = b(alpha * n + i, beta);
        }
      }
      std::vector<Index> next(static_cast<size_t>(r));
      for (Eigen::Index j = 0; j < r; ++j) {
        const Eigen::Index row = rows[static_cast<size_t>(j)];
        Index p = left_[static_cast<size_t>(k)][static_cast<size_t>(row / n)];
        p[k] = row % n;
        next[static_cast<size_t>(j)] = p;
      }
      left_[static_cast<size_t>(k + 1)] = std::move(next);
      tt.bond[k + 1] = static_cast<int>(r);
      bonds_[k + 1] = static_cast<int>(r);
      if (k + 2 == d_) {
        // The last core: the function at the last left set, slices i of r x 1.
        const int64_t last = shape_[d_ - 1];
        std::vector<double>& tail = tt.cores[static_cast<size_t>(d_ - 1)];
        tail.assign(static_cast<size_t>(last * r), 0.0);
        for (Eigen::Index beta = 0; beta < r; ++beta) {
          for (int64_t j = 0; j < last; ++j)
            tail[static_cast<size_t>(j * r + beta)] = m(rows[static_cast<size_t>(beta)], j);
        }
      }
    }
    return Status::ok();
  }

  Status right_to_left(TtCrossResult* out) {
    for (int k = d_ - 2; k >= 0; --k) {
      Eigen::MatrixXd m;
      CSPZ_RETURN_IF_ERROR(fibre(k, &m, &out->evaluations));
      const Eigen::BDCSVD<Eigen::MatrixXd> svd(m, Eigen::ComputeThinV);
      const Eigen::Index r = bond_rank(svd.singularValues(), options_.tolerance, options_.max_bond);
      Eigen::MatrixXd b;
      const std::vector<Eigen::Index> cols = maxvol(svd.matrixV().leftCols(r), &b);
      const auto& right = right_[static_cast<size_t>(k + 2)];
      std::vector<Index> next(static_cast<size_t>(r));
      for (Eigen::Index j = 0; j < r; ++j) {
        const Eigen::Index col = cols[static_cast<size_t>(j)];
        Index s = right[static_cast<size_t>(col % static_cast<Eigen::Index>(right.size()))];
        s[k + 1] = col / static_cast<Eigen::Index>(right.size());
        next[static_cast<size_t>(j)] = s;
      }
      right_[static_cast<size_t>(k + 1)] = std::move(next);
    }
    return Status::ok();
  }

  int d_;
  Coord shape_;
  const TtSampler& sampler_;
  TtCrossOptions options_;
  std::vector<std::vector<Index>> left_, right_;  // per bond k: prefixes of axes < k, suffixes of axes >= k
  int bonds_[kMaxRank + 1] = {}, previous_bonds_[kMaxRank + 1] = {};
};

}  // namespace

Result<TtCrossResult> tt_cross(int rank, const Coord& shape, const TtSampler& sampler, const TtCrossOptions& options) {
  if (rank < 1 || rank > kMaxRank) return Status::invalid_argument("tt_cross: rank outside 1..kMaxRank");
  for (int a = 0; a < rank; ++a) {
    if (shape[a] < 1) return Status::invalid_argument("tt_cross: an axis has no samples");
  }
  if (!(options.tolerance >= 0.0) || options.max_bond < 1 || options.max_bond > kMaxTtBondRank ||
      options.max_sweeps < 1 || options.start_bond < 1) {
    return Status::invalid_argument("tt_cross: options out of range");
  }
  return Cross(rank, shape, sampler, options).run();
}

}  // namespace cspz::detail
