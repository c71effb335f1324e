// A Barnes-Hut treecode for the Biot-Savart sum v(x) = sum_j q_j x (x - y_j) / |x - y_j|^3 over
// point sources y_j with vector charges q_j (README.md of this folder, (BS9)). v = curl A with
// A(x) = sum_j q_j / |x - y_j|, so a cluster with centre c is the Taylor expansion of
// 1 / |x - y| about y = c to order p in h = y - c:
//   A(x) ~ sum_{|k| <= p} a_k(x - c) M_k,  M_k = sum_j q_j h_j^k,  a_k = (1 / k!) D_y^k (1 / |x - y|) at y = c,
//   v(x) ~ sum_{|k| <= p} grad a_k x M_k,  d a_k / dx_i = -(k_i + 1) a_{k + e_i},
// with the coefficients by the recurrence of Lindsay & Krasny (2001), R = x - c, n = |k|:
//   n |R|^2 a_k = (2n - 1) sum_i R_i a_{k - e_i} - (n - 1) sum_i a_{k - 2 e_i},  a_0 = 1 / |R|.
// A cluster of radius r (the largest |y_j - c|) is expanded when r < theta |x - c| (the
// expansion's error is O(theta^(p + 1))) and its nearest point is at least `near` from x;
// otherwise its children are visited, a leaf's points summed directly. Every target traverses
// the tree on its own in a fixed order: the same result to the bit for any number of threads.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <vector>

namespace strand::vortex_filament {

class Treecode {
 public:
  static constexpr int max_order = 14;
  static constexpr int max_coefficients = (max_order + 2) * (max_order + 3) * (max_order + 4) / 6;
  // 0 <= order p <= max_order, 0 < theta < 1.
  Treecode(int order, double theta);
  // The tree over these sources (3 x M positions and charges), replacing the previous one.
  void build(const Eigen::Matrix3Xd& sources, const Eigen::Matrix3Xd& charges);
  // v(x) without source `skip` (-1: none). Every source closer than `near` is summed directly and
  // handed to near_pair(source, x - y_source) (any source summed directly may be).
  template <class NearPair>
  Eigen::Vector3d velocity(const Eigen::Vector3d& x, int skip, double near, NearPair&& near_pair) const;
  int order() const { return order_; }

 private:
  struct Node {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    double radius = 0.0;
    int begin = 0, end = 0;  // the sources order_[begin, end)
    int first_child = -1;    // children first_child, first_child + 1; -1: a leaf
    int moments = 0;         // the node's M_k start at moments_.col(moments)
  };
  int split(int begin, int end);
  Eigen::Vector3d expansion(const Node& node, const Eigen::Vector3d& x) const;

  int order_;
  double theta_;
  // Multi-indices k with |k| <= p + 1, ordered by degree; for each, the index of k - e_i, k - 2 e_i and
  // (for |k| <= p) k + e_i, -1 where there is none.
  std::vector<std::array<int, 3>> power_;
  std::vector<int> degree_;
  std::vector<std::array<int, 3>> minus1_, minus2_, plus1_;
  std::vector<std::array<double, 2>> recurrence_;  // (2n - 1) / n and (n - 1) / n, n = |k|
  int expanded_ = 0;                               // the number of k with |k| <= p
  std::vector<Node> nodes_;
  std::vector<int> source_order_;
  Eigen::Matrix3Xd sources_, charges_;  // in tree order
  Eigen::Matrix3Xd moments_;            // per node, expanded_ columns
};

template <class NearPair>
Eigen::Vector3d Treecode::velocity(const Eigen::Vector3d& x, int skip, double near, NearPair&& near_pair) const {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  if (nodes_.empty()) return v;
  // A node's children replace it on the stack: it holds at most the depth + 1 (~ log2(M / 32) + 1).
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[static_cast<std::size_t>(stack[--top])];
    const double distance = (x - node.centre).norm();
    if (node.radius < theta_ * distance && distance - node.radius >= near) {
      v += expansion(node, x);
    } else if (node.first_child >= 0) {
      // The second child first on the stack: the first is visited first.
      stack[top++] = node.first_child + 1;
      stack[top++] = node.first_child;
    } else {
      for (int s = node.begin; s < node.end; ++s) {
        const int source = source_order_[static_cast<std::size_t>(s)];
        if (source == skip) continue;
        const Eigen::Vector3d r = x - sources_.col(s);
        const double r2 = r.squaredNorm();
        v += (1.0 / (r2 * std::sqrt(r2))) * charges_.col(s).cross(r);
        near_pair(source, r);
      }
    }
  }
  return v;
}

}  // namespace strand::vortex_filament
