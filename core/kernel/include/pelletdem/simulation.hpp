// SPDX-License-Identifier: MIT
#pragma once
/// The simulation kernel: owns the particle store, the neighbour list with
/// contact history, the geometry and the models, and runs the step loop
/// (velocity Verlet, docs/theory.md §1.2). Models are called once per step with a batch.
#include <array>
#include <chrono>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pelletdem/bond_model.hpp"
#include "pelletdem/contact_model.hpp"
#include "pelletdem/geometry.hpp"
#include "pelletdem/neighbor_list.hpp"
#include "pelletdem/plate_detection.hpp"
#include "pelletdem/plugin_handle.hpp"
#include "pelletdem/state_archive.hpp"

namespace pelletdem {

/// One geometry with the kernel-owned per-step accumulators and its contact history: a plate
/// the kernel owns (added by a protocol) or a plugin geometry the scenario declares.
struct GeometryEntry {
  std::string name;
  PluginInfo info;
  Index material = 0;
  std::optional<Plane> plate;          ///< a kernel-owned plate (then `object` is empty)
  PluginHandle<Geometry> object;       ///< a plugin geometry (then `plate` is empty)
  Vec3 reaction_force = Vec3::Zero();  ///< force the particles exert on it this step, N
  double max_overlap = 0.0;            ///< deepest particle overlap this step, m
  Index contacts = 0;
  // The histories of the contacts of the last evaluation, sparse (only the particles that
  // touched it then), by particle index ascending: the tangential and the rolling spring.
  std::vector<Index> history_particle;
  std::vector<Vec3> history_spring;
  std::vector<Vec3> history_rolling;
  PlateCandidates candidates;  ///< for a plane: the particles that may touch it

  /// The reference point (m): the plate's point, or the plugin's anchor.
  Vec3 anchor() const { return plate ? plate->point : object->anchor(); }
  /// Appends the particles touching this geometry (a kernel plate or the plugin's detection).
  void detect(const ParticleStore& p, Index wall_index, WallContactBatch& out) const {
    if (plate)
      plate->detect(p, wall_index, out);
    else
      object->detect(p, wall_index, out);
  }
  /// The plane, for a kernel plate or a plane plugin (whose contacts the kernel finds among
  /// candidates, plate_detection.hpp); nullptr for any other shape.
  const Plane* plane() const { return plate ? &*plate : object->as_plane(); }
  /// Moves it by its prescribed velocity over dt.
  void advance(double dt) {
    if (plate)
      plate->advance(dt);
    else
      object->advance(dt);
  }
};

/// Wall-clock seconds spent per phase of the steps so far. Where the contacts run beside the bonds
/// (on the first thread, docs/theory.md §1.5), `contacts` holds that thread's contact time and
/// `bonds` the bond evaluation's wall time less it.
struct PhaseTimes {
  double neighbor = 0.0;
  double contacts = 0.0;
  double bonds = 0.0;
  double integration = 0.0;
};

/// A bond break with the kernel's bookkeeping (when, where, which particles).
struct BreakRecord {
  BreakEvent event;
  double time = 0.0;  ///< s
  std::uint64_t step = 0;
  std::uint64_t id_first = 0, id_second = 0;  ///< stable particle ids
  Vec3 midpoint = Vec3::Zero();               ///< m
};

/// Bond creation settings (docs/theory.md §3.1).
struct BondCreation {
  double contact_radius_multiplier = 1.0;   ///< CRM ≥ 1 (the one used, once bonds exist)
  double target_coordination_number = 0.0;  ///< > 0: choose the CRM that reaches this CN
  double time = 0.0;  ///< s; bonds form once, at the first step with t ≥ time
  /// Spec A3: false (default) = no Hertz–Mindlin force between bonded particles; true = the
  /// contact law also acts where bonded spheres physically overlap (EDEM-style, in parallel).
  bool contact_while_bonded = false;
  /// true: bond exactly the pairs of stable particle ids in pairs_by_id (an imported bond
  /// list, e.g. a LAMMPS data file's Bonds), not by CRM; each id must be a particle's.
  bool from_pairs = false;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> pairs_by_id;
};

class Simulation {
 public:
  /// The most bonds one simulation holds: its per-particle bond lists store 2·bond + 1 in 32 bits.
  static constexpr std::size_t kMaxBonds = (std::size_t{1} << 31) - 1;

