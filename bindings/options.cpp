// Bindings of the option structs (integrator, simulation, Lyapunov, Floquet, sweep): plain fields
// as attributes, so the Python API fills one struct and hands it over; validated in C++ only.
#include "pybind.hpp"

#include "gearcore/analysis/floquet.hpp"
#include "gearcore/analysis/lyapunov.hpp"
#include "gearcore/analysis/sweep.hpp"
#include "gearcore/common/errors.hpp"
#include "gearcore/integrate/simulation.hpp"

namespace gearcore_bindings {

using namespace gearcore;

namespace {

// A std::vector<double> field as a property taking any 1-D float sequence (or None for empty).
template <class T>
void vector_field(py::class_<T>& c, const char* name, std::vector<double> T::*field) {
  c.def_property(
      name, [field](const T& o) { return o.*field; },
      [field, name](T& o, const py::object& v) { o.*field = v.is_none() ? std::vector<double>{} : as_vector(v, name); });
}

// An analysis's option struct as a Python class: default-constructed, with the two fields every
// analysis has (its integrator settings and the start state y0); the caller adds its own fields.
template <class T>
py::class_<T> analysis_options(py::module_& m, const char* name) {
  py::class_<T> c(m, name);
  c.def(py::init<>()).def_readwrite("integrator", &T::integrator);
  vector_field(c, "y0", &T::y0);
  return c;
}

}  // namespace

void register_options(py::module_& m) {
  using IO = IntegratorOptions;
  readwrite(py::class_<IO>(m, "IntegratorOptions"), "rtol", &IO::rtol, "atol", &IO::atol, "max_steps", &IO::max_steps,
            "max_step", &IO::max_step, "bound", &IO::bound, "propagator_intervals", &IO::propagator_intervals,
            "propagator_degree", &IO::propagator_degree, "propagator_fallback", &IO::propagator_fallback)
      .def(py::init<>())
      .def_property(
          "method", [](const IO& o) { return std::string(method_name(o.method)); },
          [](IO& o, const std::string& name) { o.method = method_from_name(name); })
      .def("validate", [](const IO& o) { validate(o); });

  using SO = SimulationOptions;
  readwrite(analysis_options<SO>(m, "SimulationOptions"), "transient", &SO::transient, "periods", &SO::periods,
            "samples_per_period", &SO::samples_per_period);

  using LO = LyapunovOptions;
  readwrite(analysis_options<LO>(m, "LyapunovOptions"), "transient", &LO::transient, "periods", &LO::periods,
            "renormalize", &LO::renormalize, "nexp", &LO::nexp, "blocks", &LO::blocks);

  using FO = FloquetOptions;
  readwrite(analysis_options<FO>(m, "FloquetOptions"), "n", &FO::n, "transient", &FO::transient, "tol", &FO::tol,
            "max_iter", &FO::max_iter, "imag_tol", &FO::imag_tol);

  using WO = SweepOptions;
  readwrite(analysis_options<WO>(m, "SweepOptions"), "transient", &WO::transient, "samples", &WO::samples,
            "max_period", &WO::max_period, "period_tol", &WO::period_tol, "range_samples", &WO::range_samples,
            "continuation", &WO::continuation, "order", &WO::order, "threads", &WO::threads,
            "lyapunov", &WO::lyapunov, "lyapunov_periods", &WO::lyapunov_periods,
            "lyapunov_renormalize", &WO::lyapunov_renormalize, "floquet", &WO::floquet,
            "floquet_options", &WO::floquet_options);
}

}  // namespace gearcore_bindings
