// SPDX-License-Identifier: MIT
// Benchmark workloads (issue 7): (a) the 7965-sphere Table 3 pellet bonded at CRM 1.2,
// compressed uniaxially at 10 mm/s; (b) the 961-sphere pellet likewise; (c) the 7965
// packing without bonds under the same plates, as a Hertz–Mindlin contact workload.
// Set-up is not timed; each repeat times `steps` steps; medians are reported.
#include "bench.hpp"

#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <pelletdem/error.hpp>
#include <pelletdem/scenario.hpp>

namespace pelletdem::cli {
namespace {

using Json = nlohmann::json;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

Json load(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError("/", "cannot open " + file + " (use --scenarios DIR)");
  return Json::parse(in);
}

}  // namespace

int run_bench(const BenchOptions& o) {
  omp_set_num_threads(o.threads);
  PluginRegistry registry;
  registry.load_default_locations();
  Json report = Json::array();
  for (const auto& w : o.workloads) {
    Json doc;
    std::string label;
    if (w == "a" || w == "c") {
      doc = load(o.scenarios + "/tmw_7965_uniaxial_crm1.2.json");
      label = w == "a" ? "7965 spheres, Timoshenko bonds, uniaxial"
                       : "7965 spheres, Hertz-Mindlin only, uniaxial";
      if (w == "c") doc["bond"] = nullptr;
    } else if (w == "b") {
      doc = load(o.scenarios + "/tmw_961_uniaxial_crm1.2.json");
      label = "961 spheres, Timoshenko bonds, uniaxial";
    } else {
      throw InputError("--workloads", "unknown workload '" + w + "' (a, b, c)");
    }
    doc["output"] = {{"vtk_frames", 0}};
    std::vector<double> rates, bond_rates, contact_rates, neighbor, contacts, bonds, integration;
    std::size_t particles = 0, bond_count = 0;
    for (int r = 0; r < o.repeats; ++r) {
      const Scenario scenario = load_scenario(doc, o.scenarios, registry);
      auto sim = build_simulation(scenario, registry);
      // Close the plates until they touch a good part of the pellet, untimed, so contacts exist.
      for (int n = 0; n < 200; ++n) {
        sim->step();
        sim->protocol->after_step(*sim);
      }
      const PhaseTimes before = sim->phase_times();
      std::size_t contact_evals = 0, bond_evals = 0;
      const auto t0 = std::chrono::steady_clock::now();
      for (int n = 0; n < o.steps; ++n) {
        sim->step();
        sim->protocol->after_step(*sim);
        contact_evals += sim->pair_contacts().size() + sim->wall_contacts().size();
        bond_evals += sim->bonds_created() ? sim->bonds_intact() : 0;
      }
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const PhaseTimes& after = sim->phase_times();
      rates.push_back(o.steps / seconds);
      bond_rates.push_back(static_cast<double>(bond_evals) / seconds);
      contact_rates.push_back(static_cast<double>(contact_evals) / seconds);
      neighbor.push_back((after.neighbor - before.neighbor) / seconds);
      contacts.push_back((after.contacts - before.contacts) / seconds);
      bonds.push_back((after.bonds - before.bonds) / seconds);
      integration.push_back((after.integration - before.integration) / seconds);
      particles = sim->particles.size();
      bond_count = sim->bonds_initial();
    }
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const double steps_per_s = median(rates);
    Json entry = {{"workload", w},
                  {"label", label},
                  {"threads", o.threads},
                  {"particles", particles},
                  {"bonds", bond_count},
                  {"steps", o.steps},
                  {"repeats", o.repeats},
                  {"steps_per_s", steps_per_s},
                  {"particle_steps_per_s", steps_per_s * static_cast<double>(particles)},
                  {"bond_evaluations_per_s", median(bond_rates)},
                  {"contact_evaluations_per_s", median(contact_rates)},
                  {"time_fraction",
                   {{"neighbor", median(neighbor)},
                    {"contacts", median(contacts)},
                    {"bonds", median(bonds)},
                    {"integration", median(integration)}}},
                  {"peak_memory_MB", static_cast<double>(usage.ru_maxrss) / 1024.0}};
    std::printf(
        "%s  [%s, %d thread(s)]\n  %.0f steps/s, %.3g particle-steps/s, %.3g bond evals/s, %.3g "
        "contact evals/s\n"
        "  time: neighbour %.1f %%, contacts %.1f %%, bonds %.1f %%, integration %.1f %%; peak "
        "memory %.0f MB\n",
        w.c_str(), label.c_str(), o.threads, steps_per_s,
        entry["particle_steps_per_s"].get<double>(), entry["bond_evaluations_per_s"].get<double>(),
        entry["contact_evaluations_per_s"].get<double>(), 100 * median(neighbor),
        100 * median(contacts), 100 * median(bonds), 100 * median(integration),
        entry["peak_memory_MB"].get<double>());
    report.push_back(entry);
  }
  if (!o.json.empty()) std::ofstream(o.json) << report.dump(2) << "\n";
  return 0;
}

}  // namespace pelletdem::cli
