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

  py::class_<SimulationOptions> sim(m, "SimulationOptions");
  sim.def(py::init<>())
      .def_readwrite("transient", &SimulationOptions::transient)
      .def_readwrite("periods", &SimulationOptions::periods)
      .def_readwrite("samples_per_period", &SimulationOptions::samples_per_period)
      .def_readwrite("integrator", &SimulationOptions::integrator);
  vector_field(sim, "y0", &SimulationOptions::y0);

  py::class_<LyapunovOptions> lyap(m, "LyapunovOptions");
  lyap.def(py::init<>())
      .def_readwrite("transient", &LyapunovOptions::transient)
      .def_readwrite("periods", &LyapunovOptions::periods)
      .def_readwrite("renormalize", &LyapunovOptions::renormalize)
      .def_readwrite("nexp", &LyapunovOptions::nexp)
      .def_readwrite("blocks", &LyapunovOptions::blocks)
      .def_readwrite("integrator", &LyapunovOptions::integrator);
  vector_field(lyap, "y0", &LyapunovOptions::y0);

  py::class_<FloquetOptions> floq(m, "FloquetOptions");
  floq.def(py::init<>())
      .def_readwrite("n", &FloquetOptions::n)
      .def_readwrite("transient", &FloquetOptions::transient)
      .def_readwrite("tol", &FloquetOptions::tol)
      .def_readwrite("max_iter", &FloquetOptions::max_iter)
      .def_readwrite("imag_tol", &FloquetOptions::imag_tol)
      .def_readwrite("integrator", &FloquetOptions::integrator);
  vector_field(floq, "y0", &FloquetOptions::y0);

  py::class_<SweepOptions> sw(m, "SweepOptions");
  sw.def(py::init<>())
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
      .def_readwrite("floquet_options", &SweepOptions::floquet_options)
      .def_readwrite("integrator", &SweepOptions::integrator);
  vector_field(sw, "y0", &SweepOptions::y0);
}

}  // namespace gearcore_bindings
