// Bifurcation sweeps over a list of models. Every point is computed from its own inputs only (a
// fresh Flow reset, no state shared between points), so a fresh-start sweep gives bitwise the same
// numbers whatever the number of threads or the order the threads pick the points up in.
#include "gearcore/analysis/sweep.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <sstream>
#include <thread>

#include "gearcore/common/errors.hpp"
#include "gearcore/analysis/lyapunov.hpp"
#include "gearcore/integrate/simulation.hpp"

namespace gearcore {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Running extremes of every state component at the sample times: the attractor's size.
class RangeSink final : public SampleSink {
 public:
  explicit RangeSink(int n)
      : lo_(static_cast<size_t>(n), std::numeric_limits<double>::infinity()),
        hi_(static_cast<size_t>(n), -std::numeric_limits<double>::infinity()) {}
  void sample(double, const double* y, int, const double*) override { add(y); }
  void add(const double* y) {
    for (size_t i = 0; i < lo_.size(); ++i) {
      lo_[i] = std::min(lo_[i], y[i]);
      hi_[i] = std::max(hi_[i], y[i]);
    }
  }
  double size() const {
    double s = 0.0;
    for (size_t i = 0; i < lo_.size(); ++i) s = std::max(s, hi_[i] - lo_[i]);
    return s;
  }
  double magnitude() const {
    double s = 0.0;
    for (size_t i = 0; i < lo_.size(); ++i) s = std::max({s, std::fabs(lo_[i]), std::fabs(hi_[i])});
    return s;
  }

 private:
  std::vector<double> lo_, hi_;
};

// Smallest n in 1..max_period with every pair of samples n apart closer than the threshold (0 if
// none); `distance` gets that n's largest distance, or the least one over all n.
int classify_period(const std::vector<double>& P, long S, int n, int max_period, double threshold,
                    double& distance) {
  distance = std::numeric_limits<double>::infinity();
  for (int p = 1; p <= max_period; ++p) {
    double d = 0.0;
    for (long k = 0; k + p < S; ++k)
      for (int i = 0; i < n; ++i)
        d = std::max(d, std::fabs(P[static_cast<size_t>((k + p) * n + i)] - P[static_cast<size_t>(k * n + i)]));
    if (d <= threshold) {
      distance = d;
      return p;
    }
    distance = std::min(distance, d);
  }
  return 0;
}

void mark_bad(SweepPoint& p, PointStatus s, const std::string& reason, size_t npoincare) {
  p.status = s;
  p.reason = reason;
  p.poincare.assign(npoincare, kNaN);
  p.period = -1;
  p.regime = Regime::invalid;
  p.lyapunov = kNaN;
  p.lyapunov_error = kNaN;
}

std::vector<double> start_state(const Model& m, const SweepOptions& o) {
  return o.y0.empty() ? default_initial_state(m) : o.y0;
}

// The shooting options of a sweep: its own n, tol, ..., the sweep's integrator, guesses from the
// sweep.
FloquetOptions floquet_options_of(const SweepOptions& o) {
  FloquetOptions fo = o.floquet_options;
  fo.y0.clear();
  fo.integrator = o.integrator;
  return fo;
}

// Counts finished work units from any thread; the calling thread reports them.
class ProgressReporter {
 public:
  ProgressReporter(const Progress& progress, long total) : progress_(progress), total_(total) {}
  void add() { done_.fetch_add(1, std::memory_order_relaxed); }
  // From the calling thread only: reports when something finished since the last report and at
  // least `interval` seconds have passed (always with force).
  void report(bool force = false) {
    if (!progress_) return;
    const long d = done_.load(std::memory_order_relaxed);
    const auto now = std::chrono::steady_clock::now();
    if (!force && (d == reported_ || std::chrono::duration<double>(now - last_).count() < 0.05)) return;
    reported_ = d;
    last_ = now;
    progress_(d, total_);
  }

