// SPDX-License-Identifier: MIT
#include "pelletdem/experiment_targets.hpp"

#include "pelletdem/error.hpp"

namespace pelletdem {

using Json = nlohmann::json;

const std::vector<KpiDefinition>& compression_kpis() {
  static const std::vector<KpiDefinition> kpis = {
      {"peak_stress", "peak_stress_Pa", "stress_MPa", 1e6},
      {"strain_at_peak", "strain_at_peak", "strain", 1.0},
      {"youngs_modulus", "youngs_modulus_Pa", "E_MPa", 1e6}};
  return kpis;
}

Json find_table4_entry(const Json& file, const std::string& code, const std::string& pointer) {
  const Json* list = &file;
  if (file.is_object() && file.contains("table4_experiments")) list = &file["table4_experiments"];
  if (list->is_object()) {
    if (list->value("code", "") == code) return *list;
  } else if (list->is_array()) {
    for (const auto& e : *list)
      if (e.is_object() && e.value("code", "") == code) return e;
  }
  throw InputError(pointer, "no pellet with code '" + code + "' in the targets file");
}

std::map<std::string, Target> read_test_targets(const Json& entry, const std::string& pointer) {
  std::map<std::string, Target> out;
  if (!entry.is_object()) throw InputError(pointer, "must be an object of [mean, sd] pairs");
  for (const auto& k : compression_kpis()) {
    if (!entry.contains(k.target_key)) continue;
    const Json& pair = entry[k.target_key];
    if (!pair.is_array() || pair.size() != 2 || !pair[0].is_number() || !pair[1].is_number())
      throw InputError(pointer + "/" + k.target_key, "must be [mean, standard deviation]");
    Target t{pair[0].get<double>() * k.target_to_si, pair[1].get<double>() * k.target_to_si};
    if (!(t.sd > 0.0))
      throw InputError(pointer + "/" + k.target_key, "needs a standard deviation > 0");
    out[k.name] = t;
  }
  return out;
}

}  // namespace pelletdem
