#pragma once
// References that are not a single move to rest: a list of waypoints passed through at a corner
// speed, closed curves (circle, figure-eight) run at a speed for a number of laps, and a moving
// target met where it will be. Each gives a position and a velocity at any time from its start, for
// the tracker (pose_trajectory.hpp) to follow. Portable under the firmware's rules (C++11, no heap,
// no exceptions, no standard library), as bang_bang.hpp.

#include "bang_bang.hpp"

namespace omni {
namespace motion {

/// Motion along a line from speed v0 to speed v1 over a distance D >= 0 in minimum time under
/// |v| <= v_max and |a| <= a_max: accelerate, cruise, brake, with the peak speed
///   v_p = min(v_max, sqrt(a D + (v0^2 + v1^2) / 2)).
/// The ends must be reachable (|v1^2 - v0^2| <= 2 a D, v0 and v1 in [0, v_max]): WaypointPath's
/// passes make them so; an end that is not is met as nearly as the distance allows.
template <typename Scalar>
class SpeedProfile {
 public:
  SpeedProfile() : v0_(0) {}

  static SpeedProfile plan(Scalar distance, Scalar v0, Scalar v1, Scalar v_max, Scalar a_max) {
    SpeedProfile out;
    out.v0_ = v0;
    const Scalar a = a_max;
    Scalar v_peak = sqrt_of(a * distance + Scalar(0.5) * (v0 * v0 + v1 * v1));
    if (v_peak > v_max) {
      v_peak = v_max;
    }
    if (v_peak < v0) {
      v_peak = v0;
    }
    if (v_peak < v1) {
      v_peak = v1;
    }
    const Scalar t1 = (v_peak - v0) / a;
    const Scalar t3 = (v_peak - v1) / a;
    Scalar cruise = distance - (v_peak * v_peak - v0 * v0) / (Scalar(2) * a) -
                    (v_peak * v_peak - v1 * v1) / (Scalar(2) * a);
    if (cruise < Scalar(0)) {
      cruise = Scalar(0);
    }
    const Scalar t2 = v_peak > Scalar(0) ? cruise / v_peak : Scalar(0);
    Scalar at = Scalar(0);
    if (t1 > Scalar(0)) {
      at += t1;
      out.phases_.add(at, a);
    }
    if (t2 > Scalar(0)) {
      at += t2;
      out.phases_.add(at, Scalar(0));
    }
    if (t3 > Scalar(0)) {
      at += t3;
      out.phases_.add(at, -a);
    }
    return out;
  }

  OMNI_NODISCARD Scalar duration() const { return phases_.duration(); }
  /// Distance covered and speed at time t (clamped to [0, duration()]).
  void state_at(Scalar t, Scalar& s, Scalar& v) const { phases_.state_at(Scalar(0), v0_, t, s, v); }

 private:
  Scalar v0_;
  Phases<Scalar> phases_;
};

/// A polyline from a start point through up to Capacity waypoints, run from rest to rest under
/// |v| <= speed and |a| <= a_max, passing each inner waypoint at corner_speed (or less where a leg
/// is too short to reach it: a forward pass caps each corner at what the leg before allows from the
/// corner before, sqrt(v_prev^2 + 2 a D), and a backward pass at what the leg after can brake
/// from). The velocity turns at a corner at once: a corner speed well below the speed keeps that
/// step small for the tracker.
template <typename Scalar, int Capacity>
class WaypointPath {
 public:
  WaypointPath() : legs_(0), valid_(false) {}

  /// xy holds count points (x, y), m; invalid (valid() false) for no point, more than Capacity,
  /// or limits that are not finite and positive.
  static WaypointPath plan(Scalar x0, Scalar y0, const Scalar (*xy)[2], int count, Scalar speed,
                           Scalar corner_speed, Scalar a_max) {
    WaypointPath out;
    out.build(x0, y0, xy, count, speed, corner_speed, a_max);
    return out;
  }