 private:
  const Progress& progress_;
  long total_;
  std::atomic<long> done_{0};
  long reported_ = -1;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace

void validate(const std::vector<const Model*>& models, const SweepOptions& o) {
  if (models.empty()) fail("values must hold at least one parameter value");
  const int n = models.front()->dim();
  for (const Model* m : models)
    if (m->dim() != n) fail("every model of a sweep must have the same number of degrees of freedom");
  if (o.transient < 0) fail("transient must be a non-negative number of periods");
  if (o.max_period < 1) fail("max_period must be at least 1");
  if (o.samples < 2L * o.max_period) {
    std::ostringstream os;
    os << "samples must be at least 2*max_period = " << 2L * o.max_period << ", got " << o.samples;
    fail(os.str());
  }
  if (o.samples > 10000000) fail("samples is too large (more than 1e7)");
  if (!std::isfinite(o.period_tol) || !(o.period_tol > 0.0)) fail("period_tol must be positive and finite");
  if (o.range_samples < 1) fail("range_samples must be at least 1");
  if (o.threads < 0) fail("threads must be non-negative (0: all available)");
  if (o.lyapunov) {
    if (o.lyapunov_periods < 1) fail("lyapunov_periods must be at least 1");
    if (o.lyapunov_renormalize < 1 || o.lyapunov_renormalize > o.lyapunov_periods)
      fail("lyapunov_renormalize must lie in [1, lyapunov_periods]");
  }
  models.front()->check_state(o.y0, "y0");
  if (!o.order.empty()) {
    if (o.order.size() != models.size()) fail("order must list every point once");
    std::vector<char> seen(models.size(), 0);
    for (long i : o.order) {
      if (i < 0 || i >= static_cast<long>(models.size()) || seen[static_cast<size_t>(i)])
        fail("order must be a permutation of the points");
      seen[static_cast<size_t>(i)] = 1;
    }
  }
  validate(o.integrator);
  if (o.floquet) validate(*models.front(), floquet_options_of(o));
}

void sweep_point(const Model& model, const double* y0, const SweepOptions& o, Flow& flow, SweepPoint& p) {
  const int n = model.dim();
  const long S = o.samples;
  const size_t np = static_cast<size_t>(S * n);
  p = SweepPoint{};
  p.lyapunov = kNaN;
  p.lyapunov_error = kNaN;
  p.method = method_name(o.integrator.method);  // what was asked for, until a backend has run
  try {
    flow.set_bound(o.integrator.bound);
    flow.settle(model, y0, o.transient);
    p.method = flow.backend();
    const long e_sep = flow.entries(kSeparated), e_back = flow.entries(kBackContact);
    const int mode0 = flow.mode();
    const long imp0 = flow.impacts();
    p.poincare.resize(np);
    RangeSink range(n);
    const long rs = o.range_samples;
    std::vector<double> times(static_cast<size_t>(rs));
    for (long k = 0; k < S; ++k) {
      std::copy(flow.y(), flow.y() + n, p.poincare.begin() + k * n);
      range.add(flow.y());
      const long kk = o.transient + k;
      for (long j = 0; j < rs; ++j)
        times[static_cast<size_t>(j)] = flow.time_at(kk, Model::kTwoPi * static_cast<double>(j) / static_cast<double>(rs));
      flow.run_to(flow.time_at(kk + 1, 0.0), times.data(), static_cast<int>(rs), &range);
    }
    p.y_final.assign(flow.y(), flow.y() + n);
    p.impacts = flow.impacts() - imp0;
    const bool back = mode0 == kBackContact || flow.entries(kBackContact) > e_back;
    const bool sep = mode0 == kSeparated || flow.entries(kSeparated) > e_sep;
    p.regime = back ? Regime::double_sided : sep ? Regime::single_sided : Regime::no_separation;
    p.size = range.size();
    const double noise = 100.0 * (o.integrator.rtol * range.magnitude() + o.integrator.atol);
    p.period = classify_period(p.poincare, S, n, o.max_period, std::max(o.period_tol * p.size, noise), p.period_distance);
    if (p.size > 0.0) p.period_distance /= p.size;
    if (o.lyapunov) {
      const LyapunovResult lr =
          lyapunov_from(model, p.y_final.data(), o.lyapunov_periods, o.lyapunov_renormalize, 1, 10, flow);
      p.lyapunov = lr.exponents[0];
      p.lyapunov_error = lr.error[0];
    }
    p.status = PointStatus::ok;
  } catch (const Interrupted&) {
    throw;
  } catch (const Diverged& e) {
    mark_bad(p, PointStatus::diverged, e.what(), np);
  } catch (const SolverError& e) {
    mark_bad(p, PointStatus::failed, e.what(), np);
  } catch (const std::exception& e) {
    mark_bad(p, PointStatus::failed, e.what(), np);
  }
}

SweepResult sweep(const std::vector<const Model*>& models, const SweepOptions& o, Interrupt* interrupt,
                  const Progress& progress) {
  validate(models, o);
  const long N = static_cast<long>(models.size());
  ProgressReporter reporter(progress, o.floquet ? 2 * N : N);
  reporter.report(true);
  std::vector<long> order = o.order;
  if (order.empty()) {
    order.resize(static_cast<size_t>(N));
    std::iota(order.begin(), order.end(), 0L);
  }
  SweepResult res;
  res.points.resize(static_cast<size_t>(N));
  std::atomic<bool> stop{false};

  if (o.continuation) {
    res.threads = 1;
    Flow flow(o.integrator);
    flow.set_interrupt(interrupt);
    std::vector<double> prev;
    for (long i : order) {
      const Model& m = *models[static_cast<size_t>(i)];
      const std::vector<double> y0 = prev.empty() ? start_state(m, o) : prev;
      SweepPoint& p = res.points[static_cast<size_t>(i)];
      sweep_point(m, y0.data(), o, flow, p);
      if (p.status == PointStatus::ok) prev = p.y_final;
      else prev.clear();
      reporter.add();
      reporter.report();
    }
  } else {
    int nthreads = o.threads > 0 ? o.threads : omp_get_max_threads();
    nthreads = static_cast<int>(std::max<long>(1, std::min<long>(nthreads, N)));
    std::atomic<long> next{0};
    std::atomic<int> active{0};
    std::string setup_error;
#pragma omp parallel num_threads(nthreads)
    {
#pragma omp single
      {
        active.store(omp_get_num_threads());
        res.threads = omp_get_num_threads();
      }
      const int tid = omp_get_thread_num();
      // Only thread 0 (the caller, which may hold Python's thread state) polls the user's
      // interrupt; everyone watches the shared flag, read at every stop of the flow.
      Interrupt local(
          [&, tid]() {
            if (stop.load(std::memory_order_relaxed)) return true;
            if (tid != 0) return false;
            reporter.report();
            if (interrupt && interrupt->poll()) {
              stop.store(true);
              return true;
            }
            return false;
          },
          0.0);
      std::unique_ptr<Flow> flow;
      try {
        flow = std::make_unique<Flow>(o.integrator);
        flow->set_interrupt(&local);
      } catch (const std::exception& e) {
#pragma omp critical(gearcore_sweep_setup)
        setup_error = e.what();
        stop.store(true);
      }
      while (flow && !stop.load()) {
        const long j = next.fetch_add(1);
        if (j >= N) break;
        const long i = order[static_cast<size_t>(j)];
        const Model& m = *models[static_cast<size_t>(i)];
        try {
          const std::vector<double> y0 = start_state(m, o);
          sweep_point(m, y0.data(), o, *flow, res.points[static_cast<size_t>(i)]);
          reporter.add();
        } catch (const Interrupted&) {
          stop.store(true);
          break;
        }
      }
      active.fetch_sub(1);
      // Out of work, thread 0 keeps polling so Ctrl-C still stops the points still running (and
      // reports their progress).
      if (tid == 0 && (interrupt || progress)) {
        while (active.load() > 0 && !local.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    }
    if (!setup_error.empty()) throw SolverError(0, setup_error);
  }
  if (stop.load()) throw Interrupted();

  if (o.floquet) {
    Flow flow(o.integrator);
    flow.set_interrupt(interrupt);
    const FloquetOptions fo = floquet_options_of(o);
    std::vector<double> prev;
    long prev_i = -1;
    for (long i : order) {
      const Model& m = *models[static_cast<size_t>(i)];
      SweepPoint& p = res.points[static_cast<size_t>(i)];
      // Continuation first (it follows the branch, also where it is unstable), then the point's
      // own attractor, then its start state.
      std::vector<std::vector<double>> guesses;
      if (!prev.empty()) guesses.push_back(prev);
      if (p.status == PointStatus::ok) guesses.push_back(p.y_final);
      guesses.push_back(start_state(m, o));
      p.has_floquet = true;
      try {
        p.floquet = floquet_from(m, guesses, fo, flow);
      } catch (const SolverError& e) {
        const int n = m.dim();
        p.floquet = FloquetResult{};
        p.floquet.message = e.what();
        p.floquet.orbit.assign(static_cast<size_t>(n), kNaN);
        p.floquet.monodromy.assign(static_cast<size_t>(n * n), kNaN);
        p.floquet.multipliers.assign(static_cast<size_t>(n), {kNaN, 0.0});
        p.floquet.max_modulus = kNaN;
        p.floquet.residual = std::numeric_limits<double>::infinity();
      }
      if (p.floquet.converged) {
        if (p.floquet.guess == 0 && !prev.empty()) p.floquet_seed = prev_i;
        prev = p.floquet.orbit;
        prev_i = i;
      }
      reporter.add();
      reporter.report();
    }
    // Back down the sweep: where a branch folds away below a point, the orbit may still be followed
    // from the point above it (an unstable branch that the forward pass could not reach).
    std::vector<double> next;
    long next_i = -1;
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
      SweepPoint& p = res.points[static_cast<size_t>(*it)];
      if (!p.floquet.converged && !next.empty()) {
        try {
          FloquetResult back = floquet_from(*models[static_cast<size_t>(*it)], {next}, fo, flow);
          if (back.converged) {
            back.message += " on the backward pass, from the next point's orbit (the forward pass: " +
                            p.floquet.message + ")";
            p.floquet = std::move(back);
            p.floquet_seed = next_i;
          }
        } catch (const SolverError&) {
          // The forward pass's failure and its reason stand.
        }
      }
      if (p.floquet.converged) {
        next = p.floquet.orbit;
        next_i = *it;
      }
    }
  }
  reporter.report(true);
  return res;
}

}  // namespace gearcore
