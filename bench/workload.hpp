// The benchmark point's workload, shared by bench_point and bench_propagator so that both time the
// same run: 300 transient and 100 recorded mesh periods, one Poincare sample per period, and the
// error measure their answers are checked by.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

#include "gearcore/integrate/simulation.hpp"

namespace bench_point {

constexpr long kTransient = 300, kPeriods = 100;

inline gearcore::SimulationOptions workload(gearcore::Method m, double rtol, double atol) {
  gearcore::SimulationOptions o;
  o.transient = kTransient;
  o.periods = kPeriods;
  o.samples_per_period = 1;
  o.integrator.method = m;
  o.integrator.rtol = rtol;
  o.integrator.atol = atol;
  return o;
}

// Largest componentwise difference of two Poincare records; infinite when they cannot be compared
// (lengths differ, empty, or a non-finite entry), so a broken run never passes as accurate.
inline double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size() || a.empty()) return INFINITY;
  double d = 0.0;
  for (size_t i = 0; i < a.size(); ++i) d = std::max(d, std::fabs(a[i] - b[i]));
  return std::isfinite(d) ? d : INFINITY;
}

}  // namespace bench_point
