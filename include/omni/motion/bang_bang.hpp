#pragma once
// Time-optimal trajectories to rest at a goal under a speed and an acceleration limit: per axis a
// bang-bang profile of at most three phases of constant acceleration (accelerate, cruise, brake)
// from any start velocity, and two axes synchronised to arrive together by sharing the limits
// between them (the split the RoboCup SSL team TIGERs Mannheim's Sumatra searches in its
// BangBangTrajectory2D). Portable under the firmware's rules (C++11, no heap, no exceptions, no
// standard library: <math.h> and <stdint.h>), so that the same code plans on the bench, in the
// simulated robot and in the firmware on the Arduino.

#include <math.h>
#include <stdint.h>

// The part depends on nothing (DESIGN: motion), not even the firmware's helpers: its own two.
#ifndef OMNI_NODISCARD
#if defined(__cplusplus) && __cplusplus >= 201703L
#define OMNI_NODISCARD [[nodiscard]]
#else
#define OMNI_NODISCARD
#endif
#endif

namespace omni {
namespace motion {

// <math.h> without the C++ library has only the double functions by these names: the float ones
// by their own, so that the AVR's float build stays in float.
inline float sqrt_of(float x) { return sqrtf(x); }
inline double sqrt_of(double x) { return sqrt(x); }
inline float cos_of(float x) { return cosf(x); }
inline double cos_of(double x) { return cos(x); }
inline float sin_of(float x) { return sinf(x); }
inline double sin_of(double x) { return sin(x); }
inline float abs_of(float x) { return fabsf(x); }
inline double abs_of(double x) { return fabs(x); }

/// True when x is neither NaN nor infinite.
template <typename Scalar>
inline bool finite(Scalar x) {
  const Scalar d = x - x;
  return d == d;
}

/// One phase of constant acceleration, ending at t_end (from the trajectory's start), s.
template <typename Scalar>
struct Phase {
  Scalar t_end;
  Scalar accel;
};

/// Integrates n phases of constant acceleration from (s0, v0) up to time t (clamped to the last
/// phase's end): position s and velocity v, exactly, phase by phase.
template <typename Scalar>
inline void integrate_phases(const Phase<Scalar>* phases, int n, Scalar s0, Scalar v0, Scalar t,
                             Scalar& s, Scalar& v) {
  s = s0;
  v = v0;
  Scalar start = Scalar(0);
  for (int i = 0; i < n && t > start; ++i) {
    const Scalar end = phases[i].t_end;
    const Scalar span = (t < end ? t : end) - start;
    if (span > Scalar(0)) {  // a phase may round to no length
      const Scalar a = phases[i].accel;
      s += v * span + Scalar(0.5) * a * span * span;
      v += a * span;
    }
    start = end;
  }
}

/// Up to three phases of constant acceleration, end to end from time 0: what a BangBang1D or a
/// SpeedProfile plans.
template <typename Scalar>
struct Phases {
  Phase<Scalar> phase[3];
  int count;

  Phases() : count(0) {}
  void add(Scalar t_end, Scalar accel) {
    phase[count].t_end = t_end;
    phase[count].accel = accel;
    ++count;
  }
  /// When the last phase ends, s (0 without phases).
  OMNI_NODISCARD Scalar duration() const { return count == 0 ? Scalar(0) : phase[count - 1].t_end; }
  /// Position and velocity at time t from (s0, v0): integrate_phases.
  void state_at(Scalar s0, Scalar v0, Scalar t, Scalar& s, Scalar& v) const {
    integrate_phases(phase, count, s0, v0, t, s, v);
  }
};

/// A 1-D trajectory from (s0, v0) to rest at s1 in minimum time under |v| <= v_max (after any
/// start speed above it has been braked down to it) and |a| <= a_max.
///
/// The profile, in the direction d the axis must move last (d = sign(s1 - s0), or its opposite when
/// the start velocity cannot be stopped short of the goal: then it overshoots and comes back):
/// with u0 = d v0 and D = d (s1 - s0) >= u0 |u0| / (2 a) the peak speed is
///   v_p = min(v_max, sqrt(a D + u0^2 / 2)),
/// phase 1 takes u0 to v_p at +a (or -a from a start above v_max), the cruise covers
///   D - (v_p^2 - u0^2) / (2 a1) - v_p^2 / (2 a) at v_p, and phase 3 brakes at -a to rest at s1.
template <typename Scalar>
class BangBang1D {
 public:
  /// An empty trajectory at rest at 0 (valid() false until planned).
  BangBang1D() : s0_(0), v0_(0), valid_(false) {}

