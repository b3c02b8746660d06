// SPDX-License-Identifier: MIT
#pragma once
/// The simulation kernel: owns the particle store, the neighbour list with
/// contact history, the geometry and the models, and runs the step loop
/// (velocity Verlet, spec §1.2). Models are called once per step with a batch.
#include <chrono>
#include <string>
#include <vector>

#include "pelletdem/contact_model.hpp"
#include "pelletdem/geometry.hpp"
#include "pelletdem/neighbor_list.hpp"
#include "pelletdem/plugin_registry.hpp"

namespace pelletdem {

/// One geometry with the kernel-owned per-step accumulators and its contact history.
struct GeometryEntry {
  std::string name;
  PluginInfo info;
  Index material = 0;
  PluginHandle<Geometry> object;
  Vec3 reaction_force = Vec3::Zero();  ///< force the particles exert on it this step, N
  double max_overlap = 0.0;            ///< deepest particle overlap this step, m
  Index contacts = 0;
  std::vector<Vec3> spring;            ///< tangential history per particle
  std::vector<Vec3> rolling;           ///< rolling history per particle
  std::vector<std::uint64_t> touched;  ///< evaluation counter of the last contact per particle
};

/// Wall-clock seconds spent per phase of the step.
struct PhaseTimes {
  double neighbor = 0.0;
  double contacts = 0.0;
  double integration = 0.0;
};

class Simulation {
 public:
  ParticleStore particles;
  MaterialTable materials;
  PluginHandle<ContactModel> contact_model;
  PluginInfo contact_info;
  std::vector<GeometryEntry> geometry;
  NeighborList neighbors;
  Vec3 gravity = Vec3::Zero();  ///< m/s²
  double dt = 0.0;              ///< s
  Vec3 domain_min = Vec3::Constant(-1e300);
  Vec3 domain_max = Vec3::Constant(1e300);

  /// Builds the neighbour list and computes the loads of the initial state (no history increment).
  void initialize();
  /// Advances one time step; throws RunError if the state becomes unstable.
  void step();
  /// Throws RunError naming the step and particle if a state is non-finite, outside the domain,
  /// or moving more than half its radius per step.
  void check_health() const;

  double time() const { return time_; }
  std::uint64_t steps() const { return steps_; }
  const PairContactBatch& pair_contacts() const { return pairs_; }
  const WallContactBatch& wall_contacts() const { return walls_; }
  const PhaseTimes& phase_times() const { return phases_; }
  /// Largest Hertz contact period bound 2·sqrt(m*/S_n) seen at the last check (s).
  double contact_period_bound() const;

  double kinetic_energy() const;
  Vec3 linear_momentum() const;
  Vec3 angular_momentum() const;

 private:
  void compute_loads(double history_dt);
  void gather_pairs();
  void gather_walls();
  void scatter();
  ContactContext context(double history_dt) const;

  PairContactBatch pairs_;
  WallContactBatch walls_;
  std::vector<std::uint32_t> pair_source_;  // neighbour-list slot of each batch entry
  std::vector<Index> wall_material_;
  std::vector<std::uint64_t> excluded_pairs_;
  std::uint64_t evaluation_ = 0;
  double time_ = 0.0;
  std::uint64_t steps_ = 0;
  PhaseTimes phases_;
};

}  // namespace pelletdem
