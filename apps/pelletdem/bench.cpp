// SPDX-License-Identifier: MIT
// Benchmark workloads (issue 7): (a) the 7965-sphere Table 3 pellet bonded at CRM 1.2,
// compressed uniaxially at 10 mm/s; (b) the 961-sphere pellet likewise; (c) a compacted bed of
// 8000 unbonded spheres (20×20×20, each pressed 1 % of its radius into its six neighbours, TMW
// materials of the same scenario, six confining walls of the same material), a Hertz–Mindlin
// workload with 22 800 sphere contacts and 2 400 wall contacts. Set-up is not timed; each repeat
// times `steps` steps; medians are reported. (d) an external packing with its own bond list (a
// LAMMPS data file, --packing) under (a)'s materials, bond law and protocol: the same pellet as in
// another code. (e) a bed of --pellets copies of the 961-sphere pellet, turned at random, falling
// into a box under gravity.
#include "bench.hpp"

#include <omp.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <pelletdem/error.hpp>
#include <pelletdem/pellet_copies.hpp>
#include <pelletdem/random.hpp>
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

constexpr int kSide = 20;
constexpr double kRadius = 0.2e-3, kSpacing = 2.0 * kRadius * (1.0 - 0.005);

/// 20×20×20 simple-cubic bed of r = 0.2 mm spheres at spacing 2r(1 − 0.005): every pair of
/// lattice neighbours overlaps by 1 % of r; a seeded jitter of ±0.05 % of r breaks the symmetry.
Json compacted_bed() {
  constexpr double r = kRadius, spacing = kSpacing;
  Rng rng(42);
  Json spheres = Json::array();
  for (int z = 0; z < kSide; ++z)
    for (int y = 0; y < kSide; ++y)
      for (int x = 0; x < kSide; ++x) {
        const auto jitter = [&] { return 5e-4 * r * rng.uniform(-1.0, 1.0); };
        spheres.push_back(
            {{"position", {x * spacing + jitter(), y * spacing + jitter(), z * spacing + jitter()}},
             {"radius", r}});
      }
  return spheres;
}

/// Six walls that press the bed's outer spheres by 1 % of r, so the bed stays compacted (without
/// them it springs apart within about 100 steps). They are of the grains' material: the paper's
/// plate restitution of 1e-4 on 2 400 contacts is a dashpot the time step does not resolve.
Json bed_walls() {
  const double low = -kRadius + 0.01 * kRadius, high = (kSide - 1) * kSpacing - low;
  Json walls = Json::array();
  for (int axis = 0; axis < 3; ++axis) {
    for (const double side : {-1.0, 1.0}) {
      Json point = {0.0, 0.0, 0.0}, normal = {0.0, 0.0, 0.0};
      point[axis] = side < 0 ? low : high;
      normal[axis] = -side;  // towards the spheres
      walls.push_back({{"name", "wall" + std::to_string(walls.size())},
                       {"model", "plane"},
                       {"material", "tmw"},
                       {"params", {{"point", point}, {"normal", normal}}}});
    }
  }
  return walls;
}

/// Workload e: `pellets` copies of the 961-sphere pellet (bonded at CRM 1.2 inside each copy
/// only), turned at random in the slots of a cubic box (pellet_copies.hpp), falling under gravity
/// onto the floor of an open box of five walls of the grains' material.
Json bed_of_pellets(Json pellet_doc, std::uint64_t pellets, const std::string& base,
                    PluginRegistry& registry) {
  pellet_doc["output"] = {{"vtk_frames", 0}};
  const Scenario one = load_scenario(pellet_doc, base, registry);
  const auto sim = build_simulation(one, registry);
  std::vector<Sphere> pellet;
  for (std::size_t i = 0; i < sim->particles.size(); ++i)
    pellet.push_back({sim->particles.position[i], sim->particles.radius[i]});
  const double slot = pellet_slot(pellet);
  const auto side = static_cast<std::uint64_t>(std::ceil(std::cbrt(static_cast<double>(pellets))));
  const double width = slot * static_cast<double>(side) * (1.0 + 1e-9);
  // The bed is the scenario's own /particles/copies (pellet_copies.hpp), as a user writes it.
  Json doc = pellet_doc;
  doc["name"] = "bed_of_" + std::to_string(pellets) + "_pellets";
  doc["particles"]["copies"] = {
      {"count", pellets}, {"min", {0.0, 0.0, 0.0}}, {"max", {width, width, width}}};
  doc["gravity"] = {0.0, 0.0, -9.81};
  doc["protocol"] = {{"type", "free"}};
  doc["stop"] = {{"end_time", 10.0}};
  doc["domain"] = {{"min", {-width, -width, -width}},
                   {"max", {2 * width, 2 * width, 3 * width}},
                   {"on_exit", "remove"}};
  Json walls = Json::array();
  const auto wall = [&](const std::string& name, Vec3 point, Vec3 normal) {
    walls.push_back({{"name", name},
                     {"model", "plane"},
                     {"material", "tmw"},
                     {"params",
                      {{"point", {point.x(), point.y(), point.z()}},
                       {"normal", {normal.x(), normal.y(), normal.z()}}}}});
  };
  wall("floor", Vec3::Zero(), Vec3::UnitZ());
  wall("x_low", Vec3::Zero(), Vec3::UnitX());
  wall("x_high", Vec3::Constant(width), -Vec3::UnitX());
  wall("y_low", Vec3::Zero(), Vec3::UnitY());
  wall("y_high", Vec3::Constant(width), -Vec3::UnitY());
  doc["geometry"] = walls;
  return doc;
}

}  // namespace

