// SPDX-License-Identifier: MIT
// A restored kernel state that does not fit the scenario is refused (StateFormatError), never
// run: here a state that claims created bonds for a scenario without a bond model, which would
// otherwise reach the (absent) bond model on the next step.
#include <catch2/catch.hpp>
#include <cstring>
#include <pelletdem/error.hpp>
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
