// Binding of the nondimensional model (gearcore.Model builds it from keyword arguments).
#include "pybind.hpp"

#include "gearcore/common/errors.hpp"
#include "gearcore/model/model.hpp"

namespace gearcore_bindings {

using gearcore::Model;
using gearcore::ModelParams;
using gearcore::Stiffness;

void register_model(py::module_& m) {
  using P = ModelParams;
  readwrite(py::class_<P>(m, "ModelParams"), "c11", &P::c11, "c22", &P::c22, "c33", &P::c33, "k11", &P::k11,
            "k22", &P::k22, "mass_ratio1", &P::mass_ratio1, "mass_ratio2", &P::mass_ratio2, "Pm", &P::Pm,
            "Pa", &P::Pa, "Ea", &P::Ea, "Omega", &P::Omega, "dof", &P::dof, "backlash", &P::backlash)
      .def(py::init<>());

  py::class_<Model>(m, "Model")
      .def(py::init<const ModelParams&, Stiffness>(), py::arg("params"), py::arg("stiffness"))
      .def_property_readonly("dim", &Model::dim)
      .def_property_readonly("period", &Model::period)
      .def_property_readonly("jacobian_trace", &Model::jacobian_trace)
      .def(
          "rhs",
          [](const Model& model, double tau, const py::object& y, int mode, double kbar) {
            std::vector<double> yv = as_vector(y, "y");
            if (static_cast<int>(yv.size()) != model.dim()) throw gearcore::InvalidArgument("y must have 2*dof components");
            std::vector<double> dy(yv.size());
            model.rhs(tau, yv.data(), dy.data(), mode, kbar);
            return to_numpy(std::move(dy), {model.dim()});
          },
          py::arg("tau"), py::arg("y"), py::arg("mode"), py::arg("kbar"))
      .def(
          "jacobian",
          [](const Model& model, int mode, double kbar) {
            const int n = model.dim();
            std::vector<double> J(static_cast<size_t>(n * n));
            model.jacobian(J.data(), mode, kbar);
            // Column-major storage read as the transpose: return a (row, col) array.
            py::array_t<double> out({n, n});
            auto a = out.mutable_unchecked<2>();
            for (int r = 0; r < n; ++r)
              for (int c = 0; c < n; ++c) a(r, c) = J[static_cast<size_t>(r + n * c)];
            return out;
          },
          py::arg("mode"), py::arg("kbar"));
}

}  // namespace gearcore_bindings
