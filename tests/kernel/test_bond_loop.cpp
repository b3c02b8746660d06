// SPDX-License-Identifier: MIT
// The SDK bond loop (pelletdem/bond_loop.hpp) around a central linear spring, checked against
// its analytic stability bound and break step; and the kernel's side of the bond interface:
// it alone marks breaks, and refuses a model that reports an impossible break or declares
// malformed failure modes.
#include <omp.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <pelletdem/bond_loop.hpp>
#include <pelletdem/random.hpp>
#include <pelletdem/simulation.hpp>

#include "test_support.hpp"

using namespace pelletdem;

namespace {

/// N = k (L − L0), tension > 0; fails in tension when N ≥ F_t.
struct SpringLaw {
  static constexpr std::size_t state_size = 2;
  double k = 0.0, limit = 0.0;
  void configure(const nlohmann::json& p) {
    k = p.at("k").get<double>();
    limit = p.at("limit").get<double>();
  }
  std::vector<FailureMode> failure_modes() const { return {{"tension", "N"}}; }
  void init(const BondEnds& e, KeyedRng&, double* s) const { s[0] = (e.b.x - e.a.x).norm(); }
  BondLoads advance(const BondEnds& e, double, double* s) const {
    const Vec3 d = e.b.x - e.a.x;
    s[1] = d.norm() - s[0];
    const Vec3 f = k * s[1] * d.normalized();
    return {f, Vec3::Zero(), Vec3::Zero()};
  }
  void measure(const double* s, BondMeasure& m) const {
    m.value[0] = k * s[1];
    m.limit[0] = limit;
  }
  double energy(const double* s) const { return 0.5 * k * s[1] * s[1]; }
};

constexpr double kR = 1e-3;

/// Two touching spheres (the second moving away at v), bonded by the built-in beam, at the
/// first step (creation_time > 0) or at build.
std::unique_ptr<Simulation> pulled_pair(double v, bool bond_at_first_step = false) {
  auto doc = test::bonded_scenario(nlohmann::json::array(
      {test::sphere(Vec3::Zero(), kR, Vec3::Zero(), Vec3::Zero(), true),
       test::sphere(Vec3(2 * kR, 0, 0), kR, Vec3(v, 0, 0), Vec3::Zero(), true)}));
  if (bond_at_first_step) doc["bond"]["creation_time"] = 1e-12;
  return test::build(doc);
}

PluginHandle<BondModel> loop_of(const nlohmann::json& params) {
  auto model = std::make_unique<BondLoop<SpringLaw>>();
  model->configure(params);
  return PluginHandle<BondModel>(nullptr, std::move(model));
}

}  // namespace

TEST_CASE("BondLoop: the stability bound of a spring law is the analytic pair bound",
          "[bond][sdk]") {
  auto sim = pulled_pair(0.0);
  const double k = 2e5;
  BondLoop<SpringLaw> loop;
  loop.configure({{"k", k}, {"limit", 1.0}});
  loop.initialize(sim->particles, sim->bonds, 1);
  // One bond, z = 1 at each end: Δt = 2/sqrt(k(1/m_α + 1/m_β)), probed through the law to 1e-6.
  const double m = sim->particles.mass[0];
  const double expected = 2.0 / std::sqrt(k * (2.0 / m));
  CHECK(loop.critical_timestep(sim->particles, sim->bonds) == Approx(expected).epsilon(1e-6));
}

TEST_CASE("BondLoop: a spring law breaks in the step its force reaches the limit, once",
          "[bond][sdk]") {
  const double v = 0.01, k = 2e5, limit = 0.05;
  // The bonds form at the first step, with the law: failure modes, state and bound come from it.
  auto fresh = pulled_pair(v, true);
  REQUIRE(!fresh->bonds_created());
  fresh->bond_model = loop_of({{"k", k}, {"limit", limit}});
  fresh->bond_info.name = "spring_law";
  fresh->step();
  REQUIRE(fresh->bonds_created());
  REQUIRE(fresh->failure_modes().size() == 1);
  CHECK(fresh->failure_modes()[0].unit == "N");
  const double stretch_at_break = limit / k;
  const double t_break = stretch_at_break / v;
  while (fresh->breaks.empty() && fresh->time() < 2.0 * t_break) fresh->step();
  REQUIRE(fresh->breaks.size() == 1);
  const BreakRecord& r = fresh->breaks.front();
  CHECK(r.event.modes == mode_flag(0));
  CHECK(r.event.measure[0] >= limit);
  CHECK(r.event.measure[0] < limit + k * v * fresh->dt * 1.0000001);  // within one step
  CHECK(r.event.limit[0] == limit);
  CHECK(r.event.released_energy == Approx(0.5 * r.event.measure[0] * r.event.measure[0] / k));
  CHECK(!fresh->bonds.intact()[0]);
  CHECK(fresh->breaks_by_mode() == std::vector<std::size_t>{1});
  for (int n = 0; n < 100; ++n) fresh->step();
  CHECK(fresh->breaks.size() == 1);  // never re-formed, never broken twice
}

