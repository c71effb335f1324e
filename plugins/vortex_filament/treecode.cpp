#include "treecode.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace strand::vortex_filament {

namespace {

// A leaf holds at most this many sources: below it the direct sum is cheaper than the expansion.
constexpr int leaf_size = 32;

}  // namespace

Treecode::Treecode(int order, double theta) : order_(order), theta_(theta) {
  // expansion() keeps the a_k of |k| <= p + 1 on the stack: (p + 2)(p + 3)(p + 4) / 6 <= 816.
  if (order < 0 || order > max_order) throw std::invalid_argument("treecode order out of [0, 14]");
  for (int n = 0; n <= order + 1; ++n)
    for (int i = n; i >= 0; --i)
      for (int j = n - i; j >= 0; --j) {
        power_.push_back({i, j, n - i - j});
        degree_.push_back(n);
      }
  expanded_ = static_cast<int>(std::count_if(degree_.begin(), degree_.end(), [&](int n) { return n <= order; }));
  auto find = [&](std::array<int, 3> k) {
    if (k[0] < 0 || k[1] < 0 || k[2] < 0 || k[0] + k[1] + k[2] > order + 1) return -1;
    return static_cast<int>(std::find(power_.begin(), power_.end(), k) - power_.begin());
  };
  for (const std::array<int, 3>& k : power_) {
    std::array<int, 3> m1{}, m2{}, p1{};
    for (int d = 0; d < 3; ++d) {
      std::array<int, 3> e = k;
      e[static_cast<std::size_t>(d)] -= 1;
      m1[static_cast<std::size_t>(d)] = find(e);
      e[static_cast<std::size_t>(d)] -= 1;
      m2[static_cast<std::size_t>(d)] = find(e);
      e[static_cast<std::size_t>(d)] += 3;
      p1[static_cast<std::size_t>(d)] = find(e);
    }
    // The missing neighbours point at the zero after the coefficients (expansion()).
    for (int& i : m1) i = i < 0 ? static_cast<int>(max_coefficients) : i;
    for (int& i : m2) i = i < 0 ? static_cast<int>(max_coefficients) : i;
    const double n = degree_[minus1_.size()];
    recurrence_.push_back({n > 0 ? (2.0 * n - 1.0) / n : 0.0, n > 0 ? (n - 1.0) / n : 0.0});
    minus1_.push_back(m1);
    minus2_.push_back(m2);
    plus1_.push_back(p1);
  }
}

void Treecode::build(const Eigen::Matrix3Xd& sources, const Eigen::Matrix3Xd& charges) {
  const int m = static_cast<int>(sources.cols());
  source_order_.resize(static_cast<std::size_t>(m));
  std::iota(source_order_.begin(), source_order_.end(), 0);
  sources_ = sources;
  nodes_.clear();
  if (m == 0) return;
  nodes_.push_back({});
  nodes_[0].begin = 0;
  nodes_[0].end = m;
  // Breadth first: a node's children are made after it, so nodes_ grows while i walks it.
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const int begin = nodes_[i].begin, end = nodes_[i].end;
    if (end - begin <= leaf_size) continue;
    const int middle = split(begin, end);
    nodes_[i].first_child = static_cast<int>(nodes_.size());
    Node left, right;
    left.begin = begin;
    left.end = middle;
    right.begin = middle;
    right.end = end;
    nodes_.push_back(left);
    nodes_.push_back(right);
  }
  sources_.resize(3, m);
  charges_.resize(3, m);
  for (int s = 0; s < m; ++s) {
    sources_.col(s) = sources.col(source_order_[static_cast<std::size_t>(s)]);
    charges_.col(s) = charges.col(source_order_[static_cast<std::size_t>(s)]);
  }
  moments_.setZero(3, static_cast<Eigen::Index>(nodes_.size()) * expanded_);
  const int count = static_cast<int>(nodes_.size());