  ParticleStore particles;
  MaterialTable materials;
  PluginHandle<ContactModel> contact_model;
  PluginInfo contact_info;
  std::vector<GeometryEntry> geometry;
  NeighborList neighbors;
  PluginHandle<BondModel> bond_model;  ///< empty for unbonded runs
  PluginInfo bond_info;
  BondCreation bond_creation;
  BondStore bonds;
  std::vector<BreakRecord> breaks;  ///< every break so far, in order
  std::uint64_t seed = 1;
  std::vector<Vec3> applied_force;   ///< constant external force per particle, N (empty = none)
  std::vector<Vec3> applied_torque;  ///< constant external torque per particle, N·m (empty = none)
  double local_damping = 0.0;  ///< local non-viscous damping α_d (0 = off), docs/theory.md §3.4
  bool fixed_dt = false;       ///< dt given by the scenario (refused, not reduced, if unstable)
  double bond_fraction = 0.8;  ///< auto dt ≤ bond_fraction · bond stability bound
  double contact_fraction = 0.5;  ///< auto dt ≤ contact_fraction · contact stability bound
  Vec3 gravity = Vec3::Zero();    ///< m/s²
  double dt = 0.0;                ///< s
  Vec3 domain_min = Vec3::Constant(-1e300);
  Vec3 domain_max = Vec3::Constant(1e300);
  bool remove_escaped =
      false;  ///< particles leaving the domain are frozen and counted (debris), not an error

  /// Adds a kernel-owned kinematic plate (before initialize()); returns its geometry index.
  std::size_t add_plate(std::string name, Index material, const Plane& plane);

  /// Builds the neighbour list and computes the loads of the initial state (no history increment).
  void initialize();
  /// Advances one time step; throws RunError if the state becomes unstable.
  void step();
  /// Checkpoints (docs/theory.md §1.4): everything the next steps depend on, so that a restored
  /// run continues bit-identically. restore_state() is called on a simulation built and
  /// initialised from the same scenario; a checkpoint of another one (other particle or
  /// geometry counts, other bond model) throws StateFormatError.
  void save_state(StateWriter& out) const;
  void restore_state(StateReader& in);
  /// Throws RunError naming the step and particle if a state is non-finite, outside the domain,
  /// or moving more than half its radius per step. Changes nothing.
  void check_health() const;
  /// With remove_escaped: removes every particle outside the domain as debris (remove_particles);
  /// returns how many it removed now. step() calls it before each health check.
  std::size_t remove_escaped_particles();
  /// Removes these particles as debris: frozen where they are, seen by no contact from now on,
  /// their intact bonds taken with them (counted apart from breaks, and flagged in
  /// bond_removed_with_debris(), so a fragment analysis still sees the debris whole). Returns
  /// how many were removed now (an index already removed counts nothing).
  std::size_t remove_particles(const std::vector<Index>& which);
  /// Per bond: 1 if it was intact when its particle was removed as debris (empty: none yet).
  const std::vector<std::uint8_t>& bond_removed_with_debris() const { return bond_debris_; }
  std::size_t particles_removed() const { return removed_; }

  double time() const { return time_; }
  std::uint64_t steps() const { return steps_; }
  /// The last evaluation's sphere pairs (rolling_spring empty when the contact model keeps no
  /// rolling history, ContactModel::uses_rolling_history).
  const PairContactBatch& pair_contacts() const { return pairs_; }
  const WallContactBatch& wall_contacts() const { return walls_; }
  const PhaseTimes& phase_times() const { return phases_; }
  /// Stability bound of the current contacts (s; infinite without contacts), docs/theory.md §1.3.
  double contact_timestep_limit() const;
  /// Smallest contact stability bound met so far, s (checked every 16 steps).
  double dt_contact_limit() const { return dt_contact_limit_; }
  /// The bonds and contacts acting on the same particles together (docs/theory.md §1.3):
  /// 1/sqrt(1/Δt_b² + 1/Δt_c²) of the bond network's bound and the contact network's (each
  /// particle's mass shared among its contacts); every step stays at or below it.
  double combined_timestep_limit() const;
  /// The smallest combined limit so far, s.
  double dt_combined_limit() const { return dt_combined_limit_; }
  /// The time step the run started with, s (auto: reduced later when contacts stiffen).
  double dt_initial() const { return dt_initial_; }