namespace {

/// A model that reports every bond as broken in every step (its second report is impossible).
class BreaksTwice final : public BondModel {
 public:
  std::vector<FailureMode> modes{{"tension", "Pa"}};
  void configure(const nlohmann::json&) override {}
  std::vector<FailureMode> failure_modes() const override { return modes; }
  void initialize(const ParticleStore&, BondStore&, std::uint64_t) override {}
  void evaluate(const BondContext&, BondStore& bonds, std::vector<BreakEvent>& breaks) override {
    for (std::size_t b = 0; b < bonds.size(); ++b) breaks.push_back(BreakEvent{b, 1, {}, {}, 0.0});
  }
  double critical_timestep(const ParticleStore&, const BondStore&) const override { return 1.0; }
  double strain_energy(const BondStore&) const override { return 0.0; }
  void stress_ratios(const BondStore& bonds, std::size_t, std::vector<double>& out) const override {
    out.assign(bonds.size(), 0.0);
  }
  std::vector<double> save_state() const override { return {}; }
  void restore_state(const std::vector<double>&, const BondStore&) override {}
};

/// The spring loop, handing its ranges no beside work: as a model that sums its loads without
/// BondLoadSums would, so the kernel runs the contact pipeline itself, after evaluate.
class WithoutBeside final : public BondModel {
 public:
  explicit WithoutBeside(const nlohmann::json& params) { inner_.configure(params); }
  void configure(const nlohmann::json& params) override { inner_.configure(params); }
  std::vector<FailureMode> failure_modes() const override { return inner_.failure_modes(); }
  void initialize(const ParticleStore& p, BondStore& bonds, std::uint64_t seed) override {
    inner_.initialize(p, bonds, seed);
  }
  void evaluate(const BondContext& ctx, BondStore& bonds,
                std::vector<BreakEvent>& breaks) override {
    BondContext without = ctx;
    without.loads.beside = nullptr;
    without.loads.beside_data = nullptr;
    inner_.evaluate(without, bonds, breaks);
  }
  double critical_timestep(const ParticleStore& p, const BondStore& bonds) const override {
    return inner_.critical_timestep(p, bonds);
  }
  double strain_energy(const BondStore& bonds) const override {
    return inner_.strain_energy(bonds);
  }
  void stress_ratios(const BondStore& bonds, std::size_t mode,
                     std::vector<double>& out) const override {
    inner_.stress_ratios(bonds, mode, out);
  }
  std::vector<double> save_state() const override { return inner_.save_state(); }
  void restore_state(const std::vector<double>& state, const BondStore& bonds) override {
    inner_.restore_state(state, bonds);
  }

 private:
  BondLoop<SpringLaw> inner_;
};

}  // namespace

