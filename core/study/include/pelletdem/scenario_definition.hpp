// SPDX-License-Identifier: MIT
#pragma once
/// The scenario as typed definitions, read once from the validated document (schema defaults
/// filled, each plugin's `params` checked against its own schema). Everything after loading
/// (building the run, the run driver, the packing command) reads these, never the JSON; the
/// plugins' own parameters stay JSON, as each plugin defines them. Units are SI, as in the
/// scenario schema (schemas/scenario.schema.json).
#include <cstdint>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "pelletdem/compression_settings.hpp"
#include "pelletdem/impact_settings.hpp"
#include "pelletdem/types.hpp"

namespace pelletdem {

struct MaterialDefinition {
  std::string name;
  double youngs_modulus = 0.0;  ///< Pa
  double poisson_ratio = 0.0;
  double density = 0.0;  ///< kg/m³
};

struct InteractionDefinition {
  std::string first, second;  ///< material names
  double friction = 0.0, rolling_friction = 0.0, restitution = 0.0;
};

/// A plugin chosen by name, with its parameters (validated, defaults filled).
struct ModelReference {
  std::string model;
  nlohmann::json params = nlohmann::json::object();
};

struct InlineParticle {
  Vec3 position = Vec3::Zero();          ///< m
  double radius = 0.0;                   ///< m
  Vec3 velocity = Vec3::Zero();          ///< m/s
  Vec3 angular_velocity = Vec3::Zero();  ///< rad/s
  bool kinematic = false;
  std::optional<std::string> material;  ///< none: /particles/material
  std::optional<Vec3> applied_force;    ///< N
  std::optional<Vec3> applied_torque;   ///< N·m
};

struct PackingFileSource {
  std::filesystem::path path;  ///< as written, relative to the scenario's directory
  std::optional<double> overlap_tolerance;
  std::string format = "csv";  ///< "csv" or "lammps_data" (lammps_data.hpp)
  double length_unit_m = 1.0;  ///< lammps_data: metres per length unit of the file
};

struct ParticlesDefinition {
  std::string material;
  /// Exactly one source: listed spheres, a packing file, or a packing generator plugin.
  std::variant<std::vector<InlineParticle>, PackingFileSource, ModelReference> source;
  std::uint64_t packing_seed = 1;     ///< /particles/packing_seed, else /seed
  std::optional<double> target_mass;  ///< kg: the density follows from the solid volume
  /// /particles/copies: a bed of copies of the packing (pellet_copies.hpp); count 0: none.
  std::uint64_t copies = 0;
  Vec3 copies_min = Vec3::Zero(), copies_max = Vec3::Zero();  ///< m
  bool spatial_order = true;
  const std::vector<InlineParticle>* inline_particles() const {
    return std::get_if<std::vector<InlineParticle>>(&source);
  }
  const PackingFileSource* file() const { return std::get_if<PackingFileSource>(&source); }
  const ModelReference* generator() const { return std::get_if<ModelReference>(&source); }
};

struct GeometryDefinition {
  std::string name, material;
  ModelReference model;
};

struct BondDefinition {
  ModelReference model;
  std::optional<double> contact_radius_multiplier;
  std::optional<double> target_coordination_number;
  double creation_time = 0.0;  ///< s
  bool contact_while_bonded = false;
  bool bonds_from_file = false;  ///< the particles file's Bonds section, not a CRM
};

struct TimeStepDefinition {
  bool fixed = false;
  std::optional<double> value;  ///< s, the fixed step
  double rayleigh_fraction = 0.25, bond_fraction = 0.8, contact_fraction = 0.5;
};

struct DomainDefinition {
  std::optional<Vec3> min, max;  ///< m; none: from the initial extent
  bool remove_on_exit = false;   ///< else a particle leaving the domain is an error
};

struct StopDefinition {
  double end_time = std::numeric_limits<double>::infinity();       ///< s
  double max_steps = std::numeric_limits<double>::infinity();      ///< steps
  double max_wall_time = std::numeric_limits<double>::infinity();  ///< s
};

struct OutputDefinition {
  std::uint64_t vtk_frames = 20;
  std::uint64_t force_samples = 1000;
  std::string vtk_format = "ascii";  ///< ascii, binary (appended raw) or base64 (vtp_file.hpp)
};

struct LimitsDefinition {
  double max_steps = 1e10, max_particles = 1e7;
  double max_memory = 16.0 * 1024 * 1024 * 1024;  ///< bytes
  double max_output = 50.0 * 1024 * 1024 * 1024;  ///< bytes
};

/// `/protocol`: free (neither), a compression or an impact, with its settings.
struct ProtocolDefinition {
  std::optional<CompressionSettings> compression;
  std::optional<ImpactSettings> impact;
};

/// `/analysis`: the end-of-run analyses of every run.
struct AnalysisDefinition {
  double fines_sieve = 3.15e-3;  ///< m, the sieve of the fines fraction (ISO 17831-1: 3.15 mm)
};

struct ScenarioDefinition {
  std::string name;
  std::uint64_t seed = 1;
  std::vector<std::filesystem::path> plugins;  ///< relative to the scenario's directory
  std::vector<MaterialDefinition> materials;   ///< in name order
  std::vector<InteractionDefinition> interactions;
  ParticlesDefinition particles;
  ModelReference contact;
  std::optional<BondDefinition> bond;  ///< none: an unbonded run
  double local_damping = 0.0;
  std::vector<GeometryDefinition> geometry;
  Vec3 gravity = Vec3::Zero();  ///< m/s²
  ProtocolDefinition protocol;
  TimeStepDefinition time_step;
  double neighbor_skin_fraction = 0.4;  ///< of the smallest radius
  DomainDefinition domain;
  StopDefinition stop;
  OutputDefinition output;
  LimitsDefinition limits;
  AnalysisDefinition analysis;
};

/// Reads a schema-valid document with its defaults filled. The presence rules the schema
/// cannot state are checked here, each an InputError naming its pointer: one particle source,
/// a plate material for a compression, a time-step value exactly when the mode is fixed, both
/// domain corners or neither, one of the two bond-creation criteria at most.
ScenarioDefinition read_scenario_definition(const nlohmann::json& document);

}  // namespace pelletdem
