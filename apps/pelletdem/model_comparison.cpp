// SPDX-License-Identifier: MIT
#include "model_comparison.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "pelletdem/compression_protocol.hpp"
#include "pelletdem/error.hpp"
#include "pelletdem/random.hpp"
#include "pelletdem/safe_text.hpp"
#include "pelletdem/scenario.hpp"

namespace pelletdem {
namespace {

using Json = nlohmann::json;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// Touching chain of docs/theory.md §8: r = 0.2 mm at spacing 0.4 mm, r_b = r.
constexpr double kR = 0.2e-3, kL = 0.4e-3;

struct Reference {
  double youngs, poisson, tensile, compressive, shear;  // Pa
  double area() const { return kPi * kR * kR; }
  double inertia() const { return 0.25 * kPi * kR * kR * kR * kR; }
  double polar() const { return 2.0 * inertia(); }
  double shear_modulus() const { return youngs / (2.0 * (1.0 + poisson)); }
};

struct Model {
  std::string name;
  Json params, break_params, compression_params;
};

Json sphere(const Vec3& x, const Vec3& v = Vec3::Zero(), const Vec3& w = Vec3::Zero(),
            bool kinematic = false) {
  return {{"position", {x.x(), x.y(), x.z()}},
          {"radius", kR},
          {"velocity", {v.x(), v.y(), v.z()}},
          {"angular_velocity", {w.x(), w.y(), w.z()}},
          {"kinematic", kinematic}};
}

Json scenario(const Json& spheres, const Model& m, const Json& extra_params = Json::object(),
              double crm = 1.0001) {
  Json params = m.params;
  for (const auto& [k, v] : extra_params.items()) params[k] = v;
  return {{"name", "comparison"},
          {"materials",
           {{"grain", {{"youngs_modulus", 15e9}, {"poisson_ratio", 0.25}, {"density", 2500}}},
            {"steel", {{"youngs_modulus", 7.6e9}, {"poisson_ratio", 0.3}, {"density", 7850}}}}},
          {"interactions",
           {{{"materials", {"grain", "grain"}},
             {"friction", 0.5},
             {"rolling_friction", 0.0},
             {"restitution", 0.5}},
            {{"materials", {"grain", "steel"}},
             {"friction", 1.0},
             {"rolling_friction", 0.0},
             {"restitution", 1e-4}}}},
          {"particles", {{"material", "grain"}, {"inline", spheres}}},
          {"contact", {{"model", "hertz_mindlin"}}},
          {"bond", {{"model", m.name}, {"contact_radius_multiplier", crm}, {"params", params}}},
          {"domain", {{"min", {-0.05, -0.05, -0.05}}, {"max", {0.05, 0.05, 0.05}}}},
          {"stop", {{"max_steps", 1}}}};
}

Run build(const Json& doc, const PluginRegistry& registry) {
  // load_scenario may load plugins named by a scenario; ours name none, so a const registry
  // suffices.
  auto scenario_doc = load_scenario(doc, ".", const_cast<PluginRegistry&>(registry));
  return build_run(scenario_doc, registry);
}

ComparisonRow row(const std::string& c, const Model& m, const std::string& q, double measured,
                  double reference, double tolerance) {
  ComparisonRow r{c, m.name, q, measured, reference, 0.0, tolerance, "info"};
  if (std::isnan(reference)) return r;
  r.error =
      reference != 0.0 ? std::abs(measured - reference) / std::abs(reference) : std::abs(measured);
  r.verdict = std::isfinite(measured) && r.error <= tolerance ? "pass" : "fail";
  return r;
}

Json chain(int count, const Vec3& tip_force, const Vec3& tip_torque) {
  Json s = Json::array();
  for (int k = 0; k < count; ++k) {
    Json e = sphere(Vec3(k * kL, 0, 0), Vec3::Zero(), Vec3::Zero(), k == 0);
    if (k == count - 1) {
      e["applied_force"] = {tip_force.x(), tip_force.y(), tip_force.z()};
      e["applied_torque"] = {tip_torque.x(), tip_torque.y(), tip_torque.z()};
    }
    s.push_back(e);
  }
  return s;
}

void axial_pull(const Model& m, const Reference& ref, const PluginRegistry& reg,
                std::vector<ComparisonRow>& out) {
  auto run = build(scenario({sphere(Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), true),
                             sphere(Vec3(kL, 0, 0), Vec3(1e-3, 0, 0), Vec3::Zero(), true)},
                            m),
                   reg);
  auto& sim = run.simulation;
  while (sim->particles.position[1].x() - kL < 1e-6) sim->step();
  const double stretch = sim->particles.position[1].x() - kL;
  out.push_back(row("axial_pull", m, "axial stiffness (N/m)",
                    -sim->particles.force[1].x() / stretch, ref.youngs * ref.area() / kL, 1e-6));
}

void cantilever(const Model& m, const Reference& ref, const PluginRegistry& reg,
                std::vector<ComparisonRow>& out) {
  const double p = 1e-4, lt = 10 * kL;
  Json doc = scenario(chain(11, Vec3(0, p, 0), Vec3::Zero()), m);
  doc["damping"] = {{"local_nonviscous", 0.7}};
  auto run = build(doc, reg);
  auto& sim = run.simulation;
  for (int n = 0; n < 120000; ++n) sim->step();
  const double theory = p * lt * lt * lt / (3.0 * ref.youngs * ref.inertia()) +
                        p * lt * (10.0 / 9.0) / (ref.shear_modulus() * ref.area());
  out.push_back(row("cantilever", m, "tip deflection (m), Timoshenko theory",
                    sim->particles.position[10].y(), theory, 1e-3));
}

void torsion(const Model& m, const Reference& ref, const PluginRegistry& reg,
             std::vector<ComparisonRow>& out) {
  const double t = 1e-6;
  Json doc = scenario(chain(11, Vec3::Zero(), Vec3(t, 0, 0)), m);
  doc["damping"] = {{"local_nonviscous", 0.7}};
  auto run = build(doc, reg);
  auto& sim = run.simulation;
  double twist = 0.0;
  for (int n = 0; n < 60000; ++n) {
    sim->step();
    twist += sim->dt * sim->particles.angular_velocity[10].x();
  }
  out.push_back(row("torsion", m, "tip twist (rad)", twist,
                    t * 10 * kL / (ref.shear_modulus() * ref.polar()), 1e-3));
}

/// Drives a pair until its bond breaks; returns the measured quantity of the last loaded step.
void break_case(const std::string& name, const Model& m, const Vec3& v, const Vec3& wa,
                const Vec3& wb, const std::string& expected_mode, double reference,
                const std::string& quantity, double (*measure)(const Simulation&),
                const PluginRegistry& reg, std::vector<ComparisonRow>& out) {
  auto run = build(
      scenario({sphere(Vec3::Zero(), Vec3::Zero(), wa, true), sphere(Vec3(kL, 0, 0), v, wb, true)},
               m, m.break_params),
      reg);
  auto& sim = run.simulation;
  double last = 0.0;
  // Up to 3× the analytic elongation of the weakest reference mode, and never more than a
  // quarter of the bond length (a model without that failure mode must not drive the
  // spheres through each other).
  for (int n = 0; n < 2000000 && sim->breaks.empty() &&
                  std::abs(sim->particles.position[1].x() - kL) < 0.25 * kL;
       ++n) {
    last = measure(*sim);
    sim->step();
  }
  if (sim->breaks.empty()) {
    ComparisonRow r = row(name, m, quantity + ": no break", kNaN, reference, 0.0);
    r.verdict = "no break";
    out.push_back(r);
    return;
  }
  ComparisonRow r = row(name, m, quantity, last, reference, 2e-3);
  // Exactly the expected mode, by the name the model declares (flags follow its own order).
  const std::string met = mode_names(sim->failure_modes(), sim->breaks.front().event.modes);
  if (met != expected_mode) r.verdict = "fail (broke in " + met + ")";
  out.push_back(r);
}

double axial_force(const Simulation& s) {
  return std::abs(s.particles.force[1].x());
}
double twisting_moment(const Simulation& s) {
  return std::abs(s.particles.torque[1].x());
}

void objectivity(const Model& m, const PluginRegistry& reg, std::vector<ComparisonRow>& out,
                 const Reference& ref) {
  const Vec3 x[3] = {Vec3::Zero(), Vec3(kL, 0, 0), Vec3(kL, kL, 0)};
  auto run = build(scenario({sphere(x[0], Vec3::Zero(), Vec3::Zero(), true),
                             sphere(x[1], Vec3::Zero(), Vec3::Zero(), true),
                             sphere(x[2], Vec3::Zero(), Vec3::Zero(), true)},
                            m),
                   reg);
  auto& sim = run.simulation;
  sim->keep_bond_loads(true);
  const Vec3 axis = Vec3(1, 2, 3).normalized(), centre = (x[0] + x[1] + x[2]) / 3.0;
  const double step_angle = 2.0 * kPi / 1000.0;
  double worst = 0.0;
  for (int n = 1; n <= 1000; ++n) {
    const Eigen::AngleAxisd rot(step_angle * n, axis);
    for (Index i = 0; i < 3; ++i) {
      sim->particles.velocity[i] =
          (centre + rot * (x[i] - centre) - sim->particles.position[i]) / sim->dt;
      sim->particles.angular_velocity[i] = axis * (step_angle / sim->dt);
    }
    sim->step();
    for (std::size_t b = 0; b < sim->bonds.size(); ++b) {
      worst = std::max(worst, sim->bonds.force_on_first[b].norm() / (ref.youngs * ref.area()));
    }
  }
  out.push_back(row("objectivity", m, "max |F|/(E_b A) under rigid rotation", worst, 0.0, 1e-5));
}

void compression(const Model& m, const Json& settings, const PluginRegistry& reg,
                 std::vector<ComparisonRow>& out) {
  Rng rng(settings.value("seed", 9));
  Json spheres = Json::array();
  const int nx = settings.value("counts", Json::array({4, 4, 8}))[0],
            nz = settings.value("counts", Json::array({4, 4, 8}))[2];
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < nx; ++y)
      for (int xx = 0; xx < nx; ++xx) {
        const Vec3 p = 0.42e-3 * Vec3(xx, y, z) +
                       5e-6 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
        Json s = sphere(p);
        s["radius"] = kR * (1.0 + 0.04 * rng.uniform(-1, 1));
        spheres.push_back(s);
      }
  Json doc = scenario(spheres, m, m.compression_params, 1.2);
  doc["protocol"] = {{"type", "uniaxial"},
                     {"plate_material", "steel"},
                     {"closing_speed", 0.05},
                     {"sample_every_closing", 1e-6},
                     {"pellet_diameter", 2.0 * nx * 0.42e-3 / std::sqrt(kPi)}};
  doc["stop"] = {{"max_wall_time", 600}};
  auto run = build(doc, reg);
  auto& sim = run.simulation;
  for (int n = 0; n < 20000000 && !run.protocol->finished(); ++n) {
    sim->step();
    run.protocol->after_step(*sim);
  }
  auto* proto = dynamic_cast<CompressionProtocol*>(run.protocol.get());
  std::vector<CurvePoint> pts;
  for (const auto& s : proto->samples()) pts.push_back({s.strain, s.stress});
  const CurveAnalysis a = analyze_curve(pts);
  const auto modes = sim->breaks_by_mode();
  const double total = static_cast<double>(std::max<std::size_t>(1, sim->breaks.size()));
  out.push_back(row("compression", m, "peak stress (Pa)", a.peak_stress, kNaN, 0));
  out.push_back(row("compression", m, "strain at peak", a.strain_at_peak, kNaN, 0));
  out.push_back(row("compression", m, "Young's modulus (Pa)", a.youngs_modulus, kNaN, 0));
  out.push_back(
      row("compression", m, "broken bonds at end / initial",
          static_cast<double>(sim->breaks.size()) / static_cast<double>(sim->bonds_initial()), kNaN,
          0));
  // Every model's own modes (parallel_bond has no compressive failure).
  for (std::size_t k = 0; k < modes.size(); ++k) {
    out.push_back(row("compression", m, "fraction of breaks in " + sim->failure_modes()[k].name,
                      static_cast<double>(modes[k]) / total, kNaN, 0));
  }
}

}  // namespace