TEST_CASE(
    "Contacts evaluated beside the bond ranges give the bits of contacts evaluated after "
    "them, and of a neighbour list rebuilt every step, on 1, 2 and 3 threads",
    "[bond][kernel][determinism][threads]") {
  // A bonded cube of overlapping spheres thrown inwards, on a plate: bonds break, pairs touch,
  // and the plate touches the cube, so both contact batches are in use
  // while the bonds are evaluated.
  Rng rng(31);
  const auto spheres = test::jittered_cube(6, 0.395e-3, 0.2e-3, rng, [&](const Vec3& pos) {
    const Vec3 inward = -1000.0 * (pos - Vec3::Constant(0.395e-3 * 2.5));
    return Vec3(inward + 0.5 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)));
  });
  auto doc = test::bonded_scenario(spheres, 1.2);
  doc["bond"]["creation_time"] = 1e-12;  // at the first step, by the model set below
  doc["domain"] = {{"min", {-0.1, -0.1, -0.1}}, {"max", {0.1, 0.1, 0.1}}};
  doc["geometry"] = {{{"name", "floor"},
                      {"model", "plane"},
                      {"material", "grain"},
                      {"params", {{"point", {0.0, 0.0, -0.205e-3}}, {"normal", {0.0, 0.0, 1.0}}}}}};
  const nlohmann::json params{{"k", 2e4}, {"limit", 0.05}};
  const int threads_before = omp_get_max_threads();
  // With contact while bonded, the overlapping bonded pairs touch as well; without, the pairs
  // of broken bonds join the neighbour list as they break (after the scatter), and must give
  // the contacts of a list rebuilt at every step.
  for (const bool while_bonded : {true, false}) {
    doc["bond"]["contact_while_bonded"] = while_bonded;
    std::vector<Vec3> reference;
    for (const int mode : {0, 1, 2}) {  // beside; after; beside, the list rebuilt every step
      const bool beside = mode != 1, rebuilt = mode == 2;
      for (const int threads : {1, 2, 3}) {
        INFO((while_bonded ? "contact while bonded, " : "contact once broken, ")
             << (beside ? "beside" : "after") << (rebuilt ? ", rebuilt every step" : "") << ", "
             << threads << " threads");
        omp_set_num_threads(threads);
        auto sim = test::build(doc);
        if (beside)
          sim->bond_model = loop_of(params);
        else
          sim->bond_model =
              PluginHandle<BondModel>(nullptr, std::make_unique<WithoutBeside>(params));
        sim->bond_info.name = "spring";
        std::size_t pairs = 0, walls = 0, slots = 0;
        for (int n = 0; n < 2000; ++n) {
          if (rebuilt) sim->neighbors.invalidate();
          sim->step();
          pairs = std::max(pairs, sim->pair_contacts().size());
          walls = std::max(walls, sim->wall_contacts().size());
          slots = std::max(slots, sim->neighbors.size());
        }
        CHECK(sim->breaks.size() > 10);
        CHECK(pairs > 10);
        CHECK(walls > 5);
        CHECK(slots <= 4096);  // few enough for the contacts to run beside the bonds
        CHECK(walls <= 1024);
        std::vector<Vec3> state = sim->particles.position;
        state.insert(state.end(), sim->particles.velocity.begin(), sim->particles.velocity.end());
        state.insert(state.end(), sim->particles.angular_velocity.begin(),
                     sim->particles.angular_velocity.end());
        if (reference.empty()) reference = state;
        CHECK(test::same_bits(state, reference));
      }
    }
  }
  omp_set_num_threads(threads_before);
}

TEST_CASE("The kernel marks breaks and refuses a bond model that reports a broken bond again",
          "[bond][kernel]") {
  auto sim = pulled_pair(0.0);
  sim->bond_model = PluginHandle<BondModel>(nullptr, std::make_unique<BreaksTwice>());
  sim->bond_info.name = "breaks_twice";
  sim->step();  // first report: a valid break, marked by the kernel
  CHECK(sim->breaks.size() == 1);
  CHECK(!sim->bonds.intact()[0]);
  try {
    sim->step();
    FAIL("a second break of bond 0 was accepted");
  } catch (const RunError& e) {
    CHECK(std::string(e.what()).find("breaks_twice") != std::string::npos);
    CHECK(std::string(e.what()).find("invalid break (bond 0") != std::string::npos);
  }
}

TEST_CASE("The kernel refuses malformed failure-mode declarations, naming the model",
          "[bond][kernel]") {
  const std::vector<std::vector<FailureMode>> bad = {
      {},
      {{"Tension", "Pa"}},
      {{"tension", ""}},
      {{"tension", "Pa"}, {"tension", "Pa"}},
      std::vector<FailureMode>(kMaxFailureModes + 1, FailureMode{"m", "Pa"})};
  for (const auto& modes : bad) {
    auto sim = pulled_pair(0.0);
    auto model = std::make_unique<BreaksTwice>();
    model->modes = modes;
    sim->bond_model = PluginHandle<BondModel>(nullptr, std::move(model));
    sim->bond_info.name = "declares_badly";
    CHECK_THROWS_WITH(sim->initialize(), Catch::Contains("bond model 'declares_badly' declares"));
  }
}
