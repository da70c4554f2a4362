#pragma once
// The distance from a point to a polyline (a motion segment's reference path, docs/metrics.md
// "Tracking"), for many points against one long polyline: a tree of bounding boxes over runs of
// consecutive segments, searched branch and bound. It returns the same double as the plain loop
// over every segment (`distance_to_polyline`), bit for bit: the boxes only skip segments that are
// certainly farther than the best found, and every segment that is measured is measured by the
// same expression. A segment's tick count N then costs N log N instead of N squared.

#include <array>
#include <cstddef>
#include <vector>

namespace omni::bench {

using PathPoint = std::array<double, 2>;

/// Distance from (x, y) to the polyline through points[first..last] (first <= last < size): the
/// least of the distance to points[first] and to each segment between them. The plain loop;
/// PolylineDistance gives the same. Without first and last: the whole polyline.
[[nodiscard]] double distance_to_polyline(double x, double y, const std::vector<PathPoint>& points,
                                          std::size_t first, std::size_t last);
[[nodiscard]] double distance_to_polyline(double x, double y, const std::vector<PathPoint>& points);

class PolylineDistance {
 public:
  /// Keeps a reference to points (at least one), which must outlive it unchanged.
  explicit PolylineDistance(const std::vector<PathPoint>& points);

  /// distance_to_polyline(x, y, points), bit for bit. `near` is the index of a point that is likely
  /// close (the reference at the same tick): its segments are measured first, which prunes most of
  /// the tree. Any index is correct; only the time depends on it.
  [[nodiscard]] double operator()(double x, double y, std::size_t near) const;

  /// distance_to_polyline(x, y, points, first, last), bit for bit (near as above).
  [[nodiscard]] double operator()(double x, double y, std::size_t near, std::size_t first, std::size_t last) const;

 private:
  struct Node {
    double lo_x, lo_y, hi_x, hi_y;  // the box around the node's segments' end points
    std::size_t first, last;        // segments [first, last): segment k joins points k and k + 1
    int left = -1, right = -1;      // children, -1 for a leaf
  };

  int build(std::size_t first, std::size_t last);

  const std::vector<PathPoint>& points_;
  std::vector<Node> nodes_;
  bool finite_ = true;  // a non-finite point: every query takes the plain loop
};

}  // namespace omni::bench
