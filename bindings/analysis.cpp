// Bindings of the chaos and stability analyses (Lyapunov spectrum, Floquet shooting, bifurcation
// sweeps): take the option structs (bindings/options.cpp), release the GIL for the C++ work,
// return dicts of numpy arrays. The C++ side validates the options (InvalidArgument).
#include "pybind.hpp"

#include <pybind11/complex.h>

#include <complex>

#include "gearcore/common/errors.hpp"
#include "gearcore/analysis/floquet.hpp"
#include "gearcore/analysis/lyapunov.hpp"
#include "gearcore/analysis/sweep.hpp"

namespace gearcore_bindings {

using namespace gearcore;

namespace {

// A column-major n x n matrix as a (row, col) numpy array.
py::array_t<double> matrix(const std::vector<double>& colmajor, int n) {
  py::array_t<double> out({n, n});
  auto a = out.mutable_unchecked<2>();
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) a(r, c) = colmajor[static_cast<size_t>(r + n * c)];
  return out;
}

py::array_t<std::complex<double>> complex_array(const std::vector<std::complex<double>>& v) {
  py::array_t<std::complex<double>> out(static_cast<py::ssize_t>(v.size()));
  auto a = out.mutable_unchecked<1>();
  for (size_t i = 0; i < v.size(); ++i) a(static_cast<py::ssize_t>(i)) = v[i];
  return out;
}

py::dict floquet_dict(const FloquetResult& r, int n) {
  return py::dict("orbit"_a = py::array_t<double>(static_cast<py::ssize_t>(r.orbit.size()), r.orbit.data()),
                  "multipliers"_a = complex_array(r.multipliers), "monodromy"_a = matrix(r.monodromy, n),
                  "max_modulus"_a = r.max_modulus, "stable"_a = r.stable, "n_unstable"_a = r.n_unstable,
                  "bifurcation"_a = std::string(bifurcation_name(r.bifurcation)), "converged"_a = r.converged,
                  "residual"_a = r.residual, "iterations"_a = r.iterations, "guess"_a = r.guess,
                  "message"_a = r.message, "impacts"_a = r.impacts, "status"_a = r.status);
}

}  // namespace

