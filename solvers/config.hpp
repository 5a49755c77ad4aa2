// Scenario configuration for the hyperarm command line: TOML files, --set overrides, validation.
//
// Every key is declared once in the registry (config.cpp) with its type and the rule it obeys;
// unknown keys, wrong types, malformed TOML and invalid values are ConfigError with a message
// naming the key. Nothing here is part of the library: lib/ never reads files.
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/goursat.hpp"
#include "hyperarm/kernels.hpp"
#include "hyperarm/observer.hpp"
#include "hyperarm/plant.hpp"
#include "hyperarm/spectrum.hpp"
#include "hyperarm/tuning.hpp"

namespace hyperarm::cli {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

using ConfigValue = std::variant<double, std::string, std::vector<double>>;

struct Scenario {
  PlantCoefficients plant{.a = 1.0, .b = -0.5, .c = 3.0, .d = 1.0, .l = 1.0};
  ObserverTarget observer{.cbar = -2.0, .theta = 0.5, .C0 = 0.0, .C1 = 0.0};
  double controller_cbar = -4.0;
  GoursatOptions kernel_options{};
  ObserverDesignOptions observer_options{};  // variant, Fredholm rule and nodes
  SpectrumOptions spectrum_options{};
  // Closed loop (hyperarm simulate, spectrum --system closed_loop).
  SegmentSpec segment{};
  SimulationOptions simulation{};
  int segments = 1;  // identical segments in series, each with its own plant, observer and law
  TuningSpec tuning{};
  OptimizerOptions optimizer{};
  // Every key with its final value, for the record in outputs.
  std::map<std::string, ConfigValue> resolved;
};

// The embedded default scenario (MATH.md's running example: an unstable segment, c = 3).
std::string default_config_toml();

// Reads `path` (empty = the embedded default), applies `sets` ("key=value") in order, validates.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& sets);

// A TOML document holding `values` (grouped into tables by the key's prefix), for best.toml.
std::string to_toml(const std::map<std::string, ConfigValue>& values);

// Keys the configuration understands, with a one-line description each.
std::vector<std::pair<std::string, std::string>> known_keys();

}  // namespace hyperarm::cli
