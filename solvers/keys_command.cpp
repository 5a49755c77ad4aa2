// `hyperarm keys`: the configuration keys with their rules and defaults, as a list, as TOML (the
// defaults: examples/default.toml) or as JSON (the generated key reference reads it).
#include <cmath>
#include <cstdio>
#include <iostream>

#include "command.hpp"
#include "config.hpp"

namespace hyperarm::cli {
namespace {

// Every key as the reference documentation reads it: key, kind, scope, rule, choices, unit,
// default (absent when none) and help.
nlohmann::json keys_as_json() {
  static constexpr const char* kinds[] = {"number", "integer", "text", "list"};
  const Scenario defaults;
  nlohmann::json all = nlohmann::json::array();
  for (const auto& k : registry()) {
    nlohmann::json j = {{"key", k.key},
                        {"kind", kinds[static_cast<int>(k.kind)]},
                        {"scope", k.scope == Scope::segment ? "segment" : "scenario"},
                        {"unit", k.unit},
                        {"help", k.help},
                        {"description", describe(k)}};
    if (k.kind == Kind::number || k.kind == Kind::integer) j["rule"] = k.rule.describe();
    if (!k.choices.empty()) j["choices"] = k.choices;
    if (const auto v = k.get(defaults, defaults.input)) {
      if (const double* d = std::get_if<double>(&*v))
        j["default"] = k.kind == Kind::integer && std::abs(*d) < 9e15 ? nlohmann::json(static_cast<long long>(*d))
                                                                       : nlohmann::json(*d);
      else if (const auto* t = std::get_if<std::string>(&*v))
        j["default"] = *t;
      else
        j["default"] = std::get<std::vector<double>>(*v);
    }
    all.push_back(j);
  }
  return all;
}

}  // namespace

Command keys_command() {
  struct Own {
    bool toml = false, json = false;
  };
  auto own = std::make_shared<Own>();
  Command c;
  c.name = "keys";
  c.help = "List the configuration keys with their rules and defaults";
  c.options = [own](CLI::App& app, CommonOptions&) {
    app.add_flag("--toml", own->toml, "Print the defaults as a TOML scenario (examples/default.toml)");
    app.add_flag("--json", own->json, "Print every key with its kind, rule, choices, unit, default and help as JSON");
  };
  c.standalone = [own](const CommonOptions&) {
    if (own->toml)
      std::fputs(defaults_toml().c_str(), stdout);
    else if (own->json)
      std::cout << keys_as_json().dump(2) << std::endl;
    else
      for (const auto& [k, help] : known_keys()) std::printf("%-30s %s\n", k.c_str(), help.c_str());
    return kExitOk;
  };
  return c;
}

}  // namespace hyperarm::cli
