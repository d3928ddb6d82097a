// Benchmark of one bifurcation point of the nondimensional 3-DOF gear model (rectangular mesh
// stiffness, backlash; 300 transient and 100 recorded periods; Poincare samples to about 1e-8) on
// the dop853 backend and on CVODE Adams through Flow, against a plain self-contained C++ DOP853 kept
// in this file as the yardstick (fixed-size arrays, the right-hand side written out, dense-output
// event location at the kinks, stops at the stiffness jumps). Fails when an answer is wrong or the
// backend is more than 1.25x slower than the plain baseline in the same run.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "fixtures.hpp"
#include "gearcore/integrate/simulation.hpp"
#include "plain_dop853.hpp"
#include "workload.hpp"

using namespace gearcore;

namespace {

// The point (fixtures::benchmark_point): a period-1 response with two backlash separations per
// mesh period (798 branch switches and 800 stiffness jumps over the run).
using bench_point::kContactRatio;
using bench_point::kHigh;
using bench_point::kLow;
namespace plain = bench_point::plain;
using bench_point::kPeriods;
using bench_point::kTransient;
using bench_point::max_abs_diff;
using bench_point::workload;
constexpr double kTwoPi = Model::kTwoPi;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

struct Timing {
  double best = INFINITY;
  std::vector<double> poincare;
  long steps = 0, evals = 0;
};

// One run through Flow (the sweeps' path: the flow is kept between runs, as one per thread).
void run_flow(const Model& model, Method method, double rtol, double atol, Flow& flow, Timing& out) {
  const SimulationOptions o = workload(method, rtol, atol);
  const auto t0 = std::chrono::steady_clock::now();
  SimulationResult r = simulate(model, o, flow);
  out.best = std::min(out.best, seconds_since(t0));
  out.poincare = std::move(r.poincare);
  out.steps = r.stats.steps;
  out.evals = r.stats.rhs_evals;
}

void run_plain(plain::Dop853& solver, Timing& out) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> p = solver.run(kTransient, kPeriods);
  out.best = std::min(out.best, seconds_since(t0));
  out.poincare = std::move(p);
  out.steps = solver.steps;
  out.evals = solver.evals;
}

bool report(const char* name, const Timing& t, const std::vector<double>& ref, double max_error) {
  const double err = max_abs_diff(t.poincare, ref);
  std::printf("%-30s 6 eq, %ld+%ld periods  %9.5f s  error %.2e  (%ld steps, %ld rhs evals)\n", name, kTransient,
              kPeriods, t.best, err, t.steps, t.evals);
  if (!(err <= max_error)) {
    std::printf("  FAILED: %s misses the Poincare samples by %.2e (allowed %.1e)\n", name, err, max_error);
    return false;
  }
  return true;
}

}  // namespace

int main() {
  const ModelParams p = fixtures::benchmark_point();
  const Model model(p, Stiffness::rectangular(kContactRatio, kHigh, kLow));
  // Tolerances that give Poincare samples accurate to about 1e-8 (the printed errors say how well).
  const double rtol = 2e-9, atol = 2e-11;          // both DOP853 implementations
  const double rtol_cv = 1e-10, atol_cv = 1e-12;   // CVODE Adams needs more for the same accuracy
  const double max_error = 1e-7;                   // an answer this far off is wrong

  // The reference: the dop853 backend at tight tolerance, confirmed by CVODE at tight tolerance.
  Flow ref_flow(IntegratorOptions{Method::dop853, 1e-13, 1e-15});
  Flow cv_ref_flow(IntegratorOptions{Method::adams, 1e-13, 1e-15});
  Timing ref, cv_ref;
  run_flow(model, Method::dop853, 1e-13, 1e-15, ref_flow, ref);
  run_flow(model, Method::adams, 1e-13, 1e-15, cv_ref_flow, cv_ref);
  const double ref_gap = max_abs_diff(ref.poincare, cv_ref.poincare);
  std::printf("reference: dop853 and CVODE Adams at rtol 1e-13 agree to %.2e\n", ref_gap);
  bool ok = ref_gap <= 1e-9;
  if (!ok) std::printf("  FAILED: the two tight-tolerance references disagree\n");

  Flow dop_flow(IntegratorOptions{Method::dop853, rtol, atol});
  Flow cv_flow(IntegratorOptions{Method::adams, rtol_cv, atol_cv});
  plain::Dop853 baseline(p, rtol, atol);
  Timing dop, cv, base;
  // Interleaved repetitions, best of each: the machine is shared and timings are noisy.
  const int reps = 25;
  for (int r = 0; r < reps; ++r) {
    run_plain(baseline, base);
    run_flow(model, Method::dop853, rtol, atol, dop_flow, dop);
    if (r < 3) run_flow(model, Method::adams, rtol_cv, atol_cv, cv_flow, cv);
  }
  ok &= report("plain C++ DOP853 (baseline)", base, ref.poincare, max_error);
  ok &= report("gearcore dop853 (Flow)", dop, ref.poincare, max_error);
  ok &= report("gearcore CVODE Adams (Flow)", cv, ref.poincare, max_error);
  const double ratio = dop.best / base.best;
  std::printf("dop853 / plain baseline: %.3f (target <= 1.25); CVODE Adams / dop853: %.1f\n", ratio, cv.best / dop.best);
  if (!(ratio <= 1.25)) {
    std::printf("  FAILED: the dop853 backend is %.2fx the plain baseline\n", ratio);
    ok = false;
  }
  return ok ? 0 : 1;
}
