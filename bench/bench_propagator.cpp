// Benchmark of method "propagator" on bench_point's workload (300 transient + 100 recorded periods
// of the 3-DOF model, Poincare samples) against the plain C++ DOP853 baseline and the dop853
// backend, all in one run (best of repeats): precomputation and stepping timed apart, accuracy
// against a tight dop853 reference, the trade of sub-intervals M and degree D, the full Lyapunov
// spectrum against a plain run, and the bytes a point holds. Times are thread CPU times, best of
// repeats. Fails when an answer is wrong.
#include <algorithm>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <vector>

#include "gearcore/analysis/lyapunov.hpp"
#include "gearcore/integrate/simulation.hpp"
#include "fixtures.hpp"
#include "plain_dop853.hpp"
#include "workload.hpp"

using namespace gearcore;

namespace {

using bench_point::kPeriods;
using bench_point::kTransient;
using bench_point::max_abs_diff;
using bench_point::workload;

// CPU time of this thread: the machine is shared, and wall time then measures the neighbours.
double cpu_now() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
double seconds_since(double t0) { return cpu_now() - t0; }

struct Prop {
  double precompute = INFINITY, step = INFINITY, error = INFINITY;
  size_t bytes = 0, hot = 0;
  int M = 0;
};

// Precomputation: a fresh Flow's first set_model; stepping: the simulate runs that reuse the table.
Prop time_propagator(const Model& model, const IntegratorOptions& io, const std::vector<double>& ref, int reps) {
  Prop r;
  for (int k = 0; k < 3; ++k) {
    Flow f(io);
    const double t0 = cpu_now();
    f.set_model(model);
    r.precompute = std::min(r.precompute, seconds_since(t0));
  }
  Flow flow(io);
  SimulationOptions o = workload(Method::propagator, io.rtol, io.atol);
  o.integrator = io;
  simulate(model, o, flow);  // builds the table
  for (int k = 0; k < reps; ++k) {
    const double t0 = cpu_now();
    const SimulationResult s = simulate(model, o, flow);
    r.step = std::min(r.step, seconds_since(t0));
    r.error = max_abs_diff(s.poincare, ref);
  }
  r.bytes = flow.propagator()->bytes();
  r.hot = flow.propagator()->hot_bytes();
  r.M = flow.propagator()->M;
  return r;
}

}  // namespace

