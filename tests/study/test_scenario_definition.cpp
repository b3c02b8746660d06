// SPDX-License-Identifier: MIT
// The typed scenario definition: read once from the validated document, with the schema's
// defaults; what the run, the driver and the packing command read instead of the JSON.
#include <catch2/catch.hpp>

#include "pelletdem/error.hpp"
#include "pelletdem/scenario.hpp"
#include "test_support.hpp"

namespace {

using Json = nlohmann::json;

pelletdem::Scenario load(const Json& doc) {
  return pelletdem::load_scenario(doc, ".", pelletdem::test::builtin_registry());
}

}  // namespace

TEST_CASE("the definition of the minimal scenario carries the schema defaults", "[scenario]") {
  const pelletdem::Scenario s = load(pelletdem::test::minimal_scenario());
  const pelletdem::ScenarioDefinition& d = s.definition;
  CHECK(d.name == "minimal");
  CHECK(d.seed == 1);
  CHECK(d.materials.size() == 2);
  CHECK(d.materials[0].name == "grain");  // in name order, as the material table is built
  CHECK(d.materials[0].youngs_modulus == 15e9);
  REQUIRE(d.particles.inline_particles());
  CHECK(d.particles.inline_particles()->size() == 2);
  CHECK((*d.particles.inline_particles())[1].position.x() == 3e-3);
  CHECK_FALSE((*d.particles.inline_particles())[1].material);
  CHECK(d.particles.packing_seed == d.seed);
  CHECK(d.contact.model == "hertz_mindlin");
  CHECK(d.contact.params.is_object());
  CHECK_FALSE(d.bond);
  CHECK_FALSE(d.protocol.compression);
  CHECK_FALSE(d.time_step.fixed);
  CHECK(d.time_step.rayleigh_fraction == 0.25);
  CHECK(d.time_step.bond_fraction == 0.8);
  CHECK(d.time_step.contact_fraction == 0.5);
  CHECK(d.neighbor_skin_fraction == 0.4);
  CHECK_FALSE(d.domain.min);
  CHECK_FALSE(d.domain.remove_on_exit);
  CHECK(d.stop.max_steps == 10.0);
  CHECK(std::isinf(d.stop.end_time));
  CHECK(d.output.vtk_frames == 20);
  CHECK(d.output.force_samples == 1000);
  CHECK(d.limits.max_particles == 1e7);
  CHECK(d.gravity.isZero());
}

TEST_CASE("every given value reaches the definition", "[scenario]") {
  Json doc =
      pelletdem::test::bonded_scenario(pelletdem::test::minimal_scenario()["particles"]["inline"],
                                       1.1, Json::object(), "timoshenko_beam");
  pelletdem::test::add_steel_plates(doc);
  doc["seed"] = 7;
  doc["particles"]["packing_seed"] = 3;
  doc["particles"]["inline"][1]["material"] = "grain";
  doc["particles"]["inline"][1]["applied_force"] = {0.0, 0.0, -2.0};
  doc["protocol"] = {{"type", "diametrical"},
                     {"plate_material", "steel"},
                     {"closing_speed", 0.02},
                     {"plate_speed_mode", "each"},
                     {"drop_samples", 3}};
  doc["time_step"] = {{"mode", "fixed"}, {"value", 1e-8}};
  doc["domain"] = {{"min", {-1, -1, -1}}, {"max", {1, 1, 1}}, {"on_exit", "remove"}};
  doc["stop"] = {{"end_time", 1e-3}, {"max_wall_time", 60}};
  doc["output"] = {{"vtk_frames", 0}, {"force_samples", 5}};
  doc["gravity"] = {0, 0, -9.81};
  const pelletdem::ScenarioDefinition d = load(doc).definition;
  CHECK(d.seed == 7);
  CHECK(d.particles.packing_seed == 3);
  const auto& p1 = (*d.particles.inline_particles())[1];
  CHECK(p1.material == std::optional<std::string>("grain"));
  REQUIRE(p1.applied_force);
  CHECK(p1.applied_force->z() == -2.0);
  REQUIRE(d.bond);
  CHECK(d.bond->model.model == "timoshenko_beam");
  CHECK(d.bond->contact_radius_multiplier == std::optional<double>(1.1));
  CHECK_FALSE(d.bond->target_coordination_number);
  CHECK(d.bond->model.params.at("youngs_modulus") == 0.55e9);
  REQUIRE(d.protocol.compression);
  CHECK(d.protocol.compression->diametrical);
  CHECK(d.protocol.compression->each_plate);
  CHECK(d.protocol.compression->closing_speed == 0.02);
  CHECK(d.protocol.compression->drop_samples == 3);
  CHECK(d.protocol.compression->plate_material == "steel");
  CHECK(d.protocol.compression->max_strain == 0.3);  // the schema default
  CHECK(d.time_step.fixed);
  CHECK(d.time_step.value == std::optional<double>(1e-8));
  REQUIRE(d.domain.min);
  CHECK(d.domain.max->y() == 1.0);
  CHECK(d.domain.remove_on_exit);
  CHECK(d.stop.end_time == 1e-3);
  CHECK(d.stop.max_wall_time == 60.0);
  CHECK(std::isinf(d.stop.max_steps));
  CHECK(d.output.vtk_frames == 0);
  CHECK(d.output.force_samples == 5);
  CHECK(d.gravity.z() == -9.81);
}

TEST_CASE("the presence rules of the definition name their pointer", "[scenario]") {
  const auto error_of = [](const Json& doc) {
    try {
      (void)load(doc);
    } catch (const pelletdem::InputError& e) {
      return e.pointer();
    }
    return std::string("(no error)");
  };
  Json both = pelletdem::test::minimal_scenario();
  both["particles"]["file"] = {{"path", "x.csv"}};
  CHECK(error_of(both) == "/particles");
  Json no_plate = pelletdem::test::minimal_scenario();
  no_plate["protocol"] = {{"type", "uniaxial"}};
  CHECK(error_of(no_plate) == "/protocol/plate_material");
  Json value_without_fixed = pelletdem::test::minimal_scenario();
  value_without_fixed["time_step"] = {{"mode", "auto"}, {"value", 1e-8}};
  CHECK(error_of(value_without_fixed) == "/time_step/value");
  Json one_corner = pelletdem::test::minimal_scenario();
  one_corner["domain"] = {{"min", {0, 0, 0}}};
  CHECK(error_of(one_corner) == "/domain/max");
  Json mass_with_two_materials = pelletdem::test::minimal_scenario();
  mass_with_two_materials["particles"]["target_mass"] = 1e-3;
  mass_with_two_materials["particles"]["inline"][0]["material"] = "plate";
  mass_with_two_materials["interactions"].push_back({{"materials", {"plate", "plate"}},
                                                     {"friction", 0.5},
                                                     {"rolling_friction", 0.0},
                                                     {"restitution", 0.5}});
  CHECK(error_of(mass_with_two_materials) == "/particles/target_mass");
}
