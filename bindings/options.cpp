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
  py::class_<IntegratorOptions>(m, "IntegratorOptions")
      .def(py::init<>())
      .def_property(
          "method", [](const IntegratorOptions& o) { return std::string(method_name(o.method)); },
          [](IntegratorOptions& o, const std::string& name) { o.method = method_from_name(name); })
      .def_readwrite("rtol", &IntegratorOptions::rtol)
      .def_readwrite("atol", &IntegratorOptions::atol)
      .def_readwrite("max_steps", &IntegratorOptions::max_steps)
      .def_readwrite("max_step", &IntegratorOptions::max_step)
      .def_readwrite("bound", &IntegratorOptions::bound)
      .def_readwrite("propagator_intervals", &IntegratorOptions::propagator_intervals)
      .def_readwrite("propagator_degree", &IntegratorOptions::propagator_degree)
      .def_readwrite("propagator_fallback", &IntegratorOptions::propagator_fallback)
      .def("validate", [](const IntegratorOptions& o) { validate(o); });

  analysis_options<SimulationOptions>(m, "SimulationOptions")
      .def_readwrite("transient", &SimulationOptions::transient)
      .def_readwrite("periods", &SimulationOptions::periods)
      .def_readwrite("samples_per_period", &SimulationOptions::samples_per_period);

  analysis_options<LyapunovOptions>(m, "LyapunovOptions")
      .def_readwrite("transient", &LyapunovOptions::transient)
      .def_readwrite("periods", &LyapunovOptions::periods)
      .def_readwrite("renormalize", &LyapunovOptions::renormalize)
      .def_readwrite("nexp", &LyapunovOptions::nexp)
      .def_readwrite("blocks", &LyapunovOptions::blocks);

  analysis_options<FloquetOptions>(m, "FloquetOptions")
      .def_readwrite("n", &FloquetOptions::n)
      .def_readwrite("transient", &FloquetOptions::transient)
      .def_readwrite("tol", &FloquetOptions::tol)
      .def_readwrite("max_iter", &FloquetOptions::max_iter)
      .def_readwrite("imag_tol", &FloquetOptions::imag_tol);

  analysis_options<SweepOptions>(m, "SweepOptions")
      .def_readwrite("transient", &SweepOptions::transient)
      .def_readwrite("samples", &SweepOptions::samples)
      .def_readwrite("max_period", &SweepOptions::max_period)
      .def_readwrite("period_tol", &SweepOptions::period_tol)
      .def_readwrite("range_samples", &SweepOptions::range_samples)
      .def_readwrite("continuation", &SweepOptions::continuation)
      .def_readwrite("order", &SweepOptions::order)
      .def_readwrite("threads", &SweepOptions::threads)
      .def_readwrite("lyapunov", &SweepOptions::lyapunov)
      .def_readwrite("lyapunov_periods", &SweepOptions::lyapunov_periods)
      .def_readwrite("lyapunov_renormalize", &SweepOptions::lyapunov_renormalize)
      .def_readwrite("floquet", &SweepOptions::floquet)
      .def_readwrite("floquet_options", &SweepOptions::floquet_options);
}

}  // namespace gearcore_bindings