  /// plan() in place: no copy of the path on the stack (the firmware's RAM).
  void build(Scalar x0, Scalar y0, const Scalar (*xy)[2], int count, Scalar speed,
             Scalar corner_speed, Scalar a_max) {
    WaypointPath& out = *this;
    out.legs_ = 0;
    out.valid_ = false;
    if (count < 1 || count > Capacity || !(speed > Scalar(0)) || !(a_max > Scalar(0)) ||
        !finite(speed) || !finite(a_max) || !(corner_speed >= Scalar(0))) {
      return;
    }
    out.valid_ = true;
    out.legs_ = count;
    out.points_[0][0] = x0;
    out.points_[0][1] = y0;
    for (int i = 0; i < count; ++i) {
      out.points_[i + 1][0] = xy[i][0];
      out.points_[i + 1][1] = xy[i][1];
    }
    // Speeds at the points: 0 at both ends, the corner speed between, then what the legs allow.
    Scalar v[static_cast<unsigned>(Capacity) + 1u];
    Scalar length[static_cast<unsigned>(Capacity)];
    for (int i = 0; i < count; ++i) {
      const Scalar dx = out.points_[i + 1][0] - out.points_[i][0];
      const Scalar dy = out.points_[i + 1][1] - out.points_[i][1];
      length[i] = sqrt_of(dx * dx + dy * dy);
      out.unit_[i][0] = length[i] > Scalar(0) ? dx / length[i] : Scalar(0);
      out.unit_[i][1] = length[i] > Scalar(0) ? dy / length[i] : Scalar(0);
    }
    const Scalar corner = corner_speed < speed ? corner_speed : speed;
    for (int i = 0; i <= count; ++i) {
      v[i] = (i == 0 || i == count) ? Scalar(0) : corner;
    }
    for (int i = 1; i <= count; ++i) {
      const Scalar reach = sqrt_of(v[i - 1] * v[i - 1] + Scalar(2) * a_max * length[i - 1]);
      v[i] = v[i] < reach ? v[i] : reach;
    }
    for (int i = count - 1; i >= 0; --i) {
      const Scalar reach = sqrt_of(v[i + 1] * v[i + 1] + Scalar(2) * a_max * length[i]);
      v[i] = v[i] < reach ? v[i] : reach;
    }
    Scalar at = Scalar(0);
    for (int i = 0; i < count; ++i) {
      out.profile_[i] = SpeedProfile<Scalar>::plan(length[i], v[i], v[i + 1], speed, a_max);
      out.start_[i] = at;
      at += out.profile_[i].duration();
    }
    out.duration_ = at;
  }

  OMNI_NODISCARD bool valid() const { return valid_; }
  OMNI_NODISCARD Scalar duration() const { return valid_ ? duration_ : Scalar(0); }
  OMNI_NODISCARD int leg_count() const { return legs_; }
  /// Point i: 0 the start, 1..leg_count() the waypoints.
  OMNI_NODISCARD Scalar point_x(int i) const { return points_[i][0]; }
  OMNI_NODISCARD Scalar point_y(int i) const { return points_[i][1]; }

  /// Position (m) and velocity (m/s) at time t; at the start before 0, at rest on the last
  /// waypoint after duration().
  void state_at(Scalar t, Scalar& x, Scalar& y, Scalar& vx, Scalar& vy) const {
    if (!valid_) {
      x = y = vx = vy = Scalar(0);
      return;
    }
    int leg = 0;
    while (leg + 1 < legs_ && t >= start_[leg + 1]) {
      ++leg;
    }
    Scalar s;
    Scalar v;
    profile_[leg].state_at(t - start_[leg], s, v);
    if (t >= duration_) {
      v = Scalar(0);
    }
    x = points_[leg][0] + unit_[leg][0] * s;
    y = points_[leg][1] + unit_[leg][1] * s;
    vx = unit_[leg][0] * v;
    vy = unit_[leg][1] * v;
  }

 private:
  Scalar points_[static_cast<unsigned>(Capacity) + 1u][2];
  Scalar unit_[static_cast<unsigned>(Capacity)][2];
  SpeedProfile<Scalar> profile_[static_cast<unsigned>(Capacity)];
  Scalar start_[static_cast<unsigned>(Capacity)];
  Scalar duration_;
  int legs_;
  bool valid_;
};

/// The shape of a closed curve, in the frame of its start: the start at the origin, x along the
/// heading the robot had there.
enum CurveShape {
  kCircle,     ///< p(phi) = r (sin phi, 1 - cos phi): counterclockwise, centre r to the left
  kFigureEight ///< p(phi) = a (sin phi, sin(2 phi) / 2), a = size / 2: size long, size / 2 wide;
               ///< the right lobe first (up, then down), the left after, crossing at the start
};

/// A closed curve run from rest to rest for a number of laps at a speed: the arc length along it a
/// BangBang1D from 0 to laps x perimeter under (speed, a_max), and the curve's parameter found from
/// the arc length through a table of Intervals steps per lap (Simpson's rule on |p'(phi)|; a cubic
/// Hermite between its rows). The velocity is the unit tangent times the profile's speed;
/// the acceleration across the path (v^2 / curvature radius) is not limited.
template <typename Scalar, int Intervals = 256>
class ClosedCurve {
 public:
  ClosedCurve() : shape_(kCircle), size_(0), laps_(0), x0_(0), y0_(0), c_(1), s_(0), valid_(false) {
    for (int k = 0; k <= Intervals; ++k) {
      table_[k] = Scalar(0);
      slope_[k] = Scalar(0);
    }
  }