  /// Plans from (s0, v0) to rest at s1. Returns an invalid trajectory (valid() false, at rest at
  /// s0) when a limit is not finite and positive or a state is not finite.
  static BangBang1D plan(Scalar s0, Scalar v0, Scalar s1, Scalar v_max, Scalar a_max) {
    BangBang1D out;
    out.s0_ = s0;
    out.v0_ = v0;
    if (!(v_max > Scalar(0)) || !(a_max > Scalar(0)) || !finite(v_max) ||
        !finite(a_max) || !finite(s0) || !finite(v0) ||
        !finite(s1)) {
      out.v0_ = Scalar(0);
      return out;
    }
    out.valid_ = true;
    const Scalar delta = s1 - s0;
    Scalar d = delta > Scalar(0) ? Scalar(1) : (delta < Scalar(0) ? Scalar(-1) : Scalar(0));
    if (d == Scalar(0)) {
      d = v0 >= Scalar(0) ? Scalar(-1) : Scalar(1);  // at the goal: come back against the motion
      if (v0 == Scalar(0)) {
        return out;  // already there, at rest
      }
    }
    Scalar u0 = d * v0;
    Scalar dist = d * delta;
    if (u0 > Scalar(0) && dist < u0 * u0 / (Scalar(2) * a_max)) {
      d = -d;  // it cannot stop short of the goal: overshoot and come back
      u0 = -u0;
      dist = -dist;
    }
    const Scalar a = a_max;
    Scalar v_peak = sqrt_of(a * dist + u0 * u0 / Scalar(2));
    if (v_peak > v_max) {
      v_peak = v_max;
    }
    if (u0 > v_peak) {
      v_peak = u0 > v_max ? v_max : u0;  // a start above the limit is braked down to it
    }
    const Scalar a1 = u0 <= v_peak ? a : -a;
    const Scalar t1 = (v_peak - u0) / a1;
    const Scalar d1 = (v_peak * v_peak - u0 * u0) / (Scalar(2) * a1);
    const Scalar d3 = v_peak * v_peak / (Scalar(2) * a);
    Scalar cruise = dist - d1 - d3;
    if (cruise < Scalar(0)) {
      cruise = Scalar(0);  // rounding at the triangular apex
    }
    const Scalar t2 = v_peak > Scalar(0) ? cruise / v_peak : Scalar(0);
    const Scalar t3 = v_peak / a;
    Scalar at = Scalar(0);
    if (t1 > Scalar(0)) {
      at += t1;
      out.phases_.add(at, d * a1);
    }
    if (t2 > Scalar(0)) {
      at += t2;
      out.phases_.add(at, Scalar(0));
    }
    if (t3 > Scalar(0)) {
      at += t3;
      out.phases_.add(at, -d * a);
    }
    return out;
  }

  OMNI_NODISCARD bool valid() const { return valid_; }
  /// Time to reach the goal, s.
  OMNI_NODISCARD Scalar duration() const { return phases_.duration(); }
  OMNI_NODISCARD int phase_count() const { return phases_.count; }
  OMNI_NODISCARD const Phase<Scalar>& phase(int i) const { return phases_.phase[i]; }

