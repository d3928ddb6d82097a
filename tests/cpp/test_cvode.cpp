// C++ tests of the CVODE backend (cpp/integrate/cvode_integrator.hpp), mostly through Flow: Adams
// and BDF on the linear model against its closed form, the located crossings of w3 = +-1 against a
// bisection of the closed form of each branch, max_steps as a SolverError carrying CVODE's flag,
// and nothing written to stderr by SUNDIALS when a call fails.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "check.hpp"
#include "fixtures.hpp"
#include "gearcore/common/errors.hpp"
#include "gearcore/integrate/cvode_integrator.hpp"
#include "gearcore/integrate/flow.hpp"

using namespace gearcore;

namespace {

struct Recorder : SampleSink {
  std::vector<double> t, x, v;
  void sample(double ts, const double* y, int, const double*) override {
    t.push_back(ts);
    x.push_back(y[0]);
    v.push_back(y[1]);
  }
};

// Largest error of x and x' against the closed form at 400 outputs over 60 periods.
double closed_form_error(Method method, double rtol, IntegratorStats* stats) {
  const fixtures::LinearOscillator osc(0.1, 0.5, 0.7, 1.3);
  const Model m = osc.model();
  IntegratorOptions o;
  o.method = method;
  o.rtol = rtol;
  o.atol = rtol * 1e-2;
  Flow flow(o);
  flow.set_model(m, 0);
  const double y0[2] = {osc.x(0.0), osc.v(0.0)};
  flow.reset(0.0, y0);
  const double t_end = flow.time_at(60, 0.0);
  std::vector<double> times(400);
  for (size_t i = 0; i < times.size(); ++i) times[i] = t_end * static_cast<double>(i + 1) / 400.0;
  Recorder rec;
  flow.run_to(t_end, times.data(), static_cast<int>(times.size()), &rec);
  CHECK(rec.t.size() == times.size() && flow.t() == t_end && flow.backend() == std::string("cvode-") + method_name(method));
  double worst = 0.0;
  for (size_t i = 0; i < rec.t.size(); ++i)
    worst = std::max({worst, std::fabs(rec.x[i] - osc.x(rec.t[i])), std::fabs(rec.v[i] - osc.v(rec.t[i]))});
  *stats = flow.stats();
  return worst;
}

// The dof-1 model with backlash at unit stiffness, c = 0.1, Pm = 0.1, Pa = 0.3, W = 1.3: on a fixed
// branch the equation is linear with constant coefficients, solved here in closed form.
ModelParams impact_params() { return fixtures::one_dof(0.1, 0.1, 0.3, 0.0, 1.3); }

// Drive contact: w'' + c w' + (w - 1) = Pm + Pa cos(W t) from (w0, v0) at t = 0; returns w and
// sets *v to w'.
double drive_w(const ModelParams& p, double w0, double v0, double t, double* v = nullptr) {
  const double c = p.c33, W = p.Omega, D = (1 - W * W) * (1 - W * W) + c * W * c * W;
  const double A = p.Pa * (1 - W * W) / D, B = p.Pa * c * W / D, wd = std::sqrt(1 - c * c / 4);
  const double C1 = (w0 - 1 - p.Pm) - A, C2 = (v0 - B * W + 0.5 * c * C1) / wd;
  const double e = std::exp(-0.5 * c * t), cs = std::cos(wd * t), sn = std::sin(wd * t);
  if (v)
    *v = W * (-A * std::sin(W * t) + B * std::cos(W * t)) +
         e * (-0.5 * c * (C1 * cs + C2 * sn) + wd * (C2 * cs - C1 * sn));
  return 1 + p.Pm + A * std::cos(W * t) + B * std::sin(W * t) + e * (C1 * cs + C2 * sn);
}

// Separated: w'' + c w' = Pm + Pa cos(W t) from (w0, v0) at t0, integrated twice by hand:
// v = Pm/c + Pa (c cos + W sin)/(c^2 + W^2) + K e^{-c t}.
double free_w(const ModelParams& p, double t0, double w0, double v0, double t) {
  const double c = p.c33, W = p.Omega, E = c * c + W * W;
  auto vp = [&](double s) { return p.Pm / c + p.Pa * (c * std::cos(W * s) + W * std::sin(W * s)) / E; };
  // Antiderivative of the particular velocity.
  auto wp = [&](double s) { return p.Pm / c * s + p.Pa * (c * std::sin(W * s) / W - std::cos(W * s)) / E; };
  const double K = (v0 - vp(t0)) * std::exp(c * t0);
  return w0 + wp(t) - wp(t0) + K / c * (std::exp(-c * t0) - std::exp(-c * t));
}

// First t in (a, b] where g changes sign, scanning in steps of h and bisecting to the last bit.
template <class G>
double first_root(G g, double a, double b, double h) {
  double lo = a, glo = g(a);
  for (double hi = a + h; hi <= b; lo = hi, hi += h) {
    const double ghi = g(hi);
    if ((glo > 0) != (ghi > 0)) {
      for (int i = 0; i < 200 && hi - lo > 0; ++i) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        ((g(mid) > 0) == (glo > 0) ? lo : hi) = mid;
      }
      return 0.5 * (lo + hi);
    }
    glo = ghi;
  }
  return NAN;
}