  /// size: the circle's radius or the figure-eight's length, m; laps > 0.
  static ClosedCurve plan(CurveShape shape, Scalar size, Scalar laps, Scalar speed, Scalar a_max,
                          Scalar x0, Scalar y0, Scalar heading0) {
    ClosedCurve out;
    out.build(shape, size, laps, speed, a_max, x0, y0, heading0);
    return out;
  }

  /// plan() in place: no copy of the tables on the stack (the firmware's RAM).
  void build(CurveShape shape, Scalar size, Scalar laps, Scalar speed, Scalar a_max, Scalar x0,
             Scalar y0, Scalar heading0) {
    ClosedCurve& out = *this;
    for (int k = 0; k <= Intervals; ++k) {
      table_[k] = Scalar(0);
      slope_[k] = Scalar(0);
    }
    out.profile_ = BangBang1D<Scalar>();
    out.valid_ = false;
    out.shape_ = shape;
    out.size_ = size;
    out.laps_ = laps;
    out.x0_ = x0;
    out.y0_ = y0;
    out.c_ = cos_of(heading0);
    out.s_ = sin_of(heading0);
    if (!(size > Scalar(0)) || !(laps > Scalar(0)) || !finite(size) || !finite(laps)) {
      return;
    }
    const Scalar two_pi = Scalar(6.28318530717958647692);
    const Scalar h = two_pi / Scalar(Intervals);
    out.table_[0] = Scalar(0);
    if (out.shape_ == kCircle) {
      // |p'(phi)| = r: the arc length r phi.
      for (int k = 0; k <= Intervals; ++k) {
        out.table_[k] = out.size_ * h * Scalar(k);
        out.slope_[k] = Scalar(1) / out.size_;
      }
    } else {
      build_figure_eight_table(h);
    }
    out.profile_ = BangBang1D<Scalar>::plan(Scalar(0), Scalar(0), laps * out.perimeter(), speed, a_max);
    out.valid_ = out.profile_.valid();
  }

  OMNI_NODISCARD bool valid() const { return valid_; }
  OMNI_NODISCARD Scalar duration() const { return profile_.duration(); }
  /// One lap's length, m.
  OMNI_NODISCARD Scalar perimeter() const { return table_[Intervals]; }

  /// Position (m) and velocity (m/s), world frame, at time t from the start.
  void state_at(Scalar t, Scalar& x, Scalar& y, Scalar& vx, Scalar& vy) const {
    Scalar arc;
    Scalar speed;
    profile_.state_at(t, arc, speed);
    point_at_arc(arc, x, y, vx, vy);
    vx *= speed;
    vy *= speed;
  }

  /// The point at arc length arc from the start (world frame, m) and the unit tangent there.
  void point_at_arc(Scalar arc, Scalar& x, Scalar& y, Scalar& tx, Scalar& ty) const {
    const Scalar phi = parameter_at(arc);
    Scalar px;
    Scalar py;
    Scalar dx;
    Scalar dy;
    local(phi, px, py, dx, dy);
    const Scalar n = sqrt_of(dx * dx + dy * dy);
    x = x0_ + c_ * px - s_ * py;
    y = y0_ + s_ * px + c_ * py;
    tx = n > Scalar(0) ? (c_ * dx - s_ * dy) / n : Scalar(0);
    ty = n > Scalar(0) ? (s_ * dx + c_ * dy) / n : Scalar(0);
  }

