// The Python bindings: the option structs with field tables (hyperarm/fields.hpp), each a class
// from its table alone (bind_struct.hpp). The calls also take their options as keywords.
#include "common.hpp"

namespace hyperarm::python {

void init_options(py::module_& m) {
  bind_struct<GoursatOptions>(m, "GoursatOptions", D("GoursatOptions"));
  bind_struct<FredholmOptions>(m, "FredholmOptions", D("FredholmOptions"));
  bind_struct<ObserverDesignOptions>(m, "ObserverDesignOptions", D("ObserverDesignOptions"));
  bind_struct<SpectrumCheck>(m, "SpectrumCheck", D("SpectrumCheck"));
  bind_struct<SpectrumOptions>(m, "SpectrumOptions", D("SpectrumOptions"));
  bind_struct<SensorSpec>(m, "SensorSpec", D("SensorSpec"));
  // Callbacks (stop, law) and process groups are no fields: these are not pickled.
  bind_struct<SimulationOptions>(m, "SimulationOptions", D("SimulationOptions"), false);
  bind_struct<ModalOptions>(m, "ModalOptions", D("ModalOptions"));
  bind_struct<TuningWeights>(m, "TuningWeights", D("TuningWeights"));
  bind_struct<TuningConstraints>(m, "TuningConstraints", D("TuningConstraints"));
  bind_struct<RobustnessOptions>(m, "RobustnessOptions", D("RobustnessOptions"), false);
  bind_struct<OptimizerOptions>(m, "OptimizerOptions", D("OptimizerOptions"), false);
  bind_struct<PhysicalParameters>(m, "PhysicalParameters", D("PhysicalParameters"));
  bind_struct<ExportOptions>(m, "ExportOptions", D("ExportOptions"));
  bind_struct<ArmOptions>(m, "ArmOptions", D("ArmOptions"));
  bind_struct<EnvOptions>(m, "EnvOptions", D("EnvOptions"));
}

}  // namespace hyperarm::python
