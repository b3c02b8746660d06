// SPDX-License-Identifier: MIT
#include <fstream>

#include "pelletdem/calibration.hpp"
#include "pelletdem/error.hpp"
#include "pelletdem/json_file.hpp"
#include "pelletdem/safe_text.hpp"
#include "pelletdem/scenario.hpp"
#include "pelletdem/schema_validation.hpp"

extern const char pelletdem_schema_calibration[];

namespace pelletdem {
namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

}  // namespace

CalibrationSpec load_calibration_file(const fs::path& file, PluginRegistry& registry) {
  static const Json schema = parse_schema_text(pelletdem_schema_calibration, "calibration");
  const Json doc = load_validated_file(file, schema);
  CalibrationSpec spec;
  spec.document = doc;
  spec.file = file;
  spec.name = doc["name"].get<std::string>();
  require_safe_name(spec.name, "/name");
  const fs::path dir = fs::absolute(file).parent_path();
  for (const auto& [test, path] : doc["tests"].items()) {
    spec.tests[test] =
        load_base_scenario(dir / path.get<std::string>(), registry, "/tests/" + test);
    apply_overrides(spec.tests[test], doc["overrides"], registry, "/overrides");
    const Json& protocol = spec.tests[test].document["protocol"];
    if (protocol.value("type", "free") != test)
      throw InputError("/tests/" + test, "the scenario's protocol is '" +
                                             protocol.value("type", "free") + "', not " + test);
  }
  const Json& t = doc["targets"];
  if (t.contains("file") == t.contains("inline"))
    throw InputError("/targets", "needs exactly one of 'file' (with 'pellet') and 'inline'");
  Json entries;
  if (t.contains("file")) {
    if (!t.contains("pellet")) throw InputError("/targets/pellet", "is required with a file");
    entries = find_table4_entry(read_json_file(dir / t["file"].get<std::string>(), "/targets/file"),
                                t["pellet"].get<std::string>(), "/targets/pellet");
  } else {
    entries = t["inline"];
  }
  spec.kpis = doc.contains("kpis")
                  ? doc["kpis"].get<std::vector<std::string>>()
                  : std::vector<std::string>{"peak_stress", "strain_at_peak", "youngs_modulus"};
  for (const auto& [test, base] : spec.tests) {
    if (!entries.contains(test))
      throw InputError("/targets", "has no " + test + " targets for this pellet");
    spec.targets[test] = read_test_targets(entries[test], "/targets/" + test);
    for (const auto& k : spec.kpis) {
      if (!spec.targets[test].count(k))
        throw InputError("/targets/" + test, "has no target for " + k);
    }
  }
  spec.parameters = parse_sweep_parameters(doc["parameters"], "/parameters");
  for (std::size_t k = 0; k < spec.parameters.size(); ++k) {
    const SweepParameter& p = spec.parameters[k];
    const std::string ptr = "/parameters/" + std::to_string(k);
    if (!p.min) throw InputError(ptr, "a calibration parameter needs min and max");
    double u = 0.5;
    if (doc["parameters"][k].contains("start")) {
      const Json& s = doc["parameters"][k]["start"];
      if (!s.is_number()) throw InputError(ptr + "/start", "must be a number");
      const double v = s.get<double>();
      if (v < *p.min || v > *p.max) throw InputError(ptr + "/start", "must lie within min and max");
      u = p.to_unit(v);
    }
    spec.start.push_back(u);
  }
  spec.seeds = doc["realisations"]["seeds"].get<std::vector<std::uint64_t>>();
  spec.screening_design = doc["screening"]["design"].get<std::string>();
  spec.screening_points = doc["screening"]["points"].get<std::size_t>();
  spec.screening_seed = doc["screening"]["seed"].get<std::uint64_t>();
  const Json& o = doc["optimizer"];
  spec.algorithm = o["algorithm"].get<std::string>();
  spec.max_evaluations = o["max_evaluations"].get<std::size_t>();
  spec.initial_step = o["initial_step"].get<double>();
  spec.xtol = o["xtol"].get<double>();
  spec.stop_objective = o["stop_objective"].get<double>();
  spec.stop_max_abs_z = o["stop_max_abs_z"].get<double>();
  // A factor becomes one absolute value per pointer in calibration.json: the tests' base values
  // must agree.
  for (std::size_t j = 0; j < spec.parameters.size(); ++j) {
    for (const auto& m : spec.parameters[j].multiply) {
      const Json::json_pointer ptr(m);
      const Json& first = spec.tests.begin()->second.document;
      for (const auto& [test, base] : spec.tests) {
        if (!base.document.contains(ptr) || !base.document[ptr].is_number())
          throw InputError("/parameters/" + std::to_string(j) + "/multiply",
                           test + "'s scenario has no number at " + m);
        if (first.contains(ptr) && base.document[ptr] != first[ptr])
          throw InputError("/parameters/" + std::to_string(j) + "/multiply",
                           m + " differs between the tests' scenarios");
      }
    }
  }
  // Every test's scenario is valid at the bounds and the start of every parameter.
  for (const auto& [test, base] : spec.tests) {
    for (double corner : {0.0, 1.0, -1.0}) {
      std::vector<double> values;
      for (std::size_t k = 0; k < spec.parameters.size(); ++k)
        values.push_back(spec.parameters[k].from_unit(corner < 0 ? spec.start[k] : corner));
      make_sweep_run(base, spec.parameters, values, spec.seeds.front(), std::nullopt, registry,
                     "/parameters (" + test + (corner < 0 ? " at the start)" : " at a bound)"));
    }
  }
  return spec;
}

}  // namespace pelletdem
