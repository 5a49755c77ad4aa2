// The Python bindings: the analyses the command line reports (hyperarm/studies.hpp).
#include "common.hpp"
#include "hyperarm/studies.hpp"

namespace hyperarm::python {

namespace {

void bind_point(py::module_& m) {
  bind_result<PointMetrics>(m, "PointMetrics", D("PointMetrics", "The metrics of one design (one point of `sweep`)"))
      .def_static("names", &PointMetrics::names, py::arg("radius") = false)
      .def(
          "as_dict",
          [](const PointMetrics& r, bool radius) {
            py::dict d;
            const auto names = PointMetrics::names(radius);
            const auto values = r.values(radius);
            for (std::size_t i = 0; i < names.size(); ++i) d[py::str(names[i])] = values[i];
            return d;
          },
          py::arg("radius") = false, "{name: value} of the metrics, in the order of names(radius)");

  def(m, "point_metrics",
      [](const SegmentSpec& spec, const py::object& spectrum, const py::object& tuning, const py::object& simulation,
         const py::object& radius) {
        PointOptions o;
        if (!spectrum.is_none()) o.spectrum = spectrum.cast<SpectrumOptions>();
        if (!tuning.is_none()) o.tuning = tuning.cast<TuningSpec>();
        if (!simulation.is_none()) o.simulation = simulation.cast<SimulationOptions>();
        if (!radius.is_none()) o.radius = radius.cast<RobustnessOptions>();
        py::gil_scoped_release release;
        return point_metrics(spec, o);
      },
      py::arg("spec"), py::arg("spectrum") = py::none(), py::arg("tuning") = py::none(),
      py::arg("simulation") = py::none(), py::arg("radius") = py::none(),
      "point_metrics(spec, spectrum=None, tuning=None, simulation=None, radius=None): the options as "
      "SpectrumOptions, TuningSpec, SimulationOptions (None: the defaults) and RobustnessOptions (None: no radius)");
}

void bind_laws(py::module_& m) {
  bind_result<LawRun>(m, "LawRun", D("LawRun"));
  def(m, "run_law",
      [](const SegmentSpec& design, const std::string& law, int spectrum_N, const py::kwargs& kw) {
        const auto type = parse_enum<ControllerType>(law, "law");
        const SimulationOptions o = options_from(kw, simulation_option_fields(), SimulationOptions{}, "run_law");
        py::gil_scoped_release release;
        return run_law(design, type, o, spectrum_N);
      },
      py::arg("design"), py::arg("law"), py::arg("spectrum_N") = 64,
      "run_law(design, law, spectrum_N=64, **SimulationOptions): one law with the observer it is compared with");
  def(m, "compare_laws",
      [](const SegmentSpec& design, int spectrum_N, const py::kwargs& kw) {
        const SimulationOptions o = options_from(kw, simulation_option_fields(), SimulationOptions{}, "compare_laws");
        py::gil_scoped_release release;
        return compare_laws(design, o, spectrum_N);
      },
      py::arg("design"), py::arg("spectrum_N") = 64,
      "compare_laws(design, spectrum_N=64, **SimulationOptions): every law, as `hyperarm run` compares them");
}

void bind_robustness_study(py::module_& m) {
  bind_result<RobustnessStudy>(m, "RobustnessStudy", D("RobustnessStudy"));
  def(m, "robustness_study",
      [](const SegmentSpec& design, const py::object& map, bool refine, const py::kwargs& kw) {
        RobustnessOptions o = options_from(kw, robustness_option_fields(), RobustnessOptions{}, "robustness_study");
        o.validate();
        const MapOptions mo = map.is_none() ? MapOptions{} : map.cast<MapOptions>();
        py::gil_scoped_release release;
        return robustness_study(design, o, mo, refine);
      },
      py::arg("design"), py::arg("map") = py::none(), py::arg("refine") = true,
      "robustness_study(design, map=None, refine=True, **RobustnessOptions): `hyperarm robustness`'s study "
      "(map: a MapOptions, None for the defaults)");
}

void bind_export_studies(py::module_& m) {
  def(m, "sampled_radius_at",
      [](const ClosedLoop& loop, const ExportOptions& o, double T) {
        py::gil_scoped_release release;
        return sampled_radius_at(loop, o, T);
      },
      py::arg("loop"), py::arg("options"), py::arg("T"));
  bind_result<PeriodScan>(m, "PeriodScan", D("PeriodScan"));
  def(m, "scan_sample_periods",
      [](const ClosedLoop& loop, const ExportOptions& o, double decay, double hi) {
        py::gil_scoped_release release;
        return scan_sample_periods(loop, o, decay, hi);
      },
      py::arg("loop"), py::arg("options") = ExportOptions{}, py::arg("decay") = 0.0, py::arg("hi") = 1.0);
  def(m, "largest_sample_period",
      [](const ClosedLoop& loop, const ExportOptions& o, double decay, double hi) {
        py::gil_scoped_release release;
        return largest_sample_period(loop, o, decay, hi);
      },
      py::arg("loop"), py::arg("options") = ExportOptions{}, py::arg("decay") = 0.0, py::arg("hi") = 1.0);
  bind_result<ExportVariant>(m, "ExportVariant", D("ExportVariant"));
  bind_result<ExportMargins>(m, "ExportMargins", D("ExportMargins"));
  def(m, "export_margins",
      [](const SegmentSpec& spec, const ClosedLoop& loop, const DiscreteController& c, const py::kwargs& kw) {
        const RobustnessOptions o = options_from(kw, robustness_option_fields(), RobustnessOptions{}, "export_margins");
        py::gil_scoped_release release;
        return export_margins(spec, loop, c, o);
      },
      py::arg("spec"), py::arg("loop"), py::arg("controller"),
      ("export_margins(spec, loop, controller, " + defaults_of(robustness_option_fields()) + ")").c_str());
}

}  // namespace

void init_studies(py::module_& m) {
  bind_point(m);
  bind_export_studies(m);
  bind_robustness_study(m);
  bind_laws(m);
}

}  // namespace hyperarm::python
