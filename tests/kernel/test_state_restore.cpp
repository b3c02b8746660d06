// SPDX-License-Identifier: MIT
// A restored kernel state that does not fit the scenario is refused (StateFormatError), never
// run: here a state that claims created bonds for a scenario without a bond model, which would
// otherwise reach the (absent) bond model on the next step.
#include <catch2/catch.hpp>
#include <pelletdem/error.hpp>
#include <pelletdem/simulation.hpp>
#include <pelletdem/state_archive.hpp>

#include "test_support.hpp"

using namespace pelletdem;

TEST_CASE("A restored state with bonds is refused by a scenario without a bond model",
          "[checkpoint][kernel]") {
  const nlohmann::json doc = test::minimal_scenario();
  REQUIRE(!doc.contains("bond"));
  auto sim = test::build(doc);
  sim->step();
  StateWriter out;
  sim->save_state(out);
  std::vector<char> bytes = out.bytes();
  // An unbonded state ends with its two bond flags: a bond model (0), bonds created (0).
  REQUIRE(bytes.size() >= 2);
  REQUIRE(bytes[bytes.size() - 2] == 0);
  REQUIRE(bytes.back() == 0);
  {  // unchanged, it restores and steps
    auto same = test::build(doc);
    StateReader in(bytes.data(), bytes.size());
    same->restore_state(in);
    same->step();
  }
  bytes.back() = 1;
  auto other = test::build(doc);
  StateReader in(bytes.data(), bytes.size());
  try {
    other->restore_state(in);
    FAIL("a state with bonds was accepted without a bond model");
  } catch (const StateFormatError& e) {
    CHECK(std::string(e.what()).find("no bond model") != std::string::npos);
  }
}
