// SPDX-License-Identifier: MIT
#include "pelletdem/experiment_overlay.hpp"

#include "pelletdem/error.hpp"
#include "pelletdem/json_file.hpp"

namespace pelletdem {

using Json = nlohmann::json;
namespace fs = std::filesystem;

ExperimentOverlay read_experiment(const fs::path& file, const std::string& pellet,
                                  const std::string& test, const SpecimenGeometry& g) {
  ExperimentOverlay e;
  const std::string ext = file.extension().string();
  if (ext == ".csv") {
    try {
      e.curve = read_measured_curve(file, g);
    } catch (const InputError& err) {
      throw InputError("--experiment", err.what());
    }
    if (e.curve.size() < 2)
      throw InputError("--experiment", "'" + file.string() + "' holds fewer than two points");
    e.label = "experiment: " + file.stem().string();
    return e;
  }
  if (ext != ".json")
    throw InputError("--experiment",
                     "expected a .csv measured curve (displacement_m,force_N) "
                     "or a .json of Table 4 KPIs, got '" +
                         file.string() + "'");
  const Json doc = read_json_file(file, "--experiment");
  Json entry;
  const bool one_entry = doc.is_object() && !doc.contains("table4_experiments");
  if (!pellet.empty()) {
    entry = find_table4_entry(doc, pellet, "--experiment-pellet");
  } else if (one_entry) {
    entry = doc;
  } else {
    throw InputError("--experiment-pellet",
                     "is required: '" + file.string() + "' holds several pellets (give a code)");
  }
  if (!entry.contains(test))
    throw InputError("--experiment", "'" + file.string() + "' has no " + test + " KPIs" +
                                         (pellet.empty() ? "" : " for " + pellet));
  const auto targets = read_test_targets(entry[test], "--experiment: /" + test);
  const auto get = [&](const char* k) -> std::optional<Target> {
    return targets.count(k) ? std::optional<Target>(targets.at(k)) : std::nullopt;
  };
  e.stress = get("peak_stress");
  e.strain = get("strain_at_peak");
  e.modulus = get("youngs_modulus");
  if (!e.stress && !e.strain && !e.modulus)
    throw InputError("--experiment", "'" + file.string() +
                                         "' gives none of stress_MPa, strain, "
                                         "E_MPa for " +
                                         test);
  e.label = "experiment";
  if (entry.contains("code") && entry["code"].is_string())
    e.label.append(" ").append(entry["code"].get<std::string>());
  return e;
}

Json experiment_summary(const ExperimentOverlay& e, const fs::path& file,
                        const CurveAnalysis& simulated) {
  Json out{{"file", file.string()}};
  std::optional<Target> stress = e.stress, strain = e.strain, modulus = e.modulus;
  if (!e.curve.empty()) {
    // A measured curve gives one value of each KPI (no σ): reported beside, no z-score.
    const CurveAnalysis m = analyze_curve(e.curve);
    out["measured"] = {{"peak_stress_Pa", m.peak_stress},
                       {"strain_at_peak", m.strain_at_peak},
                       {"youngs_modulus_Pa", m.youngs_modulus}};
    return out;
  }
  const auto z = [&](const std::optional<Target>& t, double value, const char* key) {
    if (t) out[key] = (value - t->mean) / t->sd;
  };
  z(stress, simulated.peak_stress, "peak_stress_z");
  z(strain, simulated.strain_at_peak, "strain_at_peak_z");
  z(modulus, simulated.youngs_modulus, "youngs_modulus_z");
  return out;
}

}  // namespace pelletdem