int main() {
  const ModelParams p = fixtures::benchmark_point();
  const Model model(p, Stiffness::rectangular(bench_point::kContactRatio, bench_point::kHigh, bench_point::kLow));
  bool ok = true;

  Flow ref_flow(IntegratorOptions{Method::dop853, 1e-13, 1e-15});
  const std::vector<double> ref = simulate(model, workload(Method::dop853, 1e-13, 1e-15), ref_flow).poincare;

  // The baselines at bench_point's tolerance (Poincare samples to about 1e-8).
  const double rtol = 2e-9, atol = 2e-11;
  bench_point::plain::Dop853 baseline(p, rtol, atol);
  Flow dop_flow(IntegratorOptions{Method::dop853, rtol, atol});
  const int reps = 15;
  double t_plain = INFINITY, t_dop = INFINITY, e_plain = 0, e_dop = 0;
  for (int r = 0; r < reps; ++r) {
    double t0 = cpu_now();
    const std::vector<double> pp = baseline.run(kTransient, kPeriods);
    t_plain = std::min(t_plain, seconds_since(t0));
    e_plain = max_abs_diff(pp, ref);
    t0 = cpu_now();
    const SimulationResult s = simulate(model, workload(Method::dop853, rtol, atol), dop_flow);
    t_dop = std::min(t_dop, seconds_since(t0));
    e_dop = max_abs_diff(s.poincare, ref);
  }
  std::printf("bench_point workload (%ld+%ld periods, 3 DOF), best of %d:\n", kTransient, kPeriods, reps);
  std::printf("  plain C++ DOP853 rtol %.0e      %8.3f ms  error %.1e\n", rtol, 1e3 * t_plain, e_plain);
  std::printf("  gearcore dop853 rtol %.0e       %8.3f ms  error %.1e\n", rtol, 1e3 * t_dop, e_dop);

  // The propagator at the default degree and automatic M, for several precomputation tolerances.
  for (double pr : {1e-9, 1e-10, 1e-11, 1e-13}) {
    IntegratorOptions io{Method::propagator, pr, pr * 1e-2};
    const Prop r = time_propagator(model, io, ref, reps);
    std::printf(
        "  propagator rtol %.0e (M=%d, D=%d) precompute %7.3f ms  stepping %7.3f ms  error %.1e  "
        "stepping/plain %.3f  (precompute+stepping)/plain %.3f\n",
        pr, r.M, io.propagator_degree, 1e3 * r.precompute, 1e3 * r.step, r.error, r.step / t_plain,
        (r.precompute + r.step) / t_plain);
    if (!(r.error <= 1e-7)) {
      std::printf("  FAILED: the propagator misses the Poincare samples by %.1e\n", r.error);
      ok = false;
    }
    if (pr == 1e-11) {
      std::printf("  memory per point: %zu bytes held (E, C, CI, W, S), %zu bytes touched by whole sub-intervals\n",
                  r.bytes, r.hot);
    }
  }

  // How M and D trade accuracy for speed (precomputation at rtol 1e-12).
  std::printf("M x D trade (precompute rtol 1e-12): M D precompute_ms stepping_ms error bytes\n");
  for (int M : {0, 8, 16, 32, 64}) {
    for (int D : {6, 8, 12, 16}) {
      IntegratorOptions io{Method::propagator, 1e-12, 1e-14};
      io.propagator_intervals = M;
      io.propagator_degree = D;
      const Prop r = time_propagator(model, io, ref, 5);
      std::printf("  %s%-3d %2d %8.3f %8.3f %9.1e %8zu\n", M == 0 ? "auto " : "", r.M, D, 1e3 * r.precompute,
                  1e3 * r.step, r.error, r.bytes);
    }
  }

  // The full Lyapunov spectrum against a plain run, on bench_lyapunov's chaotic point.
  {
    const Model m = fixtures::lateral(1.6);
    const long N = 2000;
    for (Method me : {Method::propagator, Method::dop853}) {
      IntegratorOptions io{me, 1e-10, 1e-12};
      Flow flow(io);
      SimulationOptions so;
      so.transient = 200;
      so.periods = 1;
      so.samples_per_period = 1;
      so.integrator = io;
      const std::vector<double> y = simulate(m, so, flow).y_final;
      so.transient = 0;
      so.periods = N;
      so.y0 = y;
      double t_plain_run = INFINITY, t_full = INFINITY, t_full10 = INFINITY;
      LyapunovResult full;
      for (int r = 0; r < 3; ++r) {
        double t0 = cpu_now();
        simulate(m, so, flow);
        t_plain_run = std::min(t_plain_run, seconds_since(t0));
        t0 = cpu_now();
        full = lyapunov_from(m, y.data(), N, 1, 0, 10, flow);
        t_full = std::min(t_full, seconds_since(t0));
        t0 = cpu_now();
        lyapunov_from(m, y.data(), N, 10, 0, 10, flow);  // QR every 10 periods: the tangents' own cost
        t_full10 = std::min(t_full10, seconds_since(t0));
      }
      const double trace_err = std::fabs(full.sum - m.jacobian_trace());
      std::printf(
          "Lyapunov (%s, %ld periods): plain run %.3f ms, full spectrum %.3f ms, ratio %.2f (QR every 10 "
          "periods: %.2f), lambda1 %.5f, |sum - trace| %.1e\n",
          me == Method::propagator ? "propagator" : "dop853", N, 1e3 * t_plain_run, 1e3 * t_full,
          t_full / t_plain_run, t_full10 / t_plain_run, full.exponents[0], trace_err);
      if (!(trace_err < 1e-8)) ok = false;
    }
  }
  return ok ? 0 : 1;
}
