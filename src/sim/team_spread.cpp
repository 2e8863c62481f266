#include "rendezvous/sim/team_spread.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>

namespace rendezvous {
namespace {

constexpr std::size_t kAllPairs = 64;  ///< teams up to this size: every pair
constexpr int kLeafSize = 8;           ///< robots per k-d tree leaf (at most)
constexpr double kMargin = 1e-9;       ///< relative margin of a skipped pair of boxes

/// The distance exactly as the loop over every pair computes it.
double distance(const std::vector<Eigen::VectorXd>& q, int i, int j) { return (q[i] - q[j]).norm(); }

double all_pairs(const std::vector<Eigen::VectorXd>& q) {
  double spread = 0.0;
  for (std::size_t i = 0; i < q.size(); ++i)
    for (std::size_t j = i + 1; j < q.size(); ++j) spread = std::max(spread, (q[i] - q[j]).norm());
  return spread;
}

/// A k-d tree over the robots' positions: node k holds robots idx[begin, end) and
/// their bounding box lo/hi (d numbers each from k * d).
class SpreadTree {
 public:
  SpreadTree(const std::vector<Eigen::VectorXd>& q, int d) : q_(q), d_(d) {
    const int n = static_cast<int>(q.size());
    idx_.resize(n);
    for (int i = 0; i < n; ++i) idx_[i] = i;
    nodes_.reserve(static_cast<std::size_t>(4 * n / kLeafSize + 2));
    build(0, n);
  }

  /// The largest distance, starting from best (a distance of some pair, > 0).
  double search(double best) const {
    std::vector<std::pair<int, int>> stack{{0, 0}};
    while (!stack.empty()) {
      const auto [a, b] = stack.back();
      stack.pop_back();
      const Node& A = nodes_[a];
      const Node& B = nodes_[b];
      if (max_distance2(a, b) * (1.0 + kMargin) < best * best) continue;
      if (a == b) {
        if (A.left < 0) {
          if (A.flat) continue;  // every distance 0 < best
          for (int s = A.begin; s < A.end; ++s)
            for (int t = s + 1; t < A.end; ++t) best = std::max(best, distance(q_, idx_[s], idx_[t]));
          continue;
        }
        stack.push_back({A.left, A.right});
        stack.push_back({A.left, A.left});
        stack.push_back({A.right, A.right});
      } else if (A.left < 0 && B.left < 0) {
        // The robots of a flat leaf have the same coordinates, so their distances to a
        // robot have the same bits: one of them stands for all.
        const int a_end = A.flat ? A.begin + 1 : A.end;
        const int b_end = B.flat ? B.begin + 1 : B.end;
        for (int s = A.begin; s < a_end; ++s)
          for (int t = B.begin; t < b_end; ++t) best = std::max(best, distance(q_, idx_[s], idx_[t]));
      } else if (B.left < 0 || (A.left >= 0 && A.end - A.begin >= B.end - B.begin)) {
        stack.push_back({A.left, b});
        stack.push_back({A.right, b});
      } else {
        stack.push_back({a, B.left});
        stack.push_back({a, B.right});
      }
    }
    return best;
  }

 private:
  struct Node {
    int begin = 0, end = 0;
    int left = -1, right = -1;  ///< children; -1 for a leaf
    bool flat = false;          ///< every robot of the node at the same coordinates
  };

  double coord(int i, int c) const { return q_[i][c]; }

  /// Squared largest distance between a point of box a and a point of box b.
  double max_distance2(int a, int b) const {
    const double* la = &lo_[static_cast<std::size_t>(a) * d_];
    const double* ha = &hi_[static_cast<std::size_t>(a) * d_];
    const double* lb = &lo_[static_cast<std::size_t>(b) * d_];
    const double* hb = &hi_[static_cast<std::size_t>(b) * d_];
    double s = 0.0;
    for (int c = 0; c < d_; ++c) {
      const double e = std::max(hb[c] - la[c], ha[c] - lb[c]);
      s += e * e;
    }
    return s;
  }

  int build(int begin, int end) {
    const int k = static_cast<int>(nodes_.size());
    nodes_.push_back(Node{begin, end});
    lo_.resize(lo_.size() + d_, std::numeric_limits<double>::infinity());
    hi_.resize(hi_.size() + d_, -std::numeric_limits<double>::infinity());
    double* lo = &lo_[static_cast<std::size_t>(k) * d_];
    double* hi = &hi_[static_cast<std::size_t>(k) * d_];
    for (int s = begin; s < end; ++s)
      for (int c = 0; c < d_; ++c) {
        lo[c] = std::min(lo[c], coord(idx_[s], c));
        hi[c] = std::max(hi[c], coord(idx_[s], c));
      }
    int wide = 0;
    for (int c = 1; c < d_; ++c)
      if (hi[c] - lo[c] > hi[wide] - lo[wide]) wide = c;
    if (hi[wide] - lo[wide] == 0.0) {
      nodes_[k].flat = true;
      return k;
    }
    if (end - begin <= kLeafSize) return k;
    const int mid = begin + (end - begin) / 2;
    std::nth_element(idx_.begin() + begin, idx_.begin() + mid, idx_.begin() + end,
                     [&](int i, int j) { return coord(i, wide) < coord(j, wide); });
    const int left = build(begin, mid);
    const int right = build(mid, end);
    nodes_[k].left = left;
    nodes_[k].right = right;
    return k;
  }

  const std::vector<Eigen::VectorXd>& q_;
  int d_;
  std::vector<int> idx_;
  std::vector<Node> nodes_;
  std::vector<double> lo_, hi_;
};

}  // namespace

double team_spread(const std::vector<Eigen::VectorXd>& q) {
  const std::size_t n = q.size();
  if (n <= kAllPairs) return all_pairs(q);
  const Eigen::Index d = q[0].size();
  double scale = 0.0;  // the largest |coordinate|
  bool flat = true;    // every position equal to q[0]
  for (const Eigen::VectorXd& p : q) {
    if (p.size() != d || !p.allFinite()) return all_pairs(q);
    scale = std::max(scale, p.cwiseAbs().maxCoeff());
    flat = flat && (p.array() == q[0].array()).all();
  }
  if (d == 0 || flat) return 0.0;  // every difference is +-0, every distance +0
  if (scale > 1e100) return all_pairs(q);
  // A lower bound: the farthest robot b from the one with the smallest first
  // coordinate, then the farthest from b.
  int a = 0;
  for (int i = 1; i < static_cast<int>(n); ++i)
    if (q[i][0] < q[a][0]) a = i;
  double best = 0.0;
  for (int sweep = 0; sweep < 2; ++sweep) {
    int far = a;
    double far_d = -1.0;
    for (int i = 0; i < static_cast<int>(n); ++i)
      if (const double e = distance(q, a, i); e > far_d) {
        far_d = e;
        far = i;
      }
    best = std::max(best, far_d);
    a = far;
  }
  if (best < 1e-100) return all_pairs(q);  // squares of differences could underflow
  return SpreadTree(q, static_cast<int>(d)).search(best);
}

}  // namespace rendezvous