// Runs `call` with file descriptor 2 redirected to a temporary file; returns what was written.
template <class F>
std::string stderr_of(F call) {
  std::fflush(stderr);
  FILE* tmp = std::tmpfile();
  const int saved = dup(2);
  dup2(fileno(tmp), 2);
  try {
    call();
  } catch (...) {
    std::fflush(stderr);
    dup2(saved, 2);
    close(saved);
    throw;
  }
  std::fflush(stderr);
  dup2(saved, 2);
  close(saved);
  std::string out;
  std::rewind(tmp);
  for (int ch; (ch = std::fgetc(tmp)) != EOF;) out.push_back(static_cast<char>(ch));
  std::fclose(tmp);
  return out;
}

}  // namespace

TEST("Adams and BDF through Flow match the linear model's closed form, error following the tolerance") {
  for (Method method : {Method::adams, Method::bdf}) {
    double prev = 0.0;
    for (double rtol : {1e-6, 1e-8, 1e-10}) {
      IntegratorStats s;
      const double e = closed_form_error(method, rtol, &s);
      std::printf("  %s rtol %.0e: max error %.2e (%.2f rtol), %ld steps, %ld Jacobians\n", method_name(method), rtol,
                  e, e / rtol, s.steps, s.jac_evals);
      // A global error over 60 periods from a local tolerance: measured 15-30 rtol (Adams) and
      // 30-110 rtol (BDF, order 5 at most).
      CHECK(e < 300.0 * rtol);
      if (prev > 0.0) CHECK(e < prev / 5.0);  // 100x tighter: at least 5x smaller
      prev = e;
      CHECK(s.jac_evals > 0);  // Newton with the analytic Jacobian, both families
    }
  }
}

TEST("crossings of w3 = +1 and -1 are located where the closed form of each branch crosses") {
  const ModelParams p = impact_params();
  const Model m(p, Stiffness::constant(1.0));
  int back_hits = 0;
  // From 1.5 the free flight returns to the drive flank; from 3.5 it reaches the back flank.
  for (double w0 : {1.5, 3.5}) {
    const double v0 = 0.0;  // drive contact, swinging back into the gap
    // Closed form: the drive branch leaves w3 = 1 at t1; the free flight then reaches w3 = -1 or
    // returns to w3 = 1 at t2.
    const double t1 = first_root([&](double t) { return drive_w(p, w0, v0, t) - 1.0; }, 0.0, 20.0, 1e-3);
    double v1 = 0.0;
    drive_w(p, w0, v0, t1, &v1);
    const double t2 = first_root(
        [&](double t) {
          const double w = free_w(p, t1, 1.0, v1, t);
          return (w - 1.0) * (w + 1.0) < 0 ? -1.0 : 1.0;  // inside the gap: negative
        },
        t1 + 1e-6, t1 + 50.0, 1e-3);
    const double w2 = free_w(p, t1, 1.0, v1, t2);
    CHECK(std::isfinite(t1) && std::isfinite(t2) && v1 < 0.0);

    // The backend, as Flow drives it: roots watched in the branch-changing direction only.
    const IntegratorOptions o = fixtures::tight();
    HybridSystem sys;
    sys.bind(&m, 0);
    sys.mode = kDriveContact;
    CvodeIntegrator integ(o);
    integ.bind(&sys);
    static const int drive[2] = {-1, 0}, separated[2] = {1, -1};
    integ.set_root_directions(drive);
    const double y0[2] = {w0, v0};
    integ.restart(0.0, y0);
    const Advance a = integ.advance(100.0, 100.0);
    CHECK(a.kind == Advance::root && a.root_index == 0 && a.root_dir == -1);
    CHECK_CLOSE(a.t, t1, 0.0, 1e-10);
    CHECK_CLOSE(integ.y()[0], 1.0, 0.0, 1e-11);
    sys.mode = kSeparated;
    integ.set_root_directions(separated);
    integ.restart(a.t, integ.y());
    const Advance b = integ.advance(100.0, 100.0);
    CHECK(b.kind == Advance::root && b.root_index == (w2 > 0 ? 0 : 1));
    CHECK_CLOSE(b.t, t2, 0.0, 1e-8);
    std::printf("  crossings at %.12f, %.12f (w3 = %+.0f); errors %.1e, %.1e\n", a.t, b.t, w2, a.t - t1, b.t - t2);

    // Flow switches the branch there: just before t1 still in drive contact, just after separated.
    Flow flow(o);
    flow.set_model(m, 0);
    flow.reset(0.0, y0);
    flow.run_to(t1 - 1e-6);
    CHECK(flow.mode() == kDriveContact && flow.impacts() == 0);
    flow.run_to(t1 + 1e-6);
    CHECK(flow.mode() == kSeparated && flow.impacts() == 1);
    flow.run_to(t2 - 1e-6);
    CHECK(flow.mode() == kSeparated && flow.impacts() == 1);
    flow.run_to(t2 + 1e-6);
    CHECK(flow.mode() == (w2 > 0 ? kDriveContact : kBackContact) && flow.impacts() == 2);
    back_hits += w2 < 0;
  }
  CHECK(back_hits == 1);
}