  /// Position at time t (clamped to [0, duration()]).
  OMNI_NODISCARD Scalar position(Scalar t) const {
    Scalar s;
    Scalar v;
    state_at(t, s, v);
    return s;
  }
  /// Velocity at time t; 0 after the end.
  OMNI_NODISCARD Scalar velocity(Scalar t) const {
    Scalar s;
    Scalar v;
    state_at(t, s, v);
    return v;
  }
  /// Acceleration at time t (the phase's); 0 after the end.
  OMNI_NODISCARD Scalar acceleration(Scalar t) const {
    for (int i = 0; i < phases_.count; ++i) {
      if (t < phases_.phase[i].t_end) {
        return phases_.phase[i].accel;
      }
    }
    return Scalar(0);
  }

  /// Position and velocity at time t, exactly integrated phase by phase.
  void state_at(Scalar t, Scalar& s, Scalar& v) const {
    phases_.state_at(s0_, v0_, t, s, v);
    if (phases_.count > 0 && t >= phases_.duration()) {
      v = Scalar(0);  // at rest: what the last phase's rounding left is no motion
    }
  }

 private:
  Scalar s0_;
  Scalar v0_;
  Phases<Scalar> phases_;
  bool valid_;
};

/// A 2-D trajectory from (p0, v0) to rest at p1 in which both axes arrive together: axis x gets the
/// limits times cos(alpha), axis y times sin(alpha), so that the speed and the acceleration stay
/// within the limits as vectors (the speed once each axis is within its share: a start velocity
/// above an axis's share is braked down to it), and alpha is searched (bisection on Tx(alpha) - Ty(alpha), which
/// grows with alpha) for equal durations. Where they cannot be equal (an axis that needs no motion
/// still takes time to stop its start velocity), the split that gives the least time is taken.
template <typename Scalar>
class BangBang2D {
 public:
  /// Bisection steps for the split: 2^-24 of a quarter turn.
  static const int kSplitIterations = 24;

  BangBang2D() : alpha_(0) {}

  static BangBang2D plan(Scalar x0, Scalar y0, Scalar vx0, Scalar vy0, Scalar x1, Scalar y1,
                         Scalar v_max, Scalar a_max) {
    BangBang2D out;
    Scalar lo = Scalar(0);
    Scalar hi = Scalar(1.5707963267948966);  // pi / 2
    Scalar alpha = Scalar(0.7853981633974483);
    for (int i = 0; i < kSplitIterations; ++i) {
      alpha = Scalar(0.5) * (lo + hi);
      out.split(alpha, x0, y0, vx0, vy0, x1, y1, v_max, a_max);
      if (out.x_.duration() > out.y_.duration()) {
        hi = alpha;  // x needs more of the limits: give it a smaller angle
      } else {
        lo = alpha;
      }
    }
    out.split(Scalar(0.5) * (lo + hi), x0, y0, vx0, vy0, x1, y1, v_max, a_max);
    return out;
  }

  OMNI_NODISCARD bool valid() const { return x_.valid() && y_.valid(); }
  OMNI_NODISCARD Scalar duration() const {
    return x_.duration() > y_.duration() ? x_.duration() : y_.duration();
  }
  OMNI_NODISCARD const BangBang1D<Scalar>& x() const { return x_; }
  OMNI_NODISCARD const BangBang1D<Scalar>& y() const { return y_; }
  /// The split of the limits, rad: x gets cos(alpha) of them, y sin(alpha).
  OMNI_NODISCARD Scalar alpha() const { return alpha_; }

 private:
  void split(Scalar alpha, Scalar x0, Scalar y0, Scalar vx0, Scalar vy0, Scalar x1, Scalar y1,
             Scalar v_max, Scalar a_max) {
    alpha_ = alpha;
    const Scalar c = cos_of(alpha);
    const Scalar s = sin_of(alpha);
    x_ = BangBang1D<Scalar>::plan(x0, vx0, x1, v_max * c, a_max * c);
    y_ = BangBang1D<Scalar>::plan(y0, vy0, y1, v_max * s, a_max * s);
  }

  BangBang1D<Scalar> x_;
  BangBang1D<Scalar> y_;
  Scalar alpha_;
};

}  // namespace motion
}  // namespace omni