  bool bonds_created() const { return bonds_created_; }
  /// Bond stability bound of the network at creation (s; infinite before creation).
  double dt_bond_limit() const { return dt_bond_limit_; }
  std::size_t bonds_initial() const { return bonds_initial_; }
  std::size_t bonds_intact() const { return bonds_initial_ - breaks.size() - bonds_removed_; }
  /// Bonds taken out with removed debris (not breaks).
  std::size_t bonds_removed() const { return bonds_removed_; }
  /// The bond model's declared failure modes (empty without one), checked by initialize().
  const std::vector<FailureMode>& failure_modes() const { return failure_modes_; }
  /// Breaks per declared failure mode, in their order; a multi-mode break counts in each.
  std::vector<std::size_t> breaks_by_mode() const;
  /// Particles with no intact bond (loose grains, kept as Hertz–Mindlin particles).
  std::size_t particles_without_bonds() const;
  /// Creates the bonds now (normally called by step()/initialize() at the creation time).
  void create_bonds();
  double bond_energy() const { return bond_model ? bond_model->strain_energy(bonds) : 0.0; }
  /// Keep each bond's loads of the last step in `bonds` (force_on_first, torque_on_first,
  /// torque_on_second) for output: the bond VTK frames and per-bond checks read them. Off by
  /// default: 72 bytes a bond that the particles' sums do not need.
  void keep_bond_loads(bool keep);
  bool bond_loads_kept() const { return keep_bond_loads_; }

  double kinetic_energy() const;
  Vec3 linear_momentum() const;
  Vec3 angular_momentum() const;

 private:
  bool is_removed(Index i) const { return i < removed_flag_.size() && removed_flag_[i] != 0; }
  bool outside_domain(std::size_t i) const;
  /// F = m·g (0 without gravity), T = 0 for every particle: where compute_loads' sums start
  /// (in a step kick_drift sets the same values in its pass).
  void reset_loads();
  void compute_loads(double history_dt);
  void gather_pairs();
  void gather_walls();
  void scatter();
  /// `contacts_beside`: the bond model may run evaluate_contacts_once on its first thread.
  void compute_bonds(double history_dt, bool contacts_beside);
  /// Gathers the pair and wall contacts and evaluates the contact model into the batches, if
  /// this evaluation has not yet (no particle sum is written: scatter() adds the loads).
  void evaluate_contacts_once();
  static void evaluate_contacts_beside(void* self);  // for BondLoadTarget::beside
  bool contacts_fit_beside() const;
  void apply_local_damping();
  void limit_timestep_by_contacts();
  ContactContext context(double history_dt) const;

  PairContactBatch pairs_;
  WallContactBatch walls_;
  std::vector<std::uint32_t> pair_source_;  // neighbour-list slot of each batch entry
  bool pairs_rolling_ = true;  // the batch carries rolling springs (the model keeps them)
  std::vector<std::uint32_t> contact_of_slot_;  // batch entry of each slot (kNoContact: none)
  std::vector<std::size_t> chunk_contacts_;     // gather_pairs: contacts before each chunk
  std::vector<Index> wall_material_;
  std::vector<std::uint64_t> excluded_pairs_;
  // Bonds of each particle in bond order (CSR; entry = 2·bond + 1 if it is the β end), for the
  // removal of debris with its bonds. 32 bits an entry (at most kMaxBonds bonds); checkpoints
  // store them as 64-bit words.
  std::vector<std::uint32_t> bond_offsets_;
  std::vector<std::uint32_t> bond_entries_;
  // Per particle, the lowest index among its bonds: which range of bonds adds its loads in
  // place (pelletdem/bond_load_sums.hpp). Rebuilt from the bond ends at creation and restore.
  std::vector<std::uint32_t> lowest_bond_;
  void index_lowest_bonds();
  bool keep_bond_loads_ = false;
  std::uint64_t evaluation_ = 0;
  bool bonds_created_ = false;
  std::size_t removed_ = 0;
  std::size_t bonds_removed_ = 0;
  std::vector<std::uint8_t> removed_flag_;
  std::vector<std::uint8_t> bond_debris_;  // per bond, see bond_removed_with_debris()
  double dt_bond_limit_ = std::numeric_limits<double>::infinity();
  double dt_contact_limit_ = std::numeric_limits<double>::infinity();
  double dt_combined_limit_ = std::numeric_limits<double>::infinity();
  mutable std::vector<double> mass_shares_;  // scratch of combined_timestep_limit()
  double dt_initial_ = 0.0;
  std::size_t bonds_initial_ = 0;
  std::vector<BreakEvent> new_breaks_;
  std::vector<std::uint64_t> unbonded_;  // pairs of this evaluation's breaks, for the list
  // The contact pipeline of the current evaluation: its history step, whether it has still to
  // run (claimed atomically by the beside work), and its seconds (inside the bond phase's when
  // it runs beside the bonds).
  double contacts_history_dt_ = 0.0;
  bool contacts_pending_ = false;
  double contacts_seconds_ = 0.0;
  std::vector<FailureMode> failure_modes_;
  double time_ = 0.0;
  std::uint64_t steps_ = 0;
  PhaseTimes phases_;
};

}  // namespace pelletdem
