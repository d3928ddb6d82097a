// Floquet analysis of a period-n orbit: Newton shooting on the stroboscopic map P^n (phase 0 to
// phase 0 after n mesh periods) with the monodromy matrix from the variational equations, then
// the multipliers (eigenvalues of the monodromy) and how the orbit loses stability.
#pragma once
#include <complex>
#include <string>
#include <vector>

#include "gearcore/integrate/flow.hpp"

namespace gearcore {

// How an orbit loses (or has lost) stability, by the paper's rules (5)(i)-(iv), read as docs/errata.md
// item 12 says: judged by the dominant multiplier (largest modulus).
enum class Bifurcation : int {
  unknown = -1,         // no multipliers (no guess could be integrated)
  stable = 0,           // every |multiplier| < 1
  period_doubling = 1,  // dominant multiplier real, <= -1 (flip)
  fold = 2,             // dominant multiplier real, >= +1 (saddle-node)
  neimark_sacker = 3,   // dominant multipliers a complex pair outside the unit circle
};
const char* bifurcation_name(Bifurcation b);

struct FloquetOptions {
  int n = 1;                 // period of the orbit in mesh periods (fixed point of P^n)
  std::vector<double> y0;    // initial guess at phase 0 (empty: see `transient`)
  // Without y0 the first guess is the state after `transient` periods from the default start, the
  // second the default start itself (each gets max_iter Newton iterations).
  long transient = 300;
  double tol = 1e-10;        // converged when |P^n(x) - x|_inf <= tol * max(1, |x|_inf)
  int max_iter = 40;         // Newton iterations per guess
  // A multiplier whose imaginary part is below imag_tol * |multiplier| counts as real.
  double imag_tol = 1e-9;
  // With the bound on |state|: a trial step whose trajectory passes it is rejected.
  IntegratorOptions integrator;
};

struct FloquetResult {
  std::vector<double> orbit;                       // fixed point of P^n (dim), at phase 0
  std::vector<std::complex<double>> multipliers;   // eigenvalues of the monodromy, |.| descending
  std::vector<double> monodromy;                   // dP^n/dx at the orbit, dim x dim column-major
  double max_modulus = 0.0;
  bool stable = false;                             // max_modulus < 1
  int n_unstable = 0;                              // multipliers with |.| >= 1
  Bifurcation bifurcation = Bifurcation::unknown;
  bool converged = false;
  double residual = 0.0;      // |P^n(x) - x|_inf / max(1, |x|_inf) at the returned orbit
  int iterations = 0;         // Newton iterations, all guesses together
  int guess = -1;             // index of the guess that converged (-1: none, or the CVODE Adams
                              // retry converged from the first integrator's best iterate)
  std::string message;
  long impacts = 0;           // branch changes along the orbit (n periods)
  // "ok": converged to `tol`; "loose": the residual stalled above `tol` but within what the
  // integrator can deliver (floquet_achievable_tol), so the orbit and multipliers are kept;
  // "failed": neither, also after the CVODE Adams fallback (`message` says why).
  std::string status = "failed";
};

// The smallest shooting residual the integrator can be expected to deliver: P^n(x) is computed
// with a per-step relative error rtol, accumulated over the hundreds of steps of each of the n
// periods (with restarts at every stiffness jump), so |P^n(x) - x| cannot reliably go below
// ~1e3 n rtol; max(tol, that) is the tolerance of status "loose".
double floquet_achievable_tol(const FloquetOptions& options);

void validate(const Model& model, const FloquetOptions& options);

// Locates the orbit from the guesses of FloquetOptions. Not converging is no error: the result
// says so (converged = false) and holds the best iterate, its monodromy and multipliers.
FloquetResult floquet(const Model& model, const FloquetOptions& options, Flow& flow, Interrupt* interrupt = nullptr);
FloquetResult floquet(const Model& model, const FloquetOptions& options, Interrupt* interrupt = nullptr);

// Newton shooting from an explicit list of guesses (each dim values), tried in turn until one
// converges; the sweeps' continuation uses it. Options other than the guesses come from `options`.
// Never a silent failure: when Newton stalls above `tol`, a residual within
// floquet_achievable_tol is accepted as status "loose"; otherwise (and when the integrator is
// not CVODE Adams already) the shooting is repeated with CVODE Adams at the same tolerances,
// from the best iterate and the guesses; `status` and `message` record what happened.
FloquetResult floquet_from(const Model& model, const std::vector<std::vector<double>>& guesses,
                           const FloquetOptions& options, Flow& flow);

// P^n(x) and its Jacobian (the monodromy along the trajectory from x, dim x dim column-major),
// from tau = 0 (phase 0) to n mesh periods later; Diverged past `bound`.
void stroboscopic_map(const Model& model, const double* x, int n, Flow& flow, std::vector<double>& image,
                      std::vector<double>& jacobian);

// Multipliers of a monodromy matrix (dim x dim column-major), sorted, with stability and class.
void classify(const std::vector<double>& monodromy, int dim, double imag_tol, FloquetResult& r);

}  // namespace gearcore