int run_bench(const BenchOptions& o) {
  if (!o.json.empty()) {  // refused before minutes of benchmarking, not after
    const auto parent = std::filesystem::absolute(o.json).parent_path();
    if (!std::filesystem::is_directory(parent))
      throw pelletdem::InputError("--json", "the directory " + parent.string() + " does not exist");
  }
  omp_set_num_threads(o.threads);
  PluginRegistry registry;
  registry.load_default_locations();
  Json report = Json::array();
  for (const auto& w : o.workloads) {
    Json doc;
    std::string label;
    if (w == "a") {
      doc = load(o.scenarios + "/tmw_7965_uniaxial_crm1.2.json");
      label = "7965 spheres, Timoshenko bonds, uniaxial";
    } else if (w == "c") {
      doc = load(o.scenarios + "/tmw_7965_uniaxial_crm1.2.json");
      label = "8000 spheres, compacted bed, Hertz-Mindlin only";
      doc["bond"] = nullptr;
      doc["particles"] = {{"material", "tmw"}, {"inline", compacted_bed()}};
      doc["protocol"] = {{"type", "free"}};
      doc["geometry"] = bed_walls();
      doc.erase("domain");
    } else if (w == "b") {
      doc = load(o.scenarios + "/tmw_961_uniaxial_crm1.2.json");
      label = "961 spheres, Timoshenko bonds, uniaxial";
    } else if (w == "d") {
      if (o.packing.empty())
        throw InputError("--packing", "workload d needs a LAMMPS data file (--packing FILE)");
      doc = load(o.scenarios + "/tmw_7965_uniaxial_crm1.2.json");
      label = "external packing " + std::filesystem::path(o.packing).filename().string() +
              ", its own bonds, Timoshenko bonds, uniaxial";
      doc["particles"] = {{"material", "tmw"},
                          {"file",
                           {{"path", std::filesystem::absolute(o.packing).string()},
                            {"format", "lammps_data"},
                            {"length_unit_m", o.length_unit_m}}}};
      doc["bond"].erase("contact_radius_multiplier");
      doc["bond"].erase("target_coordination_number");
      doc["bond"]["bonds_from_file"] = true;
    } else if (w == "e") {
      doc = bed_of_pellets(load(o.scenarios + "/tmw_961_uniaxial_crm1.2.json"), o.pellets,
                           o.scenarios, registry);
      label = std::to_string(o.pellets) + " copies of the 961-sphere pellet, falling into a box";
    } else {
      throw InputError("--workloads", "unknown workload '" + w + "' (a, b, c, d, e)");
    }
    doc["output"] = {{"vtk_frames", 0}};
    std::vector<double> rates, bond_rates, contact_rates, neighbor, contacts, bonds, integration;
    std::size_t particles = 0, bond_count = 0;
    for (int r = 0; r < o.repeats; ++r) {
      const Scenario scenario = load_scenario(doc, o.scenarios, registry);
      auto run = build_run(scenario, registry);
      auto& sim = run.simulation;
      // Close the plates until they touch a good part of the pellet, untimed, so contacts exist.
      for (int n = 0; n < 200; ++n) {
        sim->step();
        run.protocol->after_step(*sim);
      }
      const PhaseTimes before = sim->phase_times();
      std::size_t contact_evals = 0, bond_evals = 0;
      const auto t0 = std::chrono::steady_clock::now();
      for (int n = 0; n < o.steps; ++n) {
        sim->step();
        run.protocol->after_step(*sim);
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
  if (!o.json.empty()) {
    std::ofstream out(o.json);
    out << report.dump(2) << "\n";
    out.flush();
    if (!out) throw pelletdem::IoError(o.json);
  }
  return 0;
}

}  // namespace pelletdem::cli
