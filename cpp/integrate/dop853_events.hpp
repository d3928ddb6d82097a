// Event location for the DOP853 backend: the first crossing of a backlash boundary w3 = c_i within
// one accepted step, screened from the step's end values and slopes, then bracketed and refined on
// the step's continuous extension of w3 (grazing double crossings included).
//
// Header-only on purpose: the stepper's AVX2 + FMA copy (dop853_integrator.cpp) is flattened, so
// these functions are compiled into it with fused multiply-adds; out of line they would be compiled
// for the baseline target and locate roots a few ulps elsewhere on AVX2 machines.
#pragma once
#include <algorithm>
#include <cmath>
#include <limits>

namespace gearcore {
namespace dop853_events {

// One accepted step as the event location sees it.
struct StepEnds {
  double told;  // its start time (tau)
  double h;     // its size
  double wa;    // w3 at the start
  double wb;    // w3 at the end
  double va;    // dw3/dtau at the start
  double vb;    // dw3/dtau at the end
};

// The first crossing found in a step: theta = (tau - told) / h in [0, 1] and its direction (+1 w3
// increasing, -1 decreasing); index -1 when there is none.
struct Crossing {
  double theta = 2.0;
  int index = -1;
  int dir = 0;
};

inline int sign(double x) { return (x > 0.0) - (x < 0.0); }

// w3 on the step's continuous extension, Hairer's nested form with th1 = 1 - th:
//   r0 + th (r1 + th1 (r2 + th (r3 + th1 (r4 + th (r5 + th1 (r6 + th r7)))))),
// and its theta-derivative (forward mode through the nesting). rc: r0..r7.
inline void dense_value(const double* rc, double th, double& v, double& dv) {
  const double th1 = 1.0 - th;
  // Innermost first: p = r7; p = r6 + th p; p = r5 + th1 p; ... alternating th1 and th.
  double p = rc[7], dp = 0.0;
  const double mul[7] = {th, th1, th, th1, th, th1, th};
  const double dmul[7] = {1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0};
  for (int j = 6; j >= 0; --j) {
    const double q = rc[j] + mul[j] * p;
    dp = mul[j] * dp + dmul[j] * p;
    p = q;
  }
  v = p;
  dv = dp;
}

// Illinois (modified regula falsi) on [lo, hi] in theta for a sign change of f, to the resolution
// of the time axis at the step; returns the end of the final bracket on hi's side (past the
// crossing, so that a restart there starts on the new branch).
template <class F>
double illinois(const StepEnds& s, F f, double lo, double flo, double hi, double fhi) {
  const double tol = 2.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::fabs(s.told) / std::fabs(s.h));
  int side = 0;
  for (int it = 0; it < 200 && hi - lo > tol; ++it) {
    double m = hi - fhi * (hi - lo) / (fhi - flo);
    if (!(m > lo && m < hi)) m = 0.5 * (lo + hi);
    const double fm = f(m);
    if (fm == 0.0) return m;
    if (sign(fm) == sign(flo)) {
      lo = m;
      flo = fm;
      if (side == -1) fhi *= 0.5;
      side = -1;
    } else {
      hi = m;
      fhi = fm;
      if (side == 1) flo *= 0.5;
      side = 1;
    }
  }
  return hi;
}

// From the end data alone: false when w3 certainly does not cross c in a watched direction (dir:
// +1, -1, or 0 for both) within the step; true when the dense output has to decide.
inline bool may_cross(const StepEnds& s, double c, int dir) {
  const double ga = s.wa - c, gb = s.wb - c;
  // On the boundary at the start (a restart after a switch): the side it leaves towards.
  const int sa = ga != 0.0 ? sign(ga) : sign(s.va);
  const int sb = sign(gb);
  if (sa != 0 && sb != sa) return dir == 0 || dir == -sa;
  if (sa != 0 && sb == sa && ga != 0.0 && sign(s.va) == -sa && sign(s.vb) == sa) {
    // Both ends on one side, moving towards the boundary and then away (grazing): a double
    // crossing (one in each direction) is possible near the turning point. The cubic Hermite
    // interpolant of the end data places the extremum; the dense output decides whenever the
    // boundary is no farther from that extremum than the excursion within the step.
    const double d0 = s.h * s.va, d1 = s.h * s.vb;
    // p(s) = ga + d0 s + A s^2 + B s^3 with p(1) = gb, p'(1) = d1.
    const double A = 3.0 * (gb - ga) - 2.0 * d0 - d1, B = 2.0 * (ga - gb) + d0 + d1;
    // p'(s) = d0 + 2A s + 3B s^2 has one root in (0, 1) (d0 and d1 differ in sign).
    double x;
    if (B == 0.0) x = -d0 / (2.0 * A);
    else {
      const double disc = std::max(0.0, A * A - 3.0 * B * d0);
      const double q = -(A + (A >= 0.0 ? 1.0 : -1.0) * std::sqrt(disc));
      const double r1 = q / (3.0 * B), r2 = q != 0.0 ? d0 / q : -1.0;
      x = (r1 > 0.0 && r1 < 1.0) ? r1 : r2;
    }
    x = std::min(1.0, std::max(0.0, x));
    const double pe = ga + x * (d0 + x * (A + x * B));
    const double excursion = std::max(std::fabs(ga - pe), std::fabs(gb - pe));
    return sign(pe) != sa || std::fabs(pe) <= excursion;
  }
  return false;
}

// The first crossing of w3 - c in a watched direction within [0, 1] on the dense output rc (r0..r7
// of dense_value), or -1; found_dir gets its direction. w3 is monotone between the end points and
// the extremum theta_e (if any) of the dense w3, so each monotone piece is bracketed on its own.
inline double locate(const StepEnds& s, const double* rc, double c, int dir, int& found_dir) {
  double lo_b[2], hi_b[2];
  int nb = 0;
  const double d0 = s.h * s.va, d1 = s.h * s.vb;
  if (sign(d0) * sign(d1) < 0) {
    const auto dw = [rc](double th) {
      double v, dv;
      dense_value(rc, th, v, dv);
      return dv;
    };
    const double te = illinois(s, dw, 0.0, d0, 1.0, d1);
    lo_b[0] = 0.0, hi_b[0] = te;
    lo_b[1] = te, hi_b[1] = 1.0;
    nb = 2;
  } else {
    lo_b[0] = 0.0, hi_b[0] = 1.0;
    nb = 1;
  }
  const auto g = [rc, c](double th) {
    double v, dv;
    dense_value(rc, th, v, dv);
    return v - c;
  };
  for (int b = 0; b < nb; ++b) {
    const double a = lo_b[b], z = hi_b[b];
    const double ga = a == 0.0 ? s.wa - c : g(a);
    const double gz = z == 1.0 ? s.wb - c : g(z);
    // Leaving a zero at the start of a monotone piece is no crossing.
    if (ga == 0.0 || (gz != 0.0 && sign(ga) == sign(gz))) continue;
    const int d = gz > ga ? 1 : -1;
    if (dir != 0 && d != dir) continue;
    found_dir = d;
    if (gz == 0.0) return z;
    return illinois(s, g, a, ga, z, gz);
  }
  return -1.0;
}

// The earliest crossing of the boundaries w3 = offsets[i] (i < nroots) in their watched directions
// dirs[i]. dense() builds the step's continuous extension and returns its r0..r7; it is called only
// when the end data leave a crossing possible.
template <class Dense>
Crossing first_crossing(const StepEnds& s, const double* offsets, const int* dirs, int nroots, Dense dense) {
  Crossing best;
  for (int i = 0; i < nroots; ++i) {
    if (!may_cross(s, offsets[i], dirs[i])) continue;
    const double* rc = dense();
    int d = 0;
    const double th = locate(s, rc, offsets[i], dirs[i], d);
    if (th >= 0.0 && th < best.theta) {
      best.theta = th;
      best.index = i;
      best.dir = d;
    }
  }
  return best;
}

}  // namespace dop853_events
}  // namespace gearcore
