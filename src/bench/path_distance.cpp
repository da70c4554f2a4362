#include "omni/bench/path_distance.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace omni::bench {
namespace {

constexpr std::size_t kLeafSegments = 8;
// Coordinates beyond this take the plain loop: the segment expression could overflow there, and
// the bound below is only shown for finite intermediate values.
constexpr double kLargestCoordinate = 1e100;
// A box is skipped only when its distance passes the best by this share of the coordinates' scale:
// far above the few units in the last place by which the computed distances can differ from the
// exact ones, so a skipped segment can never hold a computed distance below the best.
constexpr double kSlack = 1e-9;

// Distance from (x, y) to the segment from a to b: the one expression both searches use.
double to_segment(double x, double y, const PathPoint& a, const PathPoint& b) {
  const double ax = a[0];
  const double ay = a[1];
  const double dx = b[0] - ax;
  const double dy = b[1] - ay;
  const double len_sq = dx * dx + dy * dy;
  const double f = len_sq > 0.0 ? std::clamp(((x - ax) * dx + (y - ay) * dy) / len_sq, 0.0, 1.0) : 0.0;
  return std::hypot(x - (ax + f * dx), y - (ay + f * dy));
}

}  // namespace

double distance_to_polyline(double x, double y, const std::vector<PathPoint>& points, std::size_t first,
                            std::size_t last) {
  double best = std::hypot(x - points[first][0], y - points[first][1]);
  for (std::size_t k = first + 1; k <= last; ++k) {
    best = std::min(best, to_segment(x, y, points[k - 1], points[k]));
  }
  return best;
}

double distance_to_polyline(double x, double y, const std::vector<PathPoint>& points) {
  return distance_to_polyline(x, y, points, 0, points.size() - 1);
}

PolylineDistance::PolylineDistance(const std::vector<PathPoint>& points) : points_(points) {
  for (const PathPoint& p : points) {
    finite_ = finite_ && std::abs(p[0]) < kLargestCoordinate && std::abs(p[1]) < kLargestCoordinate;
  }
  if (finite_ && points.size() > 1) {
    nodes_.reserve(2 * (points.size() / kLeafSegments + 1));
    (void)build(0, points.size() - 1);
  }
}

int PolylineDistance::build(std::size_t first, std::size_t last) {
  const int index = static_cast<int>(nodes_.size());
  Node node{points_[first][0], points_[first][1], points_[first][0], points_[first][1], first, last};
  for (std::size_t k = first; k <= last; ++k) {  // the segments' end points: k, ..., last
    node.lo_x = std::min(node.lo_x, points_[k][0]);
    node.lo_y = std::min(node.lo_y, points_[k][1]);
    node.hi_x = std::max(node.hi_x, points_[k][0]);
    node.hi_y = std::max(node.hi_y, points_[k][1]);
  }
  nodes_.push_back(node);
  if (last - first > kLeafSegments) {
    const std::size_t middle = first + (last - first) / 2;
    const int left = build(first, middle);
    const int right = build(middle, last);
    nodes_[static_cast<std::size_t>(index)].left = left;
    nodes_[static_cast<std::size_t>(index)].right = right;
  }
  return index;
}

double PolylineDistance::operator()(double x, double y, std::size_t near) const {
  return (*this)(x, y, near, 0, points_.size() - 1);
}

double PolylineDistance::operator()(double x, double y, std::size_t near, std::size_t first,
                                    std::size_t last) const {
  if (!finite_ || !(std::abs(x) < kLargestCoordinate) || !(std::abs(y) < kLargestCoordinate)) {
    return distance_to_polyline(x, y, points_, first, last);
  }
  double best = std::hypot(x - points_[first][0], y - points_[first][1]);
  if (first == last) {
    return best;
  }
  // Segments first .. last - 1 (segment k joins points k and k + 1).
  near = std::clamp(near, first, last - 1);
  for (std::size_t k = near > first ? near - 1 : first; k <= near; ++k) {
    best = std::min(best, to_segment(x, y, points_[k], points_[k + 1]));
  }
  // The scale of the numbers involved: the bound's slack grows with it.
  const Node& root = nodes_.front();
  const double scale = std::max({1.0, std::abs(x), std::abs(y), std::abs(root.lo_x), std::abs(root.lo_y),
                                 std::abs(root.hi_x), std::abs(root.hi_y)});
  const auto bound = [&](const Node& n) {
    return std::hypot(std::max({n.lo_x - x, 0.0, x - n.hi_x}), std::max({n.lo_y - y, 0.0, y - n.hi_y}));
  };
  // Depth-first; the tree is balanced, so its depth is about log2(N / 8) + 1 and a fixed stack holds it.
  std::array<int, 2 * 64> stack{};
  std::size_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[static_cast<std::size_t>(stack[--top])];
    if (n.last <= first || n.first >= last || bound(n) > best + kSlack * (scale + best)) {
      continue;  // outside the window, or certainly farther than the best
    }
    if (n.left < 0) {
      for (std::size_t k = std::max(n.first, first); k < std::min(n.last, last); ++k) {
        best = std::min(best, to_segment(x, y, points_[k], points_[k + 1]));
      }
      continue;
    }
    const Node& l = nodes_[static_cast<std::size_t>(n.left)];
    const Node& r = nodes_[static_cast<std::size_t>(n.right)];
    const bool left_nearer = bound(l) <= bound(r);  // the nearer is searched first
    stack[top++] = left_nearer ? n.right : n.left;
    stack[top++] = left_nearer ? n.left : n.right;
  }
  return best;
}

}  // namespace omni::bench