TEST("max_steps gives a SolverError with CV_TOO_MUCH_WORK and its flag, nothing on stderr") {
  const Model m = fixtures::torsional(1.3);
  IntegratorOptions o;
  o.max_steps = 3;
  Flow flow(o);
  flow.set_model(m, 0);
  const double y0[2] = {1.2, 0.0};
  flow.reset(0.0, y0);
  int flag = 0;
  std::string message;
  const std::string err = stderr_of([&] {
    try {
      flow.run_to(flow.time_at(10, 0.0));
    } catch (const SolverError& e) {
      flag = e.flag();
      message = e.what();
    }
  });
  std::printf("  message: %s\n", message.c_str());
  CHECK(flag == -1);  // CV_TOO_MUCH_WORK
  CHECK(message.find("CV_TOO_MUCH_WORK") != std::string::npos);
  CHECK(std::string(CvodeIntegrator::flag_name(flag)) == "CV_TOO_MUCH_WORK");
  if (!err.empty()) std::printf("  stderr during the failing call: %s\n", err.c_str());
  CHECK(err.empty());
  // The same with BDF.
  o.method = Method::bdf;
  Flow bdf(o);
  bdf.set_model(m, 0);
  bdf.reset(0.0, y0);
  flag = 0;
  const std::string err2 = stderr_of([&] {
    try {
      bdf.run_to(bdf.time_at(10, 0.0));
    } catch (const SolverError& e) {
      flag = e.flag();
    }
  });
  CHECK(flag == -1 && err2.empty());
}

TEST("an output time behind the solver is a SolverError, not a SUNDIALS message on stderr") {
  const Model m = fixtures::torsional(1.3);
  HybridSystem sys;
  sys.bind(&m, 0);
  sys.mode = kDriveContact;
  IntegratorOptions o;
  CvodeIntegrator integ(o);
  integ.bind(&sys);
  static const int drive[2] = {-1, 0};
  integ.set_root_directions(drive);
  const double y0[2] = {1.2, 0.0};
  integ.restart(0.0, y0);
  integ.advance(2.0, 2.0);
  bool thrown = false;
  std::string message;
  const std::string err = stderr_of([&] {
    try {
      integ.advance(0.5, 1.0);  // t_stop behind t = 2: CVODE's CV_ILL_INPUT
    } catch (const SolverError& e) {
      thrown = true;
      message = e.what();
    }
  });
  std::printf("  message: %s\n", message.c_str());
  CHECK(thrown);
  if (!err.empty()) std::printf("  stderr during the failing call: %s\n", err.c_str());
  CHECK(err.empty());
}

TEST("invalid options are rejected by the constructor, naming the option") {
  IntegratorOptions o;
  o.rtol = -1.0;
  CHECK_THROWS_WITH(CvodeIntegrator{o}, InvalidArgument, "rtol");
  o = IntegratorOptions{};
  o.atol = NAN;
  CHECK_THROWS_WITH(CvodeIntegrator{o}, InvalidArgument, "atol");
  o = IntegratorOptions{};
  o.max_steps = 0;
  CHECK_THROWS_WITH(Flow{o}, InvalidArgument, "max_steps");
}

GEARCORE_TEST_MAIN()