const std::vector<std::string>& comparison_cases() {
  static const std::vector<std::string> names{"axial_pull",    "cantilever",        "torsion",
                                              "break_tension", "break_compression", "break_shear",
                                              "objectivity",   "compression"};
  return names;
}

std::vector<ComparisonRow> run_comparison(const Json& suite, const PluginRegistry& registry) {
  const Json& r = suite.at("reference");
  const Reference ref{r.at("youngs_modulus").get<double>(), r.at("poisson_ratio").get<double>(),
                      r.at("tensile_strength").get<double>(),
                      r.at("compressive_strength").get<double>(),
                      r.at("shear_strength").get<double>()};
  std::vector<Model> models;
  for (const auto& m : suite.at("models")) {
    models.push_back({m.at("model").get<std::string>(), m.value("params", Json::object()),
                      m.value("break_params", Json::object()),
                      m.value("compression_params", Json::object())});
  }
  std::vector<ComparisonRow> out;
  for (const auto& name : suite.at("cases")) {
    const std::string c = name.get<std::string>();
    if (std::find(comparison_cases().begin(), comparison_cases().end(), c) ==
        comparison_cases().end()) {
      throw InputError("/cases", "unknown case '" + c + "'");
    }
    for (const auto& m : models) {
      try {
        if (c == "axial_pull")
          axial_pull(m, ref, registry, out);
        else if (c == "cantilever")
          cantilever(m, ref, registry, out);
        else if (c == "torsion")
          torsion(m, ref, registry, out);
        else if (c == "break_tension")
          break_case(c, m, Vec3(1e-2, 0, 0), Vec3::Zero(), Vec3::Zero(), "tension",
                     ref.tensile * ref.area(), "axial force at break (N)", &axial_force, registry,
                     out);
        else if (c == "break_compression")
          break_case(c, m, Vec3(-1e-2, 0, 0), Vec3::Zero(), Vec3::Zero(), "compression",
                     ref.compressive * ref.area(), "axial force at break (N)", &axial_force,
                     registry, out);
        else if (c == "break_shear")
          break_case(c, m, Vec3::Zero(), Vec3::Zero(), Vec3(100.0, 0, 0), "shear",
                     ref.shear * ref.polar() / kR, "twisting moment at break (N m)",
                     &twisting_moment, registry, out);
        else if (c == "objectivity")
          objectivity(m, registry, out, ref);
        else if (c == "compression")
          compression(m, suite.value("compression", Json::object()), registry, out);
      } catch (const InputError&) {
        throw;  // the suite itself is wrong
      } catch (const std::exception& e) {
        // A model that cannot do a case (e.g. a central spring has no bending stiffness) gets a row
        // saying so.
        ComparisonRow failed{c,   m.name, std::string("run stopped: ") + e.what(), kNaN, kNaN, 0.0,
                             0.0, "error"};
        out.push_back(failed);
      }
    }
  }
  return out;
}

void write_comparison(const std::vector<ComparisonRow>& rows, OutputDirectory& out) {
  std::ofstream csv(out.file("comparison.csv"));
  csv.precision(10);
  csv << "case,model,quantity,measured,reference,error,tolerance,verdict\n";
  std::ofstream md(out.file("comparison.md"));
  md.precision(5);
  md << "| case | model | quantity | measured | reference | error | verdict "
        "|\n|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    csv << csv_field(r.case_name) << ',' << csv_field(r.model) << ',' << csv_field(r.quantity)
        << ',' << r.measured << ',' << r.reference << ',' << r.error << ',' << r.tolerance << ','
        << r.verdict << '\n';
    md << "| " << markdown_cell(r.case_name) << " | " << markdown_cell(r.model) << " | "
       << markdown_cell(r.quantity) << " | " << r.measured << " | ";
    if (std::isnan(r.reference))
      md << "– | – | ";
    else
      md << r.reference << " | " << r.error << " | ";
    md << r.verdict << " |\n";
  }
}

}  // namespace pelletdem