#pragma omp parallel for schedule(dynamic, 16)
  for (int i = 0; i < count; ++i) {
    Node& node = nodes_[static_cast<std::size_t>(i)];
    const auto block = sources_.middleCols(node.begin, node.end - node.begin);
    const Eigen::Vector3d low = block.rowwise().minCoeff(), high = block.rowwise().maxCoeff();
    node.centre = 0.5 * (low + high);
    node.radius = (block.colwise() - node.centre).colwise().norm().maxCoeff();
    node.moments = i * expanded_;
    // h^k for every |k| <= p by k = (k - e_d) + e_d, the first d with k_d > 0.
    std::vector<double> power(static_cast<std::size_t>(expanded_));
    for (int s = node.begin; s < node.end; ++s) {
      const Eigen::Vector3d h = sources_.col(s) - node.centre;
      power[0] = 1.0;
      for (int k = 1; k < expanded_; ++k) {
        const std::array<int, 3>& down = minus1_[static_cast<std::size_t>(k)];
        const std::array<int, 3>& kk = power_[static_cast<std::size_t>(k)];
        const int d = kk[0] > 0 ? 0 : (kk[1] > 0 ? 1 : 2);
        power[static_cast<std::size_t>(k)] = power[static_cast<std::size_t>(down[static_cast<std::size_t>(d)])] * h[d];
      }
      for (int k = 0; k < expanded_; ++k)
        moments_.col(node.moments + k) += power[static_cast<std::size_t>(k)] * charges_.col(s);
    }
  }
}

// Splits the sources [begin, end) at their median along the widest direction of their box.
int Treecode::split(int begin, int end) {
  Eigen::Vector3d low = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), high = -low;
  for (int s = begin; s < end; ++s) {
    low = low.cwiseMin(sources_.col(source_order_[static_cast<std::size_t>(s)]));
    high = high.cwiseMax(sources_.col(source_order_[static_cast<std::size_t>(s)]));
  }
  Eigen::Index axis = 0;
  (high - low).maxCoeff(&axis);
  const int middle = begin + (end - begin) / 2;
  std::nth_element(source_order_.begin() + begin, source_order_.begin() + middle, source_order_.begin() + end,
                   [&](int a, int b) {
                     return sources_(axis, a) < sources_(axis, b) || (sources_(axis, a) == sources_(axis, b) && a < b);
                   });
  return middle;
}

Eigen::Vector3d Treecode::expansion(const Node& node, const Eigen::Vector3d& x) const {
  const Eigen::Vector3d r = x - node.centre;
  const double r2 = r.squaredNorm(), inverse_r2 = 1.0 / r2;
  const std::size_t count = power_.size();
  // a[max_coefficients] = 0: the missing neighbours' index (no branch in the recurrence).
  double a[max_coefficients + 1];
  a[max_coefficients] = 0.0;
  a[0] = std::sqrt(inverse_r2);
  for (std::size_t k = 1; k < count; ++k) {
    const std::array<int, 3>& m1 = minus1_[k];
    const std::array<int, 3>& m2 = minus2_[k];
    const double first = r[0] * a[m1[0]] + r[1] * a[m1[1]] + r[2] * a[m1[2]];
    const double second = a[m2[0]] + a[m2[1]] + a[m2[2]];
    a[k] = (recurrence_[k][0] * first - recurrence_[k][1] * second) * inverse_r2;
  }
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  for (int k = 0; k < expanded_; ++k) {
    const std::array<int, 3>& up = plus1_[static_cast<std::size_t>(k)];
    const std::array<int, 3>& p = power_[static_cast<std::size_t>(k)];
    const Eigen::Vector3d grad(-(p[0] + 1.0) * a[up[0]], -(p[1] + 1.0) * a[up[1]], -(p[2] + 1.0) * a[up[2]]);
    v += grad.cross(moments_.col(node.moments + k));
  }
  return v;
}

}  // namespace strand::vortex_filament
