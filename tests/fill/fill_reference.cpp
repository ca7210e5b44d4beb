#include "fill_reference.h"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <set>

namespace cspz::test {

namespace {

Coord coords_of(const Block& block, int64_t voxel) {
  Coord c{};
  for (int a = block.rank - 1; a >= 0; --a) {
    c[a] = voxel % block.shape[a];
    voxel /= block.shape[a];
  }
  return c;
}

int64_t flat_of(const Block& block, const Coord& c) {
  int64_t f = 0;
  for (int a = 0; a < block.rank; ++a) f = f * block.shape[a] + c[a];
  return f;
}

}  // namespace

std::vector<int64_t> neighbours_of(const Block& block, int64_t voxel) {
  std::vector<int64_t> out;
  const Coord c = coords_of(block, voxel);
  for (int a = 0; a < block.rank; ++a) {
    for (int step : {-1, 1}) {
      Coord d = c;
      d[a] += step;
      if (d[a] >= 0 && d[a] < block.shape[a]) out.push_back(flat_of(block, d));
    }
  }
  return out;
}

Block random_block(int rank, const Coord& shape, double forbidden_probability, double noise, std::mt19937& rng) {
  Block b;
  b.rank = rank;
  int64_t n = 1;
  for (int a = 0; a < rank; ++a) {
    b.shape[a] = shape[a];
    n *= shape[a];
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<double> freq(static_cast<size_t>(rank));
  for (double& f : freq) f = 0.2 + unit(rng);
  b.values.resize(static_cast<size_t>(n));
  b.forbidden.resize(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) {
    const Coord c = coords_of(b, i);
    double v = 0.5;
    for (int a = 0; a < rank; ++a) v += std::sin(freq[a] * static_cast<double>(c[a]) + a);
    v += noise * (unit(rng) - 0.5);
    b.forbidden[i] = unit(rng) < forbidden_probability ? 1 : 0;
    b.values[i] = b.forbidden[i] ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(v);
  }
  return b;
}

std::vector<double> reference_mean_fill(const Block& block) {
  const int64_t n = block.voxels();
  std::vector<int64_t> label(static_cast<size_t>(n), -1);
  for (int64_t i = 0; i < n; ++i) {
    if (block.forbidden[i]) label[i] = i;
  }
  for (bool changed = true; changed;) {
    changed = false;
    for (int64_t i = 0; i < n; ++i) {
      if (!block.forbidden[i]) continue;
      for (int64_t u : neighbours_of(block, i)) {
        if (block.forbidden[u] && label[u] < label[i]) {
          label[i] = label[u];
          changed = true;
        }
      }
    }
  }
  std::vector<double> out(block.values.begin(), block.values.end());
  for (int64_t region = 0; region < n; ++region) {
    if (!block.forbidden[region] || label[region] != region) continue;
    std::set<int64_t> bounding;
    for (int64_t i = 0; i < n; ++i) {
      if (label[i] != region) continue;
      for (int64_t u : neighbours_of(block, i)) {
        if (!block.forbidden[u]) bounding.insert(u);
      }
    }
    double sum = 0.0;
    for (int64_t u : bounding) sum += block.values[u];
    for (int64_t i = 0; i < n; ++i) {
      if (label[i] == region) out[i] = sum / static_cast<double>(bounding.size());
    }
  }
  return out;
}

std::vector<double> reference_neighbour_fill(const Block& block) {
  const int64_t n = block.voxels();
  std::vector<double> out(block.values.begin(), block.values.end());
  std::vector<bool> valued(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) valued[i] = !block.forbidden[i];
  for (bool any_left = true; any_left;) {
    any_left = false;
    std::vector<bool> valued_before = valued;
    std::vector<double> before = out;
    for (int64_t i = 0; i < n; ++i) {
      if (valued_before[i]) continue;
      double sum = 0.0;
      int count = 0;
      for (int64_t u : neighbours_of(block, i)) {
        if (valued_before[u]) {
          sum += before[u];
          ++count;
        }
      }
      if (count > 0) {
        out[i] = sum / count;
        valued[i] = true;
      } else {
        any_left = true;
      }
    }
  }
  return out;
}

namespace {

DenseSolve solve_dense(const Block& block, const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                       const std::vector<int64_t>& unknowns) {
  const auto lu = a.fullPivLu();
  DenseSolve out;
  out.values.assign(block.values.begin(), block.values.end());
  const Eigen::VectorXd x = lu.solve(b);
  for (size_t r = 0; r < unknowns.size(); ++r) out.values[unknowns[r]] = x(static_cast<Eigen::Index>(r));
  out.inverse_norm = lu.inverse().cwiseAbs().rowwise().sum().maxCoeff();
  return out;
}

}  // namespace

DenseSolve reference_harmonic_fill(const Block& block) {
  const int64_t n = block.voxels();
  std::vector<int64_t> unknown(static_cast<size_t>(n), -1);
  int64_t m = 0;
  for (int64_t i = 0; i < n; ++i) {
    if (block.forbidden[i]) unknown[i] = m++;
  }
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(m, m);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(m);
  for (int64_t i = 0; i < n; ++i) {
    if (!block.forbidden[i]) continue;
    for (int64_t u : neighbours_of(block, i)) {
      a(unknown[i], unknown[i]) += 1.0;
      if (block.forbidden[u]) {
        a(unknown[i], unknown[u]) -= 1.0;
      } else {
        b(unknown[i]) += block.values[u];
      }
    }
  }
  std::vector<int64_t> unknowns;
  for (int64_t i = 0; i < n; ++i) {
    if (block.forbidden[i]) unknowns.push_back(i);
  }
  return solve_dense(block, a, b, unknowns);
}

DenseSolve reference_biharmonic_fill(const Block& block) {
  const int64_t n = block.voxels();
  Eigen::MatrixXd lap = Eigen::MatrixXd::Zero(n, n);
  for (int64_t i = 0; i < n; ++i) {
    for (int64_t u : neighbours_of(block, i)) {
      lap(i, u) += 1.0;
      lap(i, i) -= 1.0;
    }
  }
  const Eigen::MatrixXd bilap = lap * lap;
  std::vector<int64_t> unknowns, knowns;
  for (int64_t i = 0; i < n; ++i) (block.forbidden[i] ? unknowns : knowns).push_back(i);
  const auto m = static_cast<Eigen::Index>(unknowns.size());
  Eigen::MatrixXd a(m, m);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(m);
  for (Eigen::Index r = 0; r < m; ++r) {
    for (Eigen::Index c = 0; c < m; ++c) a(r, c) = bilap(unknowns[r], unknowns[c]);
    for (int64_t k : knowns) b(r) -= bilap(unknowns[r], k) * block.values[k];
  }
  return solve_dense(block, a, b, unknowns);
}

double laplacian_at(const Block& block, const std::vector<double>& x, int64_t voxel) {
  double sum = 0.0;
  for (int64_t u : neighbours_of(block, voxel)) sum += x[u] - x[voxel];
  return sum;
}

double bilaplacian_at(const Block& block, const std::vector<double>& x, int64_t voxel) {
  double sum = 0.0;
  const double here = laplacian_at(block, x, voxel);
  for (int64_t u : neighbours_of(block, voxel)) sum += laplacian_at(block, x, u) - here;
  return sum;
}

}  // namespace cspz::test
