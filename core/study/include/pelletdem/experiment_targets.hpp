// SPDX-License-Identifier: MIT
#pragma once
/// Experimental KPIs in the form of the paper's Table 4 (data/paper_tables.json): per pellet
/// code and test, `[mean, standard deviation]` of stress_MPa (σ_f), strain (ε_f) and E_MPa.
/// Read by `pelletdem calibrate` (its targets) and `pelletdem run --experiment` (the band).
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace pelletdem {

/// The three compression KPIs: summary key and the targets' key and scale to SI.
struct KpiDefinition {
  const char* name;         ///< peak_stress, strain_at_peak, youngs_modulus
  const char* summary_key;  ///< in summary.json (SI)
  const char* target_key;   ///< in the targets (stress_MPa, strain, E_MPa)
  double target_to_si;
};
const std::vector<KpiDefinition>& compression_kpis();

struct Target {
  double mean = 0.0, sd = 0.0;  ///< SI
};

/// The pellet's entry in a targets file: data/paper_tables.json itself, its table4_experiments
/// array, or one entry. Throws InputError(pointer, …) when no entry has that code.
nlohmann::json find_table4_entry(const nlohmann::json& file, const std::string& code,
                                 const std::string& pointer);

/// The KPI targets of one test's object (`{"stress_MPa": [m, sd], …}`), by KPI name, in SI;
/// a pair that is not two numbers or has sd ≤ 0 is an InputError naming `pointer`/key.
std::map<std::string, Target> read_test_targets(const nlohmann::json& test,
                                                const std::string& pointer);

}  // namespace pelletdem
