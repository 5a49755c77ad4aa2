// The Python bindings: configuration files.
#include "common.hpp"

namespace hyperarm::python {

void init_config(py::module_& m) {
  py::class_<config::Scenario> sc(m, "Scenario", D("Scenario", "A TOML configuration, resolved (the command line's keys)"));
  sc.def_readonly("segment", &config::Scenario::segment,
                  "the (first) segment's SegmentSpec: what ClosedLoop(scenario.segment) designs")
      .def_property_readonly("plant", &config::Scenario::plant)
      .def_property_readonly("observer", &config::Scenario::observer)
      .def_readonly("arm", &config::Scenario::arm, "every segment's SegmentSpec, base first (empty: one segment)")
      .def_readonly("tuning", &config::Scenario::tuning, "tuning.*: the TuningSpec of tune(scenario.segment, ...)")
      .def_readonly("spectrum_options", &config::Scenario::spectrum_options, "spectrum.*: the SpectrumOptions")
      .def_readonly("robustness", &config::Scenario::robustness, "robustness.*: the RobustnessOptions")
      .def("__repr__",
           [](const config::Scenario& s) {
             // The keys that differ from the defaults, as --set would write them.
             static const config::Scenario defaults = config::load_scenario("", {});
             std::string changed;
             for (const auto& [k, v] : s.resolved) {
               const auto d = defaults.resolved.find(k);
               if (d != defaults.resolved.end() && d->second == v) continue;
               std::string text;
               std::visit([&](const auto& x) { text = py::str(py::cast(x)); }, v);
               changed += (changed.empty() ? "" : ", ") + k + "=" + text;
             }
             return "Scenario(" + (changed.empty() ? std::string("the defaults") : changed) + ")";
           })
      .def_property_readonly(
          "export_options", [](const config::Scenario& s) { return keywords_of(s.export_options); },
          "export.*: the keywords of export_controller(loop, **scenario.export_options)")
      .def_property_readonly(
          "optimizer", [](const config::Scenario& s) { return keywords_of(s.optimizer); },
          "tuning.algorithm, max_evaluations, ...: the keywords of tune(scenario.tuning, **scenario.optimizer)")
      .def_property_readonly(
          "simulation", [](const config::Scenario& s) { return keywords_of(s.simulation); },
          "the simulation options as keyword arguments of simulate()")
      .def_property_readonly(
          "values",
          [](const config::Scenario& s) {
            py::dict d;
            for (const auto& [k, v] : s.resolved) std::visit([&](const auto& x) { d[py::str(k)] = x; }, v);
            return d;
          },
          "every key with its final value");
  def(m, "load_config", [](const py::object& path, const std::vector<std::string>& set) {
    return config::load_scenario(path.is_none() ? std::string() : std::string(py::str(path)), set);
  }, py::arg("path") = py::none(), py::arg("set") = std::vector<std::string>{},
     "load_config(path=None, set=['plant.c=2', ...]): the file (None: the defaults) with the overrides, validated");
}

}  // namespace hyperarm::python
