// Newton shooting for periodic orbits of the stroboscopic map and their Floquet multipliers.
// P^n is C^1 along orbits with transversal backlash crossings (continuous vector field, so the
// saltation matrix is the identity), and the tangents Flow integrates are its exact derivative.
#include "gearcore/analysis/floquet.hpp"

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <sstream>

#include "gearcore/common/errors.hpp"
#include "gearcore/integrate/simulation.hpp"

namespace gearcore {
namespace {

double norm_inf(const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

// One evaluation of P^n at x: the image, the monodromy and the impacts along the way.
struct Shot {
  Eigen::VectorXd x, Px;
  Eigen::MatrixXd M;
  double residual = std::numeric_limits<double>::infinity();  // scaled
  double fnorm = std::numeric_limits<double>::infinity();     // |P^n(x) - x|_inf
  long impacts = 0;
  bool ok = false;
  std::string failure;
  std::exception_ptr error;  // a SolverError, kept to rethrow if no guess can be integrated
};

Shot shoot(const Model& model, const Eigen::VectorXd& x, int nper, Flow& flow) {
  const int n = model.dim();
  Shot s;
  s.x = x;
  try {
    flow.reset(0.0, x.data());
    flow.run_to(flow.time_at(nper, 0.0));
  } catch (const Diverged& e) {
    s.failure = e.what();
    return s;
  } catch (const SolverError& e) {
    // A trial step far from the orbit may be too hard for the integrator: reject the step.
    s.failure = e.what();
    s.error = std::current_exception();
    return s;
  }
  s.Px = Eigen::Map<const Eigen::VectorXd>(flow.y(), n);
  s.M = Eigen::Map<const Eigen::MatrixXd>(flow.y() + n, n, n);
  s.fnorm = norm_inf(s.Px - x);
  s.residual = s.fnorm / std::max(1.0, norm_inf(x));
  s.impacts = flow.impacts();
  s.ok = std::isfinite(s.residual) && s.M.allFinite();
  if (!s.ok) s.failure = "non-finite image of the stroboscopic map";
  return s;
}

}  // namespace

const char* bifurcation_name(Bifurcation b) {
  switch (b) {
    case Bifurcation::unknown: return "unknown";
    case Bifurcation::stable: return "stable";
    case Bifurcation::period_doubling: return "period-doubling";
    case Bifurcation::fold: return "fold";
    case Bifurcation::neimark_sacker: return "neimark-sacker";
  }
  return "unknown";
}

void validate(const Model& model, const FloquetOptions& o) {
  if (o.n < 1 || o.n > 10000) fail("n (orbit period in mesh periods) must lie in [1, 10000]");
  if (o.transient < 0) fail("transient must be a non-negative number of periods");
  if (!std::isfinite(o.tol) || !(o.tol > 0.0)) fail("tol must be positive and finite");
  if (o.max_iter < 1) fail("max_iter must be at least 1");
  if (!std::isfinite(o.imag_tol) || o.imag_tol < 0.0) fail("imag_tol must be finite and non-negative");
  model.check_state(o.y0, "y0");
  validate(o.integrator);
}

void classify(const std::vector<double>& monodromy, int dim, double imag_tol, FloquetResult& r) {
  const Eigen::Map<const Eigen::MatrixXd> M(monodromy.data(), dim, dim);
  Eigen::EigenSolver<Eigen::MatrixXd> es(M, false);
  if (es.info() != Eigen::Success) throw SolverError(0, "the eigenvalue solver did not converge on the monodromy matrix");
  r.multipliers.assign(es.eigenvalues().data(), es.eigenvalues().data() + dim);
  for (auto& z : r.multipliers)
    if (std::fabs(z.imag()) <= imag_tol * std::abs(z)) z = {z.real(), 0.0};
  // Descending modulus; a conjugate pair in the order +Im, -Im; ties broken by the real part so
  // the order is a function of the values alone.
  std::sort(r.multipliers.begin(), r.multipliers.end(), [](const std::complex<double>& a, const std::complex<double>& b) {
    const double ma = std::abs(a), mb = std::abs(b);
    if (ma != mb) return ma > mb;
    if (a.real() != b.real()) return a.real() > b.real();
    return a.imag() > b.imag();
  });
  r.max_modulus = dim ? std::abs(r.multipliers.front()) : 0.0;
  r.stable = r.max_modulus < 1.0;
  r.n_unstable = 0;
  for (const auto& z : r.multipliers)
    if (std::abs(z) >= 1.0) ++r.n_unstable;
  if (r.stable) {
    r.bifurcation = Bifurcation::stable;
  } else {
    const std::complex<double> z = r.multipliers.front();
    if (z.imag() != 0.0) r.bifurcation = Bifurcation::neimark_sacker;
    else r.bifurcation = z.real() < 0.0 ? Bifurcation::period_doubling : Bifurcation::fold;
  }
}

void stroboscopic_map(const Model& model, const double* x, int n, Flow& flow, std::vector<double>& image,
                      std::vector<double>& jacobian) {
  if (n < 1) throw InvalidArgument("n must be at least 1");
  const int d = model.dim();
  for (int i = 0; i < d; ++i)
    if (!std::isfinite(x[i])) throw InvalidArgument("x must be finite");
  flow.set_model(model, d);
  flow.reset(0.0, x);
  flow.run_to(flow.time_at(n, 0.0));
  image.assign(flow.y(), flow.y() + d);
  jacobian.assign(flow.y() + d, flow.y() + d + d * d);
}

namespace {

// `stalled`, when given, is set to whether the failure may be the integrator's: a shot it could not
// integrate, or a best residual within a thousandfold of its achievable accuracy. Newton stopping far
// above that (a failed line search, a singular matrix, max_iter spent) is a property of the map,
// which another integrator follows to the same place, and leaves it false.
FloquetResult newton_shooting(const Model& model, const std::vector<std::vector<double>>& guesses,
                              const FloquetOptions& o, Flow& flow, bool* stalled = nullptr) {
  const int n = model.dim();
  flow.set_model(model, n);
  flow.set_bound(o.integrator.bound);
  FloquetResult r;
  Shot best;
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
  std::ostringstream why;
  std::exception_ptr solver_error;
  bool integrator_limited = false;
  bool stop = false;
  for (size_t g = 0; g < guesses.size() && !r.converged && !stop; ++g) {
    if (guesses[g].size() != static_cast<size_t>(n)) throw InvalidArgument("a Floquet guess must have dim() components");
    bool finite = true;
    for (double v : guesses[g]) finite = finite && std::isfinite(v);
    if (!finite) continue;
    Shot cur = shoot(model, Eigen::Map<const Eigen::VectorXd>(guesses[g].data(), n), o.n, flow);
    if (!cur.ok) {
      why << "guess " << g << ": " << cur.failure << "; ";
      if (cur.error) solver_error = cur.error;
      integrator_limited = true;
      continue;
    }
    int it = 0;
    for (;;) {
      if (!best.ok || cur.residual < best.residual) best = cur;
      if (cur.residual <= o.tol) {
        r.converged = true;
        r.guess = static_cast<int>(g);
        break;
      }
      if (it >= o.max_iter) {
        why << "guess " << g << ": no convergence in " << o.max_iter << " iterations (residual " << cur.residual << "); ";
        break;
      }
      ++it;
      ++r.iterations;
      // Newton on F(x) = P^n(x) - x, DF = M - I. Full pivoting: near a fold M - I is nearly
      // singular and the step is then still the least-bad one.
      const Eigen::VectorXd F = cur.Px - cur.x;
      const Eigen::VectorXd dx = (cur.M - I).fullPivLu().solve(-F);
      if (!dx.allFinite()) {
        why << "guess " << g << ": singular Newton matrix M - I; ";
        break;
      }
      // Backtracking line search on |F|_inf (Armijo with a small slope factor): accept the first
      // step that decreases the residual norm, halving up to 30 times.
      // Within the integrator's reach of the orbit the residual is the integrator's noise, which no
      // step length lowers reliably: a few halvings, not 30 shots (each with its tangents).
      const bool at_accuracy = cur.residual <= floquet_achievable_tol(o);
      const int halvings = at_accuracy ? 3 : 30;
      double alpha = 1.0;
      bool accepted = false;
      for (int h = 0; h < halvings; ++h, alpha *= 0.5) {
        Shot trial = shoot(model, cur.x + alpha * dx, o.n, flow);
        if (!trial.ok) integrator_limited = true;
        if (trial.ok && trial.fnorm <= (1.0 - 1e-4 * alpha) * cur.fnorm) {
          cur = std::move(trial);
          accepted = true;
          break;
        }
      }
      if (!accepted) {
        why << "guess " << g << ": line search failed at residual " << cur.residual << "; ";
        // Another guess would end at the same orbit and the same noise floor.
        if (at_accuracy) stop = true;
        break;
      }
    }
  }
  // A stall within a thousandfold of the integrator's accuracy may be that accuracy's doing.
  if (stalled) *stalled = integrator_limited || best.residual <= 1e3 * floquet_achievable_tol(o);
  if (!best.ok) {
    if (solver_error) std::rethrow_exception(solver_error);
    r.message = "no guess could be integrated: " + why.str();
    r.orbit.assign(static_cast<size_t>(n), std::numeric_limits<double>::quiet_NaN());
    r.monodromy.assign(static_cast<size_t>(n * n), std::numeric_limits<double>::quiet_NaN());
    r.multipliers.assign(static_cast<size_t>(n), {std::numeric_limits<double>::quiet_NaN(), 0.0});
    r.max_modulus = std::numeric_limits<double>::quiet_NaN();
    r.residual = std::numeric_limits<double>::infinity();
    return r;
  }
  r.orbit.assign(best.x.data(), best.x.data() + n);
  r.monodromy.assign(best.M.data(), best.M.data() + n * n);
  r.residual = best.residual;
  r.impacts = best.impacts;
  classify(r.monodromy, n, o.imag_tol, r);
  if (r.converged) {
    std::ostringstream os;
    os << "converged from guess " << r.guess << " (residual " << r.residual << ")";
    r.message = os.str();
  } else {
    r.message = "Newton shooting did not converge: " + why.str();
  }
  return r;
}

// Accepts a stalled Newton run whose residual is within the integrator's reach.
bool accept_loose(FloquetResult& r, const FloquetOptions& o, const char* how) {
  const double loose = floquet_achievable_tol(o);
  if (r.converged) {
    r.status = "ok";
    return true;
  }
  if (std::isfinite(r.residual) && r.residual <= loose) {
    std::ostringstream os;
    os << "residual " << r.residual << " above tol " << o.tol << " but within the " << how
       << " integrator's achievable accuracy " << loose << " (1e3 n rtol)";
    r.converged = true;
    r.status = "loose";
    r.message = os.str();
    return true;
  }
  return false;
}

}  // namespace

double floquet_achievable_tol(const FloquetOptions& o) {
  return std::max(o.tol, 1e3 * o.n * o.integrator.rtol);
}

FloquetResult floquet_from(const Model& model, const std::vector<std::vector<double>>& guesses, const FloquetOptions& o,
                           Flow& flow) {
  const char* name = method_name(o.integrator.method);
  FloquetResult r;
  std::string first_error;
  bool stalled = true;
  try {
    r = newton_shooting(model, guesses, o, flow, &stalled);
    if (accept_loose(r, o, name)) return r;
  } catch (const SolverError& e) {
    if (o.integrator.method == Method::adams) throw;
    first_error = e.what();
  }
  if (o.integrator.method == Method::adams) {
    r.status = "failed";
    return r;
  }
  // Newton stopped far above the integrator's accuracy from every guess: CVODE Adams would follow
  // the same map to the same stall (on the report's sweeps it reached the same residuals), at
  // several times the cost.
  if (!stalled) {
    r.status = "failed";
    r.message = std::string(name) + ": " + r.message +
                "(CVODE Adams not tried: every guess stopped far above the integrator's accuracy)";
    return r;
  }
  // Fallback: CVODE Adams at the same tolerances, from the best iterate first.
  FloquetOptions oa = o;
  oa.integrator.method = Method::adams;
  std::vector<std::vector<double>> g2;
  std::vector<int> origin;  // the caller's index of each retried guess (-1: the best iterate)
  bool finite = !r.orbit.empty();
  for (double v : r.orbit) finite = finite && std::isfinite(v);
  if (finite) {
    g2.push_back(r.orbit);
    origin.push_back(-1);
  }
  for (size_t i = 0; i < guesses.size(); ++i)
    if (g2.empty() || guesses[i] != g2.front()) {
      g2.push_back(guesses[i]);
      origin.push_back(static_cast<int>(i));
    }
  const std::string before = first_error.empty() ? r.message : first_error;
  Flow adams(oa.integrator);
  FloquetResult ra = newton_shooting(model, g2, oa, adams);
  if (ra.guess >= 0) ra.guess = origin[static_cast<size_t>(ra.guess)];
  if (accept_loose(ra, oa, "adams")) {
    ra.message += std::string(" (CVODE Adams fallback; ") + name + ": " + before + ")";
    return ra;
  }
  ra.status = "failed";
  ra.message = std::string(name) + ": " + before + "; CVODE Adams fallback: " + ra.message;
  return ra;
}

FloquetResult floquet(const Model& model, const FloquetOptions& o, Flow& flow, Interrupt* interrupt) {
  validate(model, o);
  flow.set_interrupt(interrupt);
  flow.set_bound(o.integrator.bound);
  std::vector<std::vector<double>> guesses;
  if (!o.y0.empty()) {
    guesses.push_back(o.y0);
  } else {
    const std::vector<double> y0 = default_initial_state(model);
    if (o.transient > 0) {
      try {
        flow.settle(model, y0.data(), o.transient);
        guesses.emplace_back(flow.y(), flow.y() + model.dim());
      } catch (const Diverged&) {
        // The attractor runs away: only the default start is left to try.
      }
    }
    guesses.push_back(y0);
  }
  return floquet_from(model, guesses, o, flow);
}

FloquetResult floquet(const Model& model, const FloquetOptions& o, Interrupt* interrupt) {
  validate(model, o);
  Flow flow(o.integrator);
  return floquet(model, o, flow, interrupt);
}

}  // namespace gearcore
