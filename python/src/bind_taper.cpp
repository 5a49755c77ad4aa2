// The Python bindings: tapered segments (profiles, the travel-time map, the design in sigma).
#include "common.hpp"
#include "hyperarm/equilibrium.hpp"

namespace hyperarm::python {

namespace {
// A profile keyword: a list of polynomial coefficients (in s/l) or a callable f(s).
void set_profile(Taper& t, const std::string& name, const py::object& v) {
  std::vector<double>& coef = name == "stiffness" ? t.stiffness
                              : name == "inertia" ? t.inertia
                                                  : t.foundation;
  std::function<double(double)>& fn = name == "stiffness" ? t.stiffness_fn
                                      : name == "inertia" ? t.inertia_fn
                                                          : t.foundation_fn;
  if (v.is_none()) {
    coef.clear();
    fn = {};
  } else if (py::isinstance<py::function>(v)) {
    fn = profile_from(v, "taper." + name);
  } else {
    coef = real_vector(v, "taper." + name);
    fn = {};
  }
}

void bind_taper_struct(py::module_& m) {
  // The profiles' rows are lists; their attributes also take callables f(s) (set_profile).
  auto t = bind_struct<Taper>(m, "Taper",
                              D("Taper", "Relative profiles EI/EI_ref, I_rho/I_ref, c1/c1_ref along a segment"), false);
  t.def(
          "table_fit",
          [](const Taper& x) {
            const Taper::Fit f = x.table_fit();
            return py::make_tuple(f.degree, f.residual);
          },
          "table: (degree, residual), the fits' degree and largest miss of a sample relative to the "
          "largest sample ((0, 0.0) for the other laws)")
      .def_property_readonly("is_uniform", &Taper::is_uniform)
      .def(
          "e",
          [](const Taper& x, const py::object& s, double l) {
            return map1([&x, l](double v) { return x.e(v, l); }, s);
          },
          py::arg("s"), py::arg("l"), "EI / EI_ref at s (number or array)")
      .def(
          "i",
          [](const Taper& x, const py::object& s, double l) {
            return map1([&x, l](double v) { return x.i(v, l); }, s);
          },
          py::arg("s"), py::arg("l"), "I_rho / I_ref at s (number or array)")
      .def(
          "r",
          [](const Taper& x, const py::object& s, double l) {
            return map1([&x, l](double v) { return x.r(v, l); }, s);
          },
          py::arg("s"), py::arg("l"), "c1 / c1_ref at s (number or array)");
  for (const char* name : {"stiffness", "inertia", "foundation"}) {
    const std::string n = name;
    t.def_property(
        name,
        [n](const Taper& x) -> py::object {
          const auto& fn = n == "stiffness" ? x.stiffness_fn
                           : n == "inertia" ? x.inertia_fn
                                            : x.foundation_fn;
          if (fn) return py::cpp_function(fn);
          return py::cast(n == "stiffness" ? x.stiffness : n == "inertia" ? x.inertia : x.foundation);
        },
        [n](Taper& x, const py::object& v) { set_profile(x, n, v); },
        (row_doc(find_field(Taper::fields(), n)) + "; or a callable f(s)").c_str());
  }
}

void bind_map(py::module_& m) {
  bind_result<LiouvilleMap>(m, "LiouvilleMap", D("LiouvilleMap", "sigma = int sqrt(I_rho/EI) ds, u = (EI I_rho)^(1/4) q"), false)
      .def("sigma", [](const LiouvilleMap& x,
                       const py::object& s) { return map1([&x](double v) { return x.sigma(v); }, s); })
      .def("sigma_rate",
           [](const LiouvilleMap& x, const py::object& s) {
             return map1([&x](double v) { return x.sigma_rate(v); }, s);
           })
      .def("s_of", [](const LiouvilleMap& x,
                      const py::object& s) { return map1([&x](double v) { return x.s_of(v); }, s); })
      .def("gauge", [](const LiouvilleMap& x,
                       const py::object& s) { return map1([&x](double v) { return x.gauge(v); }, s); })
      .def("reaction", [](const LiouvilleMap& x,
                          const py::object& s) { return map1([&x](double v) { return x.reaction(v); }, s); })
      .def("steady_shape", [](const LiouvilleMap& x, const py::object& s) {
        return map1([&x](double v) { return x.steady_shape(v); }, s);
      });
  def(
      m, "liouville_map",
      [](const PlantCoefficients& p, const Taper& t, int degree, double tolerance) {
        return liouville_map(p, t, degree, tolerance);
      },
      py::arg("plant") = PlantCoefficients{}, py::arg("taper") = Taper{}, py::arg("degree") = 0,
      py::arg("tolerance") = 1e-10);
}

void bind_design(py::module_& m) {
  bind_result<TaperedDesign>(m, "TaperedDesign", D("TaperedDesign", "A tapered segment's design: the map, the designs in sigma, the gains on the arm"), false)
      .def("k10", [](const TaperedDesign& d,
                     const py::object& s) { return map1([&d](double v) { return d.k10(v); }, s); })
      .def("k11", [](const TaperedDesign& d, const py::object& s) {
        return map1([&d](double v) { return d.k11(v); }, s);
      });
  def(
      m, "design_tapered",
      [](const PlantCoefficients& p, const Taper& t, const ObserverTarget& target,
         const py::object& controller_cbar, double controller_damping, const py::kwargs& kw) {
        const ObserverDesignOptions o = design_options_from(kw);
        std::optional<ControllerSpec> ct;
        if (!controller_cbar.is_none()) {
          ct = ControllerSpec{};
          ct->cbar = controller_cbar.cast<double>();
          ct->damping = controller_damping;
        }
        py::gil_scoped_release release;
        return design_tapered(p, t, target, o, ct);
      },
      py::arg("plant") = PlantCoefficients{}, py::arg("taper") = Taper{},
      py::arg("target") = ObserverTarget{}, py::arg("controller_cbar") = py::none(),
      py::arg("controller_damping") = 0.0,
      "design_tapered(plant, taper, target, controller_cbar=None, controller_damping=0.0, **design options): "
      "the observer (and, with controller_cbar, the controller) of a tapered segment; options as "
      "design_observer's");
}

void bind_equilibrium(py::module_& m) {
  bind_struct<EquilibriumOptions>(m, "EquilibriumOptions", D("EquilibriumOptions"));
  bind_result<EquilibriumBranch>(m, "EquilibriumBranch", D("EquilibriumBranch"));
  bind_result<NonlinearEquilibrium>(m, "NonlinearEquilibrium", D("NonlinearEquilibrium"))
      .def(
          "shape",
          [](const NonlinearEquilibrium& e, const py::object& s) {
            return map1([&e](double v) { return e.shape(v); }, s);
          },
          py::arg("s"), "q_r(s) (number or array), by cubic Hermite interpolation of the tabulation");
  py::class_<SegmentWeight>(m, "SegmentWeight", D("SegmentWeight"))
      .def(py::init([](double per_inertia, double angle) {
             return SegmentWeight{per_inertia, angle};
           }),
           py::arg("per_inertia") = 0.0, py::arg("angle") = SegmentWeight{}.angle)
      .def_readwrite("per_inertia", &SegmentWeight::per_inertia, "rho_A g / I_rho (1/(m s^2); 0: no gravity)")
      .def_readwrite("angle", &SegmentWeight::angle,
                     "gravity's direction from the straight segment's axis (rad)")
      .def("beyond", &SegmentWeight::beyond, py::arg("s"), py::arg("l"), py::arg("taper") = Taper{},
           "G(s) = per_inertia * integral_s^l i: the weight beyond s over the reference rotary inertia")
      .def("__repr__", [](const SegmentWeight& w) {
        return "SegmentWeight(per_inertia=" + format_number(w.per_inertia) +
               ", angle=" + format_number(w.angle) + ")";
      });
  def(
      m, "nonlinear_equilibrium",
      [](const PlantCoefficients& p, double tip_angle, const Taper& t, const EquilibriumOptions& o,
         const SegmentWeight& w) {
        py::gil_scoped_release release;
        return nonlinear_equilibrium(p, tip_angle, t, o, w);
      },
      py::arg("plant"), py::arg("tip_angle"), py::arg("taper") = Taper{},
      py::arg("options") = EquilibriumOptions{}, py::arg("weight") = SegmentWeight{},
      "the segment at rest with its tip at tip_angle under its load c sin q and gravity's moment: the base "
      "angle, the holding torque, the shape and every branch");
  def(
      m, "equilibrium_at_base",
      [](const PlantCoefficients& p, double base_angle, const Taper& t, const EquilibriumOptions& o,
         const SegmentWeight& w) {
        py::gil_scoped_release release;
        return equilibrium_at_base(p, base_angle, t, o, w);
      },
      py::arg("plant"), py::arg("base_angle"), py::arg("taper") = Taper{},
      py::arg("options") = EquilibriumOptions{}, py::arg("weight") = SegmentWeight{},
      "the equilibrium whose base angle q_r(0) is base_angle (the family through the folds): its tip is "
      "where "
      "the shot from it ends");
}
}  // namespace

void init_taper(py::module_& m) {
  bind_taper_struct(m);
  bind_map(m);
  bind_design(m);
  bind_equilibrium(m);
}

}  // namespace hyperarm::python
