// Bifurcation sweeps: one model per parameter value, each integrated past a transient with its
// Poincare samples at mesh phase 0 recorded and classified (period, contact regime), optionally
// its largest Lyapunov exponent and the Floquet multipliers of its period-n orbit continued from
// value to value. Points run in parallel (OpenMP, one Flow per thread) or as a serial continuation.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "gearcore/analysis/floquet.hpp"
#include "gearcore/integrate/flow.hpp"

namespace gearcore {

// Contact regime over the recorded periods: which backlash branches the orbit visited.
enum class Regime : int {
  invalid = -1,       // failed or diverged point
  no_separation = 0,  // drive flank in contact throughout
  single_sided = 1,   // teeth separate, the back flank is never hit
  double_sided = 2,   // the back flank is hit too
};

enum class PointStatus : int { ok = 0, diverged = 1, failed = 2 };

struct SweepOptions {
  long transient = 300;     // mesh periods integrated and discarded at each point
  long samples = 64;        // Poincare samples (recorded periods) at each point
  int max_period = 16;      // periods 1..max_period are looked for; samples >= 2 max_period
  // A point has period n when every pair of samples n apart is within period_tol * size, size the
  // largest range of any state component over the recorded trajectory (range_samples points per
  // period). Distances below the integrator's noise level 100 (rtol |y|_max + atol) count as zero.
  double period_tol = 1e-4;
  long range_samples = 16;
  std::vector<double> y0;   // start of every point / of the continuation (empty: each model's default)
  // Serial continuation: each point starts from the final state of the one visited before it
  // (a failed or diverged predecessor: from y0 / the default again).
  bool continuation = false;
  std::vector<long> order;  // visiting order of the points (empty: as given); also orders the Floquet continuation
  int threads = 0;          // OpenMP threads for fresh starts (0: omp_get_max_threads())
  bool lyapunov = false;    // largest Lyapunov exponent after the recorded periods
  long lyapunov_periods = 500;
  long lyapunov_renormalize = 1;
  bool floquet = false;     // Floquet multipliers of the period-(floquet_options.n) orbit
  FloquetOptions floquet_options;  // n, tol, max_iter, imag_tol (the integrator: the sweep's)
  IntegratorOptions integrator;    // with the bound on |state| beyond which a point diverged
};

struct SweepPoint {
  PointStatus status = PointStatus::failed;
  std::string reason;               // why a point is not ok (the solver's or the bound's message)
  std::vector<double> poincare;     // samples x dim row-major; NaN unless ok
  int period = -1;                  // 1..max_period, 0 not periodic, -1 failed or diverged
  double period_distance = 0.0;     // max distance of samples `period` apart (or the least over n when 0), / size
  double size = 0.0;                // the attractor size used for the tolerance
  Regime regime = Regime::invalid;
  long impacts = 0;                 // branch changes over the recorded periods
  std::vector<double> y_final;      // state at the end of the recorded periods (phase 0)
  double lyapunov = 0.0;            // largest exponent (1/tau), NaN unless computed
  double lyapunov_error = 0.0;
  bool has_floquet = false;
  FloquetResult floquet;
  // The point whose orbit was the guess that converged here (the one before it in the sweep's
  // order, or after it on the pass back down): a continuation step joins the two. -1 when the
  // orbit was found from this point's own state or start, on a branch that need not be theirs.
  long floquet_seed = -1;
  std::string method;               // the backend that integrated the point (Flow::backend())
};

struct SweepResult {
  std::vector<SweepPoint> points;  // in the order of the models given
  int threads = 1;                 // threads used
};

void validate(const std::vector<const Model*>& models, const SweepOptions& options);

// Progress of a sweep: called with (work units done, total), a unit being one point's attractor
// or one point's Floquet shooting. Called by the calling thread only, where it polls `interrupt`
// (at most every 50 ms while points run, and once at the end), so a callback may take a lock the
// caller holds (Python's GIL); it never changes what is computed.
using Progress = std::function<void(long done, long total)>;

// Runs the sweep. `interrupt` is polled only by the calling thread (OpenMP thread 0), which shares
// a stop flag with the others: Interrupted is thrown once every thread has stopped. A point that
// fails or diverges is reported in its status; the rest of the sweep goes on.
SweepResult sweep(const std::vector<const Model*>& models, const SweepOptions& options, Interrupt* interrupt = nullptr,
                  const Progress& progress = nullptr);

// The attractor of one point from y0 (the per-point work of sweep(), exposed for tests).
void sweep_point(const Model& model, const double* y0, const SweepOptions& options, Flow& flow, SweepPoint& point);

}  // namespace gearcore
