// Binding of simulate(): take the options, release the GIL for the integration, hand back numpy
// arrays. Ctrl-C is polled while the C++ code runs.
#include "pybind.hpp"

#include "gearcore/common/errors.hpp"
#include "gearcore/integrate/simulation.hpp"

namespace gearcore_bindings {

using namespace gearcore;

void register_simulate(py::module_& m) {
  m.def(
      "simulate",
      [](const Model& model, const SimulationOptions& o) {
        SimulationResult r = without_gil([&](Interrupt* interrupt) { return simulate(model, o, interrupt); });
        const py::ssize_t n = r.dim, ns = r.nsamples, np = r.npoincare;
        return py::dict("t"_a = to_numpy(std::move(r.t), {ns}), "y"_a = to_numpy(std::move(r.y), {ns, n}),
                        // One column per mesh for a train; the paper's pair keeps 1-D arrays.
                        "force"_a = r.meshes == 1 ? to_numpy(std::move(r.force), {ns})
                                                  : to_numpy(std::move(r.force), {ns, static_cast<py::ssize_t>(r.meshes)}),
                        "contact"_a = r.meshes == 1 ? to_numpy(std::move(r.contact), {ns})
                                                    : to_numpy(std::move(r.contact), {ns, static_cast<py::ssize_t>(r.meshes)}),
                        "poincare"_a = to_numpy(std::move(r.poincare), {np, n}),
                        "y_final"_a = to_numpy(std::move(r.y_final), {n}),
                        "status"_a = static_cast<int>(r.status), "message"_a = r.message,
                        "impacts"_a = r.impacts, "stops"_a = r.stops, "steps"_a = r.stats.steps,
                        "rhs_evals"_a = r.stats.rhs_evals, "jac_evals"_a = r.stats.jac_evals,
                        "restarts"_a = r.stats.restarts, "backend"_a = r.backend);
      },
      py::arg("model"), py::arg("options"));
  m.def("default_initial_state", [](const Model& model) { return default_initial_state(model); });
}

}  // namespace gearcore_bindings