 private:
  // The figure-eight's table: |p'(phi)| = a sqrt(cos^2 phi + cos^2 2 phi) is even about pi / 2
  // and of period pi, so Simpson's rule runs over the first quarter only and the rest is its mirror
  // (s(pi - phi) = 2 L - s(phi), s(phi + pi) = 2 L + s(phi), L the quarter's length). The cosines at
  // the half steps d = h / 2 come from turning (cos, sin) by d, taken exactly every 16th: a
  // rotation's error grows by a rounding a step (the two-term recurrence cos((j + 1) d) =
  // 2 cos d cos(j d) - cos((j - 1) d) multiplies an error by about 1 / sin d at each exact restart,
  // and overflowed). Soft float on the Mega: two sines and two cosines for each of 768 points held
  // its loop up 343 ms.
  void build_figure_eight_table(Scalar h) {
    static_assert(Intervals % 4 == 0, "the figure-eight's table mirrors its quarters");
    const int quarter = Intervals / 4;
    const Scalar d = Scalar(0.5) * h;
    const Scalar cos_d = cos_of(d);
    const Scalar sin_d = sin_of(d);
    Scalar c = Scalar(1);
    Scalar s = Scalar(0);
    int j_now = 0;
    const auto norm_at = [&](int j) -> Scalar {
      while (j_now < j) {
        ++j_now;
        if (j_now % 16 == 0) {
          c = cos_of(d * Scalar(j_now));
          s = sin_of(d * Scalar(j_now));
        } else {
          const Scalar c_next = c * cos_d - s * sin_d;
          s = s * cos_d + c * sin_d;
          c = c_next;
        }
      }
      const Scalar c2 = Scalar(2) * c * c - Scalar(1);
      return Scalar(0.5) * size_ * sqrt_of(c * c + c2 * c2);
    };
    table_[0] = Scalar(0);
    Scalar norm_lo = norm_at(0);
    for (int k = 0; k < quarter; ++k) {
      const Scalar norm_mid = norm_at(2 * k + 1);
      const Scalar norm_hi = norm_at(2 * k + 2);
      table_[k + 1] = table_[k] + h / Scalar(6) * (norm_lo + Scalar(4) * norm_mid + norm_hi);
      slope_[k] = Scalar(1) / norm_lo;
      norm_lo = norm_hi;
    }
    slope_[quarter] = Scalar(1) / norm_lo;
    const Scalar half = Scalar(2) * table_[quarter];
    for (int k = quarter + 1; k <= 2 * quarter; ++k) {
      table_[k] = half - table_[2 * quarter - k];
      slope_[k] = slope_[2 * quarter - k];
    }
    for (int k = 2 * quarter + 1; k <= Intervals; ++k) {
      table_[k] = half + table_[k - 2 * quarter];
      slope_[k] = slope_[k - 2 * quarter];
    }
  }

  // The curve in its own frame and its derivative d p / d phi.
  void local(Scalar phi, Scalar& px, Scalar& py, Scalar& dx, Scalar& dy) const {
    if (shape_ == kCircle) {
      px = size_ * sin_of(phi);
      py = size_ * (Scalar(1) - cos_of(phi));
      dx = size_ * cos_of(phi);
      dy = size_ * sin_of(phi);
    } else {
      const Scalar a = Scalar(0.5) * size_;
      px = a * sin_of(phi);
      py = Scalar(0.5) * a * sin_of(Scalar(2) * phi);
      dx = a * cos_of(phi);
      dy = a * cos_of(Scalar(2) * phi);
    }
  }

  // phi of arc length arc: the whole laps, then the table row below, and within it the cubic
  // Hermite through the row's ends with their slopes d phi / d s = 1 / |p'(phi)| (no trigonometry at
  // query time: an error of order (row length)^4).
  Scalar parameter_at(Scalar arc) const {
    const Scalar two_pi = Scalar(6.28318530717958647692);
    const Scalar lap = perimeter();
    if (!(lap > Scalar(0))) {
      return Scalar(0);
    }
    Scalar whole = Scalar(0);
    while (arc >= lap) {
      arc -= lap;
      whole += two_pi;
    }
    if (arc < Scalar(0)) {
      arc = Scalar(0);
    }
    int lo = 0;
    int hi = Intervals;
    while (hi - lo > 1) {
      const int mid = (lo + hi) / 2;
      if (table_[mid] <= arc) {
        lo = mid;
      } else {
        hi = mid;
      }
    }
    const Scalar h = two_pi / Scalar(Intervals);
    const Scalar row = table_[hi] - table_[lo];
    const Scalar f = row > Scalar(0) ? (arc - table_[lo]) / row : Scalar(0);
    const Scalar f2 = f * f;
    const Scalar f3 = f2 * f;
    const Scalar phi = h * Scalar(lo) * (Scalar(2) * f3 - Scalar(3) * f2 + Scalar(1)) +
                       row * slope_[lo] * (f3 - Scalar(2) * f2 + f) +
                       h * Scalar(hi) * (Scalar(3) * f2 - Scalar(2) * f3) + row * slope_[hi] * (f3 - f2);
    return whole + phi;
  }

