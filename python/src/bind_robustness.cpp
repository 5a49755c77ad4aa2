// The Python bindings: robustness.
#include "common.hpp"

namespace hyperarm::python {

namespace {

// Scale factors (a, b, c, d) from and to numpy arrays.
PlantScale scale_from(const py::object& o) {
  const auto v = real_vector(o, "scale (a, b, c, d)");
  if (v.size() != 4) throw std::invalid_argument("scale must have 4 entries (a, b, c, d), got " + std::to_string(v.size()));
  return PlantScale{v[0], v[1], v[2], v[3]};
}
py::array_t<double> scale_to(const PlantScale& s) { return as_array(std::vector<double>(s.begin(), s.end())); }

// The results: radius, margins, map (their members from the headers), with views of them.
void bind_results(py::module_& m) {
  bind_struct<MapOptions>(m, "MapOptions", D("MapOptions"));
  bind_result<WorstPlant>(m, "WorstPlant", D("WorstPlant"));
  bind_result<RobustRadius>(m, "RobustRadius", D("RobustRadius", "The largest box of relative plant errors the design survives"))
      .def_property_readonly("worst_scale", [](const RobustRadius& r) { return scale_to(r.worst.scale); }, "worst.scale")
      .def_property_readonly("worst_abscissa", [](const RobustRadius& r) { return r.worst.abscissa; }, "worst.abscissa");
  bind_result<Margin>(m, "Margin", D("Margin"));
  bind_result<Margins>(m, "Margins", D("Margins", "How far each parameter alone may rise and fall"))
      .def_property_readonly("by_parameter", [](const Margins& r) {
        py::dict d;
        for (const Margin& x : r.margins) d[py::str(to_string(x.parameter))] = x;
        return d;
      }, "{parameter: its Margin}");
  bind_result<StabilityMap>(m, "StabilityMap", D("StabilityMap", "The closed-loop abscissa over a grid of two scale factors"))
      .def_property_readonly("grid", [](const StabilityMap& r) {
        py::array_t<double> out({static_cast<py::ssize_t>(r.x_scales.size()), static_cast<py::ssize_t>(r.y_scales.size())});
        std::copy(r.abscissa.begin(), r.abscissa.end(), out.mutable_data());
        return out;
      }, "the abscissa as a matrix: grid[i, j] at (x_scales[i], y_scales[j])");
}

// The analysis of one design.
void bind_analysis(py::module_& m) {
  py::class_<RobustnessAnalysis, std::shared_ptr<RobustnessAnalysis>>(m, "RobustnessAnalysis", D("RobustnessAnalysis", "RobustnessAnalysis(design, " + defaults_of(robustness_option_fields()) +
                                    ")\nRobustness of a design to a plant that is not the model: radius, margins, maps"))
      .def(py::init([](const SegmentSpec& design, const py::kwargs& kw) {
             using O = RobustnessOptions;
             O o;
             const auto fields = robustness_option_fields();
             o = options_from(kw, fields, o, "RobustnessAnalysis");
             o.validate();
             py::gil_scoped_release release;
             return std::make_shared<RobustnessAnalysis>(design, o);
           }),
           py::arg("design"))
      .def_property_readonly("ok", &RobustnessAnalysis::ok)
      .def_property_readonly("message", &RobustnessAnalysis::message)
      .def("abscissa", [](const RobustnessAnalysis& a, const py::object& scale) {
        const PlantScale s = scale_from(scale);
        py::gil_scoped_release release;
        return a.abscissa(s);
      }, py::arg("scale"), "the closed-loop abscissa on the model scaled by (a, b, c, d)")
      .def("radius", [](const RobustnessAnalysis& a) {
        py::gil_scoped_release release;
        return a.radius();
      })
      .def("margins", [](const RobustnessAnalysis& a) {
        py::gil_scoped_release release;
        return a.margins();
      })
      .def("map", [](const RobustnessAnalysis& a, const MapOptions& o) {
        py::gil_scoped_release release;
        return a.map(o);
      }, py::arg("options"), "the square map of options (a MapOptions)")
      .def("map", [](const RobustnessAnalysis& a, const std::string& x, const std::string& y, double span, int nx, int ny) {
        const Uncertain ux = parse_enum<Uncertain>(x, "x"), uy = parse_enum<Uncertain>(y, "y");
        py::gil_scoped_release release;
        return a.map(ux, uy, span, nx, ny);
      }, py::arg("x") = to_string(MapOptions{}.x), py::arg("y") = to_string(MapOptions{}.y),
         py::arg("span") = MapOptions{}.span, py::arg("nx") = MapOptions{}.points,
         py::arg("ny") = MapOptions{}.points);
}

}  // namespace

void init_robustness(py::module_& m) {
  bind_results(m);
  bind_analysis(m);
}

}  // namespace hyperarm::python
