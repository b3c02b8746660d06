// SPDX-License-Identifier: MIT
// A restored kernel state that does not fit the scenario is refused (StateFormatError), never
// run: here a state that claims created bonds for a scenario without a bond model, which would
// otherwise reach the (absent) bond model on the next step.
#include <catch2/catch.hpp>
#include <cstring>
#include <pelletdem/error.hpp>
#include <pelletdem/random.hpp>
#include <pelletdem/simulation.hpp>
#include <pelletdem/state_archive.hpp>

#include "test_support.hpp"

using namespace pelletdem;

namespace {

/// The state of `doc` after one step.
std::vector<char> state_after_one_step(const nlohmann::json& doc) {
  auto sim = test::build(doc);
  sim->step();
  StateWriter out;
  sim->save_state(out);
  return out.bytes();
}

/// Restores `bytes` into a fresh simulation of `doc` and steps once.
void restore_and_step(const nlohmann::json& doc, const std::vector<char>& bytes) {
  auto sim = test::build(doc);
  StateReader in(bytes.data(), bytes.size());
  sim->restore_state(in);
  sim->step();
}

/// A fresh simulation of `doc` refuses `bytes` with a message containing `why`.
void check_refused(const nlohmann::json& doc, const std::vector<char>& bytes,
                   const std::string& why) {
  auto sim = test::build(doc);
  StateReader in(bytes.data(), bytes.size());
  try {
    sim->restore_state(in);
    FAIL("the state was accepted; expected a refusal naming: " << why);
  } catch (const StateFormatError& e) {
    CHECK(std::string(e.what()).find(why) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("A restored state with bonds is refused by a scenario without a bond model",
          "[checkpoint][kernel]") {
  const nlohmann::json doc = test::minimal_scenario();
  REQUIRE(!doc.contains("bond"));
  std::vector<char> bytes = state_after_one_step(doc);
  // An unbonded state ends with its two bond flags: a bond model (0), bonds created (0).
  REQUIRE(bytes.size() >= 2);
  REQUIRE(bytes[bytes.size() - 2] == 0);
  REQUIRE(bytes.back() == 0);
  restore_and_step(doc, bytes);  // unchanged, it restores and steps
  bytes.back() = 1;
  check_refused(doc, bytes, "no bond model");
}

TEST_CASE("A restored state whose per-particle bond lists lost an entry is refused",
          "[checkpoint][kernel]") {
  // A chain of four touching spheres: three bonds, so the bond lists hold 2 · 3 = 6 entries and
  // the last offset is 6. Dropping the last entry (and making the last offset 5) leaves lists
  // that are sorted and in range, so only "two entries a bond" tells that one bond end would no
  // longer get its load.
  nlohmann::json spheres = nlohmann::json::array();
  for (int k = 0; k < 4; ++k) spheres.push_back(test::sphere(Vec3(0.4e-3 * k, 0.0, 0.0), 0.2e-3));
  const nlohmann::json doc = test::bonded_scenario(spheres);
  auto sim = test::build(doc);
  sim->step();
  REQUIRE(sim->bonds.size() == 3);
  StateWriter out;
  sim->save_state(out);
  std::vector<char> bytes = out.bytes();
  // The offsets end with 6 and the entries vector follows with its length, 6.
  const auto word = [&](std::size_t at) {
    std::uint64_t w;
    std::memcpy(&w, bytes.data() + at, sizeof w);
    return w;
  };
  std::vector<std::size_t> found;
  for (std::size_t at = 0; at + 16 <= bytes.size(); ++at)
    if (word(at) == 6 && word(at + 8) == 6) found.push_back(at);
  REQUIRE(found.size() == 1);
  restore_and_step(doc, bytes);  // unchanged, it restores and steps
  const std::uint64_t five = 5;
  std::memcpy(bytes.data() + found[0], &five, sizeof five);
  std::memcpy(bytes.data() + found[0] + 8, &five, sizeof five);
  const std::size_t last_entry = found[0] + 16 + 5 * 8;
  bytes.erase(bytes.begin() + static_cast<std::ptrdiff_t>(last_entry),
              bytes.begin() + static_cast<std::ptrdiff_t>(last_entry + 8));
  check_refused(doc, bytes, "bond lists are inconsistent");
}

TEST_CASE("A checkpoint restores exactly whether the saving and the resumed run keep bond loads",
          "[checkpoint][kernel]") {
  // A bonded cluster thrown apart (bonds break), saved after 200 steps by a run that keeps the
  // per-bond loads and by one that does not; each state resumed both ways, 100 steps on, against
  // the uninterrupted run.
  Rng rng(12);
  nlohmann::json spheres = nlohmann::json::array();
  for (int k = 0; k < 64; ++k) {
    const Vec3 pos = 0.42e-3 * Vec3(k % 4, (k / 4) % 4, k / 16);
    spheres.push_back(test::sphere(
        pos, 0.2e-3, 3.0 * Vec3(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1))));
  }
  const nlohmann::json doc = test::bonded_scenario(spheres, 1.2, {{"breakage", true}});
  auto uninterrupted = test::build(doc);
  for (int n = 0; n < 300; ++n) uninterrupted->step();
  const std::vector<Vec3> expected = uninterrupted->particles.position;
  const auto same = [](const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
  };
  std::vector<std::vector<char>> saved;
  std::size_t bonds = 0;
  for (const bool keep : {false, true}) {
    auto sim = test::build(doc);
    sim->keep_bond_loads(keep);
    for (int n = 0; n < 200; ++n) sim->step();
    bonds = sim->bonds.size();
    StateWriter out;
    sim->save_state(out);
    saved.push_back(out.bytes());
  }
  REQUIRE(bonds > 100);
  CHECK(uninterrupted->breaks.size() > 5);
  // The kept state carries three vectors a bond more.
  CHECK(saved[1].size() == saved[0].size() + 3 * sizeof(Vec3) * bonds);
  for (std::size_t s = 0; s < saved.size(); ++s) {
    for (const bool keep : {false, true}) {
      INFO("saved " << (s == 1 ? "with" : "without") << " the loads, resumed "
                    << (keep ? "keeping" : "not keeping") << " them");
      auto sim = test::build(doc);
      sim->keep_bond_loads(keep);
      StateReader in(saved[s].data(), saved[s].size());
      sim->restore_state(in);
      CHECK(sim->bonds.loads_kept() == keep);
      CHECK(sim->bonds.force_on_first.size() == (keep ? bonds : 0));
      for (int n = 0; n < 100; ++n) sim->step();
      CHECK(same(sim->particles.position, expected));
    }
  }
}