  CurveShape shape_;
  Scalar size_;
  Scalar laps_;
  Scalar x0_;
  Scalar y0_;
  Scalar c_;
  Scalar s_;
  Scalar table_[static_cast<unsigned>(Intervals) + 1u];  // arc length at phi = k 2 pi / Intervals
  Scalar slope_[static_cast<unsigned>(Intervals) + 1u];  // d phi / d s there
  BangBang1D<Scalar> profile_;
  bool valid_;
};

/// A target moving at a constant velocity from (x, y) at time 0, or, with bounded, bouncing off the
/// sides of the box [x_min, x_max] x [y_min, y_max] (each coordinate folded back in, so it is
/// reflected at each side it reaches).
template <typename Scalar>
struct MovingTarget {
  Scalar x;
  Scalar y;
  Scalar vx;
  Scalar vy;
  bool bounded;
  Scalar x_min;
  Scalar x_max;
  Scalar y_min;
  Scalar y_max;

  /// Position and velocity at time t, m and m/s.
  void state_at(Scalar t, Scalar& px, Scalar& py, Scalar& pvx, Scalar& pvy) const {
    px = x + vx * t;
    py = y + vy * t;
    pvx = vx;
    pvy = vy;
    if (bounded) {
      fold(px, pvx, x_min, x_max);
      fold(py, pvy, y_min, y_max);
    }
  }

 private:
  // p folded into [lo, hi] as a reflection at each side; v turned with it.
  static void fold(Scalar& p, Scalar& v, Scalar lo, Scalar hi) {
    const Scalar width = hi - lo;
    if (!(width > Scalar(0))) {
      return;
    }
    Scalar u = p - lo;
    const Scalar period = Scalar(2) * width;
    const Scalar turns = u / period;
    Scalar whole = Scalar(static_cast<long>(turns));
    if (whole > turns) {
      whole -= Scalar(1);  // toward minus infinity
    }
    u -= whole * period;
    if (u > width) {
      u = period - u;
      v = -v;
    }
    p = lo + u;
  }
};

/// The earliest time T in (0, horizon] at which a move from (x0, y0) moving at (vx0, vy0) can reach
/// the target's position at T and be at rest there, under (v_max, a_max): the first T whose
/// synchronised 2-D plan (BangBang2D) lasts no longer than T, found on a grid of step seconds and
/// then by bisection (20 steps). Returns -1 when there is none within the horizon.
template <typename Scalar>
inline Scalar intercept_time(Scalar x0, Scalar y0, Scalar vx0, Scalar vy0, const MovingTarget<Scalar>& target,
                             Scalar v_max, Scalar a_max, Scalar horizon, Scalar step) {
  Scalar tx;
  Scalar ty;
  Scalar tvx;
  Scalar tvy;
  Scalar lo = Scalar(0);
  for (Scalar t = step; t <= horizon + Scalar(0.5) * step; t += step) {
    target.state_at(t, tx, ty, tvx, tvy);
    const BangBang2D<Scalar> move = BangBang2D<Scalar>::plan(x0, y0, vx0, vy0, tx, ty, v_max, a_max);
    if (move.valid() && move.duration() <= t) {
      Scalar hi = t;
      for (int i = 0; i < 20; ++i) {
        const Scalar mid = Scalar(0.5) * (lo + hi);
        target.state_at(mid, tx, ty, tvx, tvy);
        const BangBang2D<Scalar> m = BangBang2D<Scalar>::plan(x0, y0, vx0, vy0, tx, ty, v_max, a_max);
        if (m.valid() && m.duration() <= mid) {
          hi = mid;
        } else {
          lo = mid;
        }
      }
      return hi;
    }
    lo = t;
  }
  return Scalar(-1);
}

}  // namespace motion
}  // namespace omni
