// SPDX-License-Identifier: MIT
#include "pelletdem/packing_report.hpp"

#include <algorithm>
#include <map>

#include "pelletdem/bond_creation.hpp"

namespace pelletdem {

std::vector<std::pair<double, double>> cumulative_mass_fractions(
    const std::vector<Sphere>& spheres) {
  std::map<double, double> volume_at;
  double total = 0.0;
  for (const auto& s : spheres) {
    const double v = s.radius * s.radius * s.radius;
    volume_at[s.radius] += v;
    total += v;
  }
  std::vector<std::pair<double, double>> out;
  double running = 0.0;
  for (const auto& [r, v] : volume_at) {
    running += v;
    out.emplace_back(r, running / total);
  }
  return out;
}

nlohmann::json packing_report(const std::vector<Sphere>& spheres,
                              const std::optional<CylinderContainer>& container,
                              std::optional<double> target_mass, const std::vector<double>& crms) {
  double r_min = spheres.front().radius, r_max = r_min, solid = 0.0;
  ParticleStore store;
  store.reserve(spheres.size());
  for (const auto& s : spheres) {
    r_min = std::min(r_min, s.radius);
    r_max = std::max(r_max, s.radius);
    solid += 4.0 / 3.0 * kPi * s.radius * s.radius * s.radius;
    store.add(ParticleInit{s.position, s.radius}, 1.0);
  }
  nlohmann::json report = {{"particles", spheres.size()},
                           {"min_radius_m", r_min},
                           {"max_radius_m", r_max},
                           {"solid_volume_m3", solid}};
  if (container) {
    report["container_volume_m3"] = container->volume();
    report["porosity"] = 1.0 - solid / container->volume();
  }
  if (target_mass) {
    report["target_mass_kg"] = *target_mass;
    report["particle_density_kg_m3"] = *target_mass / solid;
  }
  nlohmann::json cn = nlohmann::json::array();
  for (double crm : crms) {
    const auto bonds = find_bond_pairs(store, crm).size();
    cn.push_back({{"contact_radius_multiplier", crm},
                  {"bonds", bonds},
                  {"coordination_number",
                   static_cast<double>(bonds) / static_cast<double>(spheres.size())}});
  }
  report["coordination"] = cn;
  return report;
}

}  // namespace pelletdem
