// SPDX-License-Identifier: MIT
#pragma once
/// Bond-model plugin interface. The kernel owns the bond list (pairs, intact
/// flags, a per-bond state block laid out by the model, per-bond loads for output when asked),
/// creates the bonds and marks the breaks; a bond model owns the law, declares its
/// failure modes and processes every bond in one call per step, adding the loads to the
/// particles' sums through pelletdem/bond_load_sums.hpp. Most laws need not write the
/// loop: pelletdem/bond_loop.hpp turns a small per-bond law into a BondModel.
#include <array>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "pelletdem/bond_load_sums.hpp"
#include "pelletdem/materials.hpp"
#include "pelletdem/particle_store.hpp"
#include "pelletdem/plugin_api.hpp"

namespace pelletdem {

class Simulation;

/// Most failure modes a bond model may declare (one bit each in BreakEvent::modes).
inline constexpr std::size_t kMaxFailureModes = 8;

/// One way a bond can fail, as its model declares it: the name (a lower-case identifier; it
/// names the outputs `ratio_<name>`, `broken_<name>`, the breaks.csv columns `<name>_<unit>` and
/// `<name>_limit_<unit>`) and the unit of the measure compared with the bond's limit ("Pa" for a
/// stress, "N" for a force).
struct FailureMode {
  std::string name;
  std::string unit;
};

/// The flag of declared mode m in BreakEvent::modes.
constexpr std::uint8_t mode_flag(std::size_t m) {
  return static_cast<std::uint8_t>(1u << m);
}

/// The names of the modes set in `flags`, joined by '|' (e.g. "tension|shear").
inline std::string mode_names(const std::vector<FailureMode>& modes, std::uint8_t flags) {
  std::string names;
  for (std::size_t m = 0; m < modes.size(); ++m)
    if (flags & mode_flag(m)) names += (names.empty() ? "" : "|") + modes[m].name;
  return names;
}

/// Flags of the modes of the built-in laws, which declare tension, compression, shear in this
/// order (parallel_bond declares tension and shear only: its shear flag is mode_flag(1)).
enum BreakMode : std::uint8_t { kTension = 1, kCompression = 2, kShear = 4 };

class BondStore {
 public:
  std::vector<Index> first;   ///< particle α (lower stable id)
  std::vector<Index> second;  ///< particle β
  std::vector<double> state;  ///< the model's per-bond state, in the model's own layout
  // Each bond's loads on the particles, at their centres, for output (the bond VTK frames,
  // checks): empty unless loads_kept(), and then written by the model each step for every bond
  // that holds (a model may write any value for the others). The particles' sums never read
  // them. The force on the second particle is
  // −force_on_first (Newton's third law: a bond is a pair of particles with no load from
  // outside), so it is not stored; the torques differ.
  std::vector<Vec3> force_on_first, torque_on_first, torque_on_second;

  std::size_t size() const { return first.size(); }
  void add(Index a, Index b);
  /// Room for `n` bonds in every column, so that adding them reallocates nothing.
  void reserve(std::size_t n);
  /// Whether the per-bond loads are kept (three vectors a bond, 72 bytes); keeping them sizes
  /// the columns (loads already there stay, new ones are zero until a step), not keeping them
  /// frees them.
  void keep_loads(bool keep);
  bool loads_kept() const { return keep_loads_; }
  /// 0 once broken; never re-formed. Only the kernel marks breaks.
  const std::vector<std::uint8_t>& intact() const { return intact_; }
  /// Number of declared failure modes.
  std::size_t failure_modes() const { return modes_; }

 private:
  friend class Simulation;
  void set_failure_modes(std::size_t modes);
  /// Returns false if the bond was already broken.
  bool mark_broken(std::size_t b);

  std::vector<std::uint8_t> intact_;
  std::size_t modes_ = 0;
  bool keep_loads_ = false;
};

/// A bond that broke in this step, as the model measured it.
struct BreakEvent {
  std::size_t bond = 0;
  std::uint8_t modes = 0;  ///< mode_flag(m) for every declared mode m met in the breaking step
  std::array<double, kMaxFailureModes> measure{};  ///< stress (or force) per mode, in its unit
  std::array<double, kMaxFailureModes> limit{};    ///< the bond's limit per mode, same unit
  double released_energy = 0.0;                    ///< elastic energy stored in the bond, J
};

struct BondContext {
  const ParticleStore& particles;  ///< positions at n+1, velocities at n+½
  double dt;          ///< s; increments are dt·v½ and dt·w½ (0 for the initial evaluation)
  double time = 0.0;  ///< s, at the end of this step
  const MaterialTable* materials = nullptr;  ///< the scenario's materials (particles' `material`)
  /// The particles' force and torque sums the bond loads are added to (BondLoadSums::run), and
  /// the kernel's contact pipeline, which BondLoadSums::run runs on its first thread while the
  /// other threads evaluate their bonds (BondLoadTarget::beside).
  BondLoadTarget loads;
};

class BondModel : public PluginObject {
 public:
  /// The plugin kind of this interface (the registry deduces it from the type).
  static constexpr PluginKind kind = PluginKind::bond;
  virtual void configure(const nlohmann::json& params) = 0;
  /// The modes this law can fail in, in flag order (1 to kMaxFailureModes, names unique).
  virtual std::vector<FailureMode> failure_modes() const = 0;
  /// Sizes the model's state and initialises every bond (geometry, frame, strengths).
  /// Strengths must depend on `seed` and the bond's own geometry only, so they do not
  /// change when particles are renumbered.
  virtual void initialize(const ParticleStore& particles, BondStore& bonds, std::uint64_t seed) = 0;
  /// Advances every intact bond and adds its loads to the particles' sums (ctx.loads, through
  /// BondLoadSums, so that each particle receives them in bond order), and to the per-bond
  /// loads where the store keeps them. A bond that fails is reported in `breaks` (in bond
  /// order, each once) and its loads of that step are not added; the kernel marks it broken.
  virtual void evaluate(const BondContext& ctx, BondStore& bonds,
                        std::vector<BreakEvent>& breaks) = 0;
  /// Stable time-step bound of the bond network (s).
  virtual double critical_timestep(const ParticleStore& particles,
                                   const BondStore& bonds) const = 0;
  /// Elastic energy stored in the intact bonds (J).
  virtual double strain_energy(const BondStore& bonds) const = 0;
  /// Measure / limit of declared mode `mode` for every bond, in bond order, from the state the
  /// last evaluate() left (for a broken bond, the state of its breaking step; 0 where the mode
  /// does not apply). For output only: the per-step loop keeps no ratio column.
  virtual void stress_ratios(const BondStore& bonds, std::size_t mode,
                             std::vector<double>& out) const = 0;
  /// Checkpoints: the model's own state beyond the BondStore (what initialize() set and
  /// evaluate() carries between steps), as doubles; restore_state() receives them on a model
  /// configured from the same parameters, with the restored `bonds`, so that the next
  /// evaluate() is bit-identical to the uninterrupted run's. A model with no such state returns
  /// an empty vector.
  virtual std::vector<double> save_state() const = 0;
  virtual void restore_state(const std::vector<double>& state, const BondStore& bonds) = 0;
};

}  // namespace pelletdem
