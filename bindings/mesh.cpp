// Binding of the gear geometry, tooth compliance, mesh stiffness and ISO 6336 modules (the Python
// API is gearcore.gear: Gear, GearPair, mesh_stiffness, iso6336_stiffness).
#include "pybind.hpp"

#include <string>
#include <vector>

#include "gearcore/common/errors.hpp"
#include "gearcore/geometry/gear_geometry.hpp"
#include "gearcore/mesh/iso6336.hpp"
#include "gearcore/mesh/mesh_stiffness.hpp"
#include "gearcore/mesh/tooth_stiffness.hpp"

namespace gearcore_bindings {

namespace {

using gearcore::GearGeometry;
using gearcore::GearPair;
using gearcore::GearSpec;

template <class T>
T field(const py::dict& d, const char* key) {
  if (!d.contains(key)) throw gearcore::InvalidArgument(std::string(key) + ": missing from the gear data");
  try {
    return d[key].cast<T>();
  } catch (const py::cast_error&) {
    throw gearcore::InvalidArgument(std::string(key) + ": has the wrong type");
  }
}

// The gear data as gearcore.Gear.spec() writes it (SI units, pressure angle in rad).
GearSpec to_spec(const py::dict& d) {
  GearSpec s;
  s.teeth = field<int>(d, "teeth");
  s.module = field<double>(d, "module");
  s.pressure_angle = field<double>(d, "pressure_angle");
  s.addendum_coefficient = field<double>(d, "addendum_coefficient");
  s.clearance_coefficient = field<double>(d, "clearance_coefficient");
  s.profile_shift = field<double>(d, "profile_shift");
  s.face_width = field<double>(d, "face_width");
  s.bore_radius = field<double>(d, "bore_radius");
  s.youngs_modulus = field<double>(d, "youngs_modulus");
  s.poisson_ratio = field<double>(d, "poisson_ratio");
  return s;
}

py::dict geometry_dict(const GearGeometry& g) {
  return py::dict("pitch_radius"_a = g.pitch_radius(), "base_radius"_a = g.base_radius(),
                  "tip_radius"_a = g.tip_radius(), "root_radius"_a = g.root_radius(),
                  "form_radius"_a = g.form_radius(), "cutter_tip_radius"_a = g.cutter_tip_radius(),
                  "half_angle_base"_a = g.half_angle_base(), "root_half_angle"_a = g.root_half_angle(),
                  "fillet_a1"_a = g.fillet_a1(), "fillet_b1"_a = g.fillet_b1(), "tau_form"_a = g.tau_form(),
                  "form_roll"_a = g.form_roll(), "tip_roll"_a = g.tip_roll());
}

py::array_t<double> vec(std::vector<double>&& v) {
  const auto n = static_cast<py::ssize_t>(v.size());
  return to_numpy(std::move(v), {n});
}

}  // namespace

void register_mesh(py::module_& m) {
  m.def(
      "gear_geometry", [](const py::dict& gear) { return geometry_dict(GearGeometry(to_spec(gear))); },
      py::arg("gear"), "Derived radii (m) and angles (rad) of one gear; raises ValueError on bad data.");

  m.def(
      "gear_pair_geometry",
      [](const py::dict& pinion, const py::dict& gear, double centre_distance) {
        const GearPair pair(to_spec(pinion), to_spec(gear), centre_distance);
        return py::dict("centre_distance"_a = pair.centre_distance(),
                        "working_pressure_angle"_a = pair.working_pressure_angle(),
                        "line_of_action_length"_a = pair.line_of_action_length(),
                        "path_start"_a = pair.path_start(), "path_end"_a = pair.path_end(),
                        "path_length"_a = pair.path_length(), "base_pitch"_a = pair.base_pitch(),
                        "contact_ratio"_a = pair.contact_ratio(), "pinion"_a = geometry_dict(pair.pinion()),
                        "gear"_a = geometry_dict(pair.gear()));
      },
      py::arg("pinion"), py::arg("gear"), py::arg("centre_distance") = 0.0,
      "Pair geometry (m, rad); centre_distance <= 0 selects the zero-backlash one.");

  m.def(
      "gear_tooth_profile",
      [](const py::dict& gear, int points) {
        if (points < 2) throw gearcore::InvalidArgument("points: must be at least 2");
        const GearGeometry g(to_spec(gear));
        std::vector<double> gamma(points), fx(points), fy(points), tau(points), ix(points), iy(points);
        const double a = g.spec().pressure_angle, b = 1.5707963267948966;
        const double t0 = g.tau_form(), t1 = g.beta_at_roll(g.tip_roll());
        for (int i = 0; i < points; ++i) {
          gamma[i] = b + (a - b) * i / (points - 1);   // root circle -> form circle
          const gearcore::Point2 f = g.fillet(gamma[i]);
          fx[i] = f.x;
          fy[i] = f.y;
          tau[i] = t0 + (t1 - t0) * i / (points - 1);  // form circle -> tip circle
          const gearcore::Point2 v = g.involute(tau[i]);
          ix[i] = v.x;
          iy[i] = v.y;
        }
        return py::dict("gamma"_a = vec(std::move(gamma)), "fillet_x"_a = vec(std::move(fx)),
                        "fillet_y"_a = vec(std::move(fy)), "tau"_a = vec(std::move(tau)),
                        "involute_x"_a = vec(std::move(ix)), "involute_y"_a = vec(std::move(iy)));
      },
      py::arg("gear"), py::arg("points") = 100,
      "Half tooth profile in the tooth frame (x across, y along the centreline, m): the fillet from "
      "the root circle to the form circle, then the involute to the tip circle.");

  m.def(
      "tooth_compliance",
      [](const py::dict& gear, const py::object& beta, double width) {
        const GearGeometry g(to_spec(gear));
        std::vector<double> b = as_vector(beta, "beta");
        const size_t n = b.size();
        std::vector<double> kb(n), ks(n), ka(n), kf(n);
        {
          py::gil_scoped_release release;
          const gearcore::ToothModel tooth(g, width);
          for (size_t i = 0; i < n; ++i) {
            const gearcore::ToothCompliance c = tooth.at_beta(b[i]);
            kb[i] = c.bending;
            ks[i] = c.shear;
            ka[i] = c.axial;
            kf[i] = c.foundation;
          }
        }
        return py::dict("bending"_a = vec(std::move(kb)), "shear"_a = vec(std::move(ks)),
                        "axial"_a = vec(std::move(ka)), "foundation"_a = vec(std::move(kf)));
      },
      py::arg("gear"), py::arg("beta"), py::arg("width"),
      "Compliances (m/N) of one tooth loaded at the involute points of parameters beta (rad) over the "
      "contact width (m).");

  m.def(
      "extended_contact_gaps",
      [](const py::dict& pinion, const py::dict& gear, const py::object& q, double centre_distance) {
        const GearPair pair(to_spec(pinion), to_spec(gear), centre_distance);
        std::vector<double> pos = as_vector(q, "q");
        const size_t n = pos.size();
        std::vector<double> ga(n), ra(n), gr(n), rr(n);
        for (size_t i = 0; i < n; ++i) {
          ga[i] = pair.approach_gap(pos[i], &ra[i]);
          gr[i] = pair.recess_gap(pos[i], &rr[i]);
        }
        return py::dict("approach_gap"_a = vec(std::move(ga)), "pinion_roll"_a = vec(std::move(ra)),
                        "recess_gap"_a = vec(std::move(gr)), "gear_roll"_a = vec(std::move(rr)));
      },
      py::arg("pinion"), py::arg("gear"), py::arg("q"), py::arg("centre_distance") = 0.0,
      "Gaps (m) of the pairs whose conjugate point would be at distance q (m) from T1: the gear tip "
      "corner against the pinion flank (approach) and the pinion tip corner against the gear flank "
      "(recess), with the roll lengths touched.");

  m.def(
      "mesh_stiffness",
      [](const py::dict& pinion, const py::dict& gear, const py::object& phases, double load,
         bool extended_contact, double lambda_pinion, double lambda_gear, bool left_limit,
         double centre_distance) {
        const GearPair pair(to_spec(pinion), to_spec(gear), centre_distance);
        const std::vector<double> ph = as_vector(phases, "phase");
        gearcore::MeshOptions o;
        o.load = load;
        o.extended_contact = extended_contact;
        o.lambda_pinion = lambda_pinion;
        o.lambda_gear = lambda_gear;
        o.left_limit = left_limit;
        gearcore::MeshResult r;
        {
          py::gil_scoped_release release;
          r = gearcore::MeshModel(pair).evaluate(ph, o);
        }
        const auto n = static_cast<py::ssize_t>(r.phase.size());
        const auto s = static_cast<py::ssize_t>(r.slots);
        return py::dict("phase"_a = vec(std::move(r.phase)), "stiffness"_a = vec(std::move(r.stiffness)),
                        "tangent"_a = vec(std::move(r.tangent)), "deflection"_a = vec(std::move(r.deflection)),
                        "n_contact"_a = to_numpy(std::move(r.n_contact), {n}),
                        "hertz"_a = vec(std::move(r.hertz)),
                        "bending_pinion"_a = vec(std::move(r.bending_pinion)),
                        "shear_pinion"_a = vec(std::move(r.shear_pinion)),
                        "axial_pinion"_a = vec(std::move(r.axial_pinion)),
                        "foundation_pinion"_a = vec(std::move(r.foundation_pinion)),
                        "bending_gear"_a = vec(std::move(r.bending_gear)),
                        "shear_gear"_a = vec(std::move(r.shear_gear)),
                        "axial_gear"_a = vec(std::move(r.axial_gear)),
                        "foundation_gear"_a = vec(std::move(r.foundation_gear)),
                        "gap"_a = vec(std::move(r.gap)),
                        "load_share"_a = to_numpy(std::move(r.load_share), {n, s}),
                        "pair_stiffness"_a = to_numpy(std::move(r.pair_stiffness), {n, s}),
                        "position"_a = to_numpy(std::move(r.position), {n, s}),
                        "contact_ratio"_a = pair.contact_ratio());
      },
      py::arg("pinion"), py::arg("gear"), py::arg("phase"), py::arg("load") = 0.0,
      py::arg("extended_contact") = true, py::arg("lambda_pinion") = 1.0, py::arg("lambda_gear") = 1.0,
      py::arg("left_limit") = false, py::arg("centre_distance") = 0.0,
      "Mesh stiffness (N/m) and its parts at the mesh phases (rad); load in N along the line of action.");

  m.def(
      "iso6336_stiffness",
      [](const py::dict& pinion, const py::dict& gear, double load, double application_factor,
         double rim_factor, double centre_distance) {
        const GearPair pair(to_spec(pinion), to_spec(gear), centre_distance);
        gearcore::IsoOptions o;
        o.load = load;
        o.application_factor = application_factor;
        o.rim_factor = rim_factor;
        const gearcore::IsoStiffness s = gearcore::iso6336_stiffness(pair, o);
        return py::dict("q_prime"_a = s.q_prime, "c_th"_a = s.c_th, "c_m"_a = s.c_m, "c_r"_a = s.c_r,
                        "c_b"_a = s.c_b, "material"_a = s.material, "load_factor"_a = s.load_factor,
                        "c_prime"_a = s.c_prime, "c_gamma_alpha"_a = s.c_gamma_alpha,
                        "single_pair"_a = s.single_pair, "mesh"_a = s.mesh);
      },
      py::arg("pinion"), py::arg("gear"), py::arg("load") = 0.0, py::arg("application_factor") = 1.0,
      py::arg("rim_factor") = 1.0, py::arg("centre_distance") = 0.0,
      "ISO 6336-1 method B stiffness: c' and c_gamma_alpha in N/(mm um), single_pair and mesh in N/m.");

  m.def(
      "sainsot_coefficients",
      [](double h_f, double theta_f) {
        const gearcore::SainsotCoefficients k = gearcore::sainsot_coefficients(h_f, theta_f);
        return py::make_tuple(k.L, k.M, k.P, k.Q);
      },
      py::arg("h_f"), py::arg("theta_f"), "Sainsot et al. (2004) (L*, M*, P*, Q*) for h_f = r_f/r_int, theta_f (rad).");
}

}  // namespace gearcore_bindings
