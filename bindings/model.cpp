// Binding of the nondimensional model (gearcore.Model builds it from keyword arguments).
#include "pybind.hpp"

#include <cmath>

#include "gearcore/common/errors.hpp"
#include "gearcore/model/model.hpp"

namespace gearcore_bindings {

using gearcore::Model;
using gearcore::ModelParams;
using gearcore::Stiffness;
using gearcore::TrainHarmonic;
using gearcore::TrainMesh;
using gearcore::TrainParams;

void register_model(py::module_& m) {
  using P = ModelParams;
  readwrite(py::class_<P>(m, "ModelParams"), "c11", &P::c11, "c22", &P::c22, "c33", &P::c33, "k11", &P::k11,
            "k22", &P::k22, "mass_ratio1", &P::mass_ratio1, "mass_ratio2", &P::mass_ratio2, "Pm", &P::Pm,
            "Pa", &P::Pa, "Ea", &P::Ea, "Omega", &P::Omega, "dof", &P::dof, "backlash", &P::backlash)
      .def(py::init<>());

  readwrite(py::class_<TrainMesh>(m, "TrainMesh"), "coordinate", &TrainMesh::coordinate, "damping",
            &TrainMesh::damping, "half_backlash", &TrainMesh::half_backlash, "backlash", &TrainMesh::backlash,
            "harmonic", &TrainMesh::harmonic, "phase", &TrainMesh::phase, "gain", &TrainMesh::gain)
      .def(py::init<>());
  readwrite(py::class_<TrainHarmonic>(m, "TrainHarmonic"), "order", &TrainHarmonic::order, "cos", &TrainHarmonic::cos,
            "sin", &TrainHarmonic::sin)
      .def(py::init<>());
  readwrite(py::class_<TrainParams>(m, "TrainParams"), "n", &TrainParams::n, "A", &TrainParams::A, "B", &TrainParams::B,
            "f0", &TrainParams::f0, "forcing", &TrainParams::forcing, "meshes", &TrainParams::meshes, "Omega",
            &TrainParams::Omega)
      .def(py::init<>());

  py::class_<Model>(m, "Model")
      .def(py::init<const ModelParams&, Stiffness>(), py::arg("params"), py::arg("stiffness"))
      .def(py::init<const TrainParams&, std::vector<Stiffness>>(), py::arg("params"), py::arg("stiffness"))
      .def_property_readonly("is_train", &Model::is_train)
      .def_property_readonly("n_meshes", &Model::n_meshes)
      .def_property_readonly("n_pieces", &Model::n_pieces)
      .def(
          "rhs_at",
          [](const Model& model, double tau, const py::object& y) {
            // The branches from the state and every mesh's stiffness at tau: the right-hand side a
            // pure-Python reference evaluates the same way.
            std::vector<double> yv = as_vector(y, "y");
            if (static_cast<int>(yv.size()) != model.dim()) throw gearcore::InvalidArgument("y must have dim components");
            const double ph = model.params().Omega * tau / Model::kTwoPi;
            const long period = static_cast<long>(std::floor(ph));
            double phase = model.params().Omega * tau - Model::kTwoPi * static_cast<double>(period);
            if (phase < 0.0) phase = 0.0;
            double kb[gearcore::kMaxMeshes];
            model.kbars(tau, period, model.piece_at(phase), kb);
            std::vector<double> dy(yv.size());
            model.rhs(tau, yv.data(), dy.data(), model.mode_from_state(yv.data()), kb);
            return to_numpy(std::move(dy), {model.dim()});
          },
          py::arg("tau"), py::arg("y"))
      .def_property_readonly("dim", &Model::dim)
      .def_property_readonly("period", &Model::period)
      .def_property_readonly("jacobian_trace", &Model::jacobian_trace)
      .def(
          "rhs",
          [](const Model& model, double tau, const py::object& y, int mode, double kbar) {
            std::vector<double> yv = as_vector(y, "y");
            if (static_cast<int>(yv.size()) != model.dim()) throw gearcore::InvalidArgument("y must have 2*dof components");
            if (model.n_meshes() != 1) throw gearcore::InvalidArgument("kbar: a train of meshes takes rhs_at(tau, y)");
            std::vector<double> dy(yv.size());
            model.rhs(tau, yv.data(), dy.data(), mode, kbar);
            return to_numpy(std::move(dy), {model.dim()});
          },
          py::arg("tau"), py::arg("y"), py::arg("mode"), py::arg("kbar"))
      .def(
          "jacobian",
          [](const Model& model, int mode, double kbar) {
            if (model.n_meshes() != 1) throw gearcore::InvalidArgument("kbar: a train of meshes has one per mesh");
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
