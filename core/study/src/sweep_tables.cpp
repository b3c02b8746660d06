// SPDX-License-Identifier: MIT
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>

#include "pelletdem/error.hpp"
#include "pelletdem/kpi_statistics.hpp"
#include "pelletdem/safe_text.hpp"
#include "pelletdem/sweep.hpp"

namespace pelletdem {
namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

/// Summary keys written per run, with their units in the column name.
struct KpiColumn {
  const char* column;
  const char* pointer;
};
constexpr KpiColumn kKpiColumns[] = {
    {"peak_stress_Pa", "/peak_stress_Pa"},
    {"strain_at_peak", "/strain_at_peak"},
    {"youngs_modulus_Pa", "/youngs_modulus_Pa"},
    {"peak_force_N", "/peak_force_N"},
    {"bonds_initial", "/bonds_initial"},
    {"coordination_number", "/coordination_number"},
    {"bonds_broken_at_peak", "/bonds_broken_at_peak/total"},
    {"broken_at_peak_tension", "/bonds_broken_at_peak/tension"},
    {"broken_at_peak_compression", "/bonds_broken_at_peak/compression"},
    {"broken_at_peak_shear", "/bonds_broken_at_peak/shear"},
    {"bonds_broken_at_end", "/bonds_broken"},
    {"steps", "/steps"},
    {"dt_s", "/dt_s"},
    {"max_kinetic_to_bond_energy", "/max_kinetic_to_bond_energy_10pct_to_peak"},
    {"impact_velocity_m_per_s", "/impact_velocity_m_per_s"},
    {"mass_specific_impact_energy_J_per_kg", "/mass_specific_impact_energy_J_per_kg"},
    {"max_contact_force_N", "/max_contact_force_N"},
    {"contact_duration_s", "/contact_duration_s"},
    {"restitution_largest_fragment", "/restitution_largest_fragment"},
    {"fragments", "/fragments/count"},
    {"largest_fragment_mass_fraction", "/fragments/largest_mass_fraction"},
    {"fines_mass_fraction", "/fragments/fines_mass_fraction"},
    {"damage_fraction", "/fragments/damage_fraction"},
    {"wall_time_s", "/wall_time_s"},
};

std::string number_or_empty(const Json& summary, const char* pointer) {
  const Json::json_pointer p(pointer);
  if (!summary.is_object() || !summary.contains(p) || !summary[p].is_number()) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", summary[p].get<double>());
  return buf;
}

std::string fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

/// Failure modes other than the built-in three that any run reported at its peak, sorted:
/// one broken_at_peak_<mode> column each.
std::vector<std::string> extra_modes(const std::vector<RunOutcome>& outcomes) {
  std::vector<std::string> names;
  const Json::json_pointer at_peak("/bonds_broken_at_peak");
  for (const RunOutcome& o : outcomes) {
    if (!o.summary.is_object() || !o.summary.contains(at_peak) || !o.summary[at_peak].is_object())
      continue;
    for (const auto& [name, count] : o.summary[at_peak].items()) {
      (void)count;
      if (name == "total" || name == "tension" || name == "compression" || name == "shear")
        continue;
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

void write_sweep_tables(const fs::path& dir, const std::string& title,
                        const std::vector<SweepParameter>& parameters,
                        const std::vector<SweepRun>& runs,
                        const std::vector<RunOutcome>& outcomes) {
  {
    std::ofstream csv(dir / "sweep.csv.tmp");
    csv << "index,point,run,label";
    for (const auto& p : parameters) csv << ',' << csv_field(p.name);
    csv << ",seed,packing_seed,status,stop_reason";
    for (const auto& k : kKpiColumns) csv << ',' << k.column;
    const std::vector<std::string> extra = extra_modes(outcomes);
    for (const auto& m : extra) csv << ",broken_at_peak_" << csv_field(m);
    csv << ",error\n";
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const SweepRun& r = runs[i];
      const RunOutcome& o = outcomes[i];
      csv << i << ',' << r.point << ',' << r.hash << ',' << csv_field(r.label);
      for (std::size_t k = 0; k < r.values.size(); ++k)
        csv << ',' << csv_field(parameters[k].display(r.values[k]));
      csv << ',' << r.seed << ',' << (r.packing_seed ? std::to_string(*r.packing_seed) : "") << ','
          << o.status << ',' << csv_field(o.stop_reason);
      for (const auto& k : kKpiColumns) csv << ',' << number_or_empty(o.summary, k.pointer);
      for (const auto& m : extra)
        csv << ',' << number_or_empty(o.summary, ("/bonds_broken_at_peak/" + m).c_str());
      csv << ',' << csv_field(o.error) << '\n';
    }
    csv.flush();
    if (!csv) throw IoError((dir / "sweep.csv").string());
  }
  fs::rename(dir / "sweep.csv.tmp", dir / "sweep.csv");

  // Per point and label: the realisation mean ± sd of the three KPIs.
  std::map<std::pair<std::size_t, std::string>, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < runs.size(); ++i) groups[{runs[i].point, runs[i].label}].push_back(i);
  std::ofstream md(dir / "sweep.md.tmp");
  md << "# " << markdown_cell(title) << "\n\n"
     << runs.size() << " runs; mean ± sample standard deviation over the realisations of each "
     << "point (n = finished runs).\n\n| point | ";
  for (const auto& p : parameters) md << markdown_cell(p.name) << " | ";
  md << "test | n | σ_f (MPa) | ε_f | E (MPa) | not finished |\n|";
  for (std::size_t k = 0; k < parameters.size() + 7; ++k) md << "---|";
  md << '\n';
  for (const auto& [key, members] : groups) {
    std::vector<double> sigma, eps, modulus;
    std::size_t unfinished = 0;
    for (std::size_t i : members) {
      const RunOutcome& o = outcomes[i];
      if (!o.finished()) {
        ++unfinished;
        continue;
      }
      if (o.summary.contains("peak_stress_Pa")) {
        sigma.push_back(o.summary["peak_stress_Pa"].get<double>() * 1e-6);
        eps.push_back(o.summary["strain_at_peak"].get<double>());
        modulus.push_back(o.summary["youngs_modulus_Pa"].get<double>() * 1e-6);
      }
    }
    md << "| " << key.first << " | ";
    const SweepRun& first = runs[members.front()];
    for (std::size_t k = 0; k < first.values.size(); ++k)
      md << markdown_cell(parameters[k].display(first.values[k], 4)) << " | ";
    const auto cell = [&](const std::vector<double>& x, int digits) {
      if (x.empty()) return std::string("–");
      const auto s = sample_statistics(x);
      return fixed(s.mean, digits) + " ± " + fixed(s.sd, digits);
    };
    md << (key.second.empty() ? "–" : markdown_cell(key.second)) << " | " << sigma.size() << " | "
       << cell(sigma, 2) << " | " << cell(eps, 4) << " | " << cell(modulus, 1) << " | "
       << unfinished << " |\n";
  }
  md.close();
  fs::rename(dir / "sweep.md.tmp", dir / "sweep.md");
}

}  // namespace pelletdem