void register_analysis(py::module_& m) {
  m.def(
      "lyapunov",
      [](const Model& model, const LyapunovOptions& o) {
        LyapunovResult r = without_gil([&](Interrupt* interrupt) { return lyapunov(model, o, interrupt); });
        const auto m_ = static_cast<py::ssize_t>(r.nexp), nr = static_cast<py::ssize_t>(r.nrenorm);
        return py::dict("exponents"_a = to_numpy(std::move(r.exponents), {m_}),
                        "error"_a = to_numpy(std::move(r.error), {m_}),
                        "running"_a = to_numpy(std::move(r.running), {nr, m_}),
                        "running_time"_a = to_numpy(std::move(r.running_time), {nr}), "sum"_a = r.sum,
                        "trace"_a = r.trace, "time"_a = r.time,
                        "y_final"_a = to_numpy(std::move(r.y_final), {static_cast<py::ssize_t>(model.dim())}),
                        "impacts"_a = r.impacts, "steps"_a = r.stats.steps, "rhs_evals"_a = r.stats.rhs_evals);
      },
      py::arg("model"), py::arg("options"));

  m.def(
      "floquet",
      [](const Model& model, const FloquetOptions& o) {
        const FloquetResult r = without_gil([&](Interrupt* interrupt) { return floquet(model, o, interrupt); });
        return floquet_dict(r, model.dim());
      },
      py::arg("model"), py::arg("options"));

  m.def(
      "stroboscopic_map",
      [](const Model& model, const py::object& x, int n, const IntegratorOptions& io) {
        const std::vector<double> xv = as_vector(x, "x");
        if (static_cast<int>(xv.size()) != model.dim()) throw InvalidArgument("x must have 2*dof components");
        validate(io);
        std::vector<double> image, jac;
        without_gil([&](Interrupt* interrupt) {
          Flow flow(io);
          flow.set_interrupt(interrupt);
          stroboscopic_map(model, xv.data(), n, flow, image, jac);
          return 0;
        });
        const int d = model.dim();
        return py::make_tuple(to_numpy(std::move(image), {d}), matrix(jac, d));
      },
      py::arg("model"), py::arg("x"), py::arg("n"), py::arg("integrator"));

  m.def(
      "sweep",
      [](const py::list& models, const SweepOptions& o, const py::object& progress) {
        // Hold references: the models must outlive the GIL-free part.
        std::vector<py::object> keep;
        std::vector<const Model*> ms;
        for (const py::handle& h : models) {
          keep.push_back(py::reinterpret_borrow<py::object>(h));
          ms.push_back(&h.cast<const Model&>());
        }
        SweepResult r;
        PythonProgress reporter(progress);
        {
          py::gil_scoped_release release;
          Interrupt interrupt = reporter.interrupt();
          r = sweep(ms, o, &interrupt, reporter.callback());
        }
        reporter.rethrow();
        const auto N = static_cast<py::ssize_t>(r.points.size());
        const int n = ms.front()->dim();
        const auto S = static_cast<py::ssize_t>(o.samples);
        py::array_t<double> poincare({N, S, static_cast<py::ssize_t>(n)});
        py::array_t<double> y_final({N, static_cast<py::ssize_t>(n)});
        py::array_t<int> period(N), regime(N), status(N);
        py::array_t<long> impacts(N);
        py::array_t<double> distance(N), size(N), lyapunov(N), lyapunov_error(N);
        auto P = poincare.mutable_unchecked<3>();
        auto Y = y_final.mutable_unchecked<2>();
        auto per = period.mutable_unchecked<1>();
        auto reg = regime.mutable_unchecked<1>();
        auto st = status.mutable_unchecked<1>();
        auto imp = impacts.mutable_unchecked<1>();
        auto dist = distance.mutable_unchecked<1>();
        auto sz = size.mutable_unchecked<1>();
        auto ly = lyapunov.mutable_unchecked<1>();
        auto le = lyapunov_error.mutable_unchecked<1>();
        py::list reason, method;
        const double nan = std::numeric_limits<double>::quiet_NaN();
        for (py::ssize_t i = 0; i < N; ++i) {
          const SweepPoint& p = r.points[static_cast<size_t>(i)];
          for (py::ssize_t k = 0; k < S; ++k)
            for (int j = 0; j < n; ++j) P(i, k, j) = p.poincare[static_cast<size_t>(k * n + j)];
          for (int j = 0; j < n; ++j) Y(i, j) = p.y_final.empty() ? nan : p.y_final[static_cast<size_t>(j)];
          per(i) = p.period;
          reg(i) = static_cast<int>(p.regime);
          st(i) = static_cast<int>(p.status);
          imp(i) = p.impacts;
          dist(i) = p.status == PointStatus::ok ? p.period_distance : nan;
          sz(i) = p.status == PointStatus::ok ? p.size : nan;
          ly(i) = p.lyapunov;
          le(i) = p.lyapunov_error;
          reason.append(p.reason);
          method.append(p.method);
        }
        py::dict d("poincare"_a = poincare, "y_final"_a = y_final, "period"_a = period, "regime"_a = regime,
                   "status"_a = status, "reason"_a = reason, "method"_a = method, "impacts"_a = impacts,
                   "period_distance"_a = distance, "size"_a = size, "lyapunov"_a = lyapunov,
                   "lyapunov_error"_a = lyapunov_error, "threads"_a = r.threads);
        if (o.floquet) {
          py::list fl;
          for (const SweepPoint& p : r.points) {
            py::dict f = floquet_dict(p.floquet, n);
            f["seed"] = p.floquet_seed;
            fl.append(f);
          }
          d["floquet"] = fl;
        }
        return d;
      },
      py::arg("models"), py::arg("options"), py::arg("progress") = py::none());
}

}  // namespace gearcore_bindings
