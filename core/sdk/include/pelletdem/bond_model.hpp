// SPDX-License-Identifier: MIT
#pragma once
/// Bond-model plugin interface. The kernel owns the bond list (pairs, intact
/// flags, a per-bond state block laid out by the model, output loads, per-mode stress
/// ratios) and creates the bonds; a bond model owns the law and processes every
/// bond in one call per step.
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "pelletdem/particle_store.hpp"
#include "pelletdem/plugin_api.hpp"

namespace pelletdem {

/// Failure-mode flags; one bond may break in several modes in the same step.
enum BreakMode : std::uint8_t { kTension = 1, kCompression = 2, kShear = 4 };

struct BondStore {
  std::vector<Index> first;          ///< particle α (lower stable id)
  std::vector<Index> second;         ///< particle β
  std::vector<std::uint8_t> intact;  ///< 0 once broken; never re-formed
  std::vector<double> state;         ///< the model's per-bond state, in the model's own layout
  // Loads on the particles, at their centres (written for intact bonds each step).
  std::vector<Vec3> force_on_first, torque_on_first, force_on_second, torque_on_second;
  // Stress / strength per mode (0 where a mode does not apply), for output and diagnostics.
  std::vector<double> ratio_tension, ratio_compression, ratio_shear;
  std::size_t size() const { return first.size(); }
  void add(Index a, Index b);
};

/// A bond that broke in this step, as the model measured it.
struct BreakEvent {
  std::size_t bond = 0;
  std::uint8_t modes = 0;                              ///< BreakMode flags met in the breaking step
  double sigma_t = 0.0;                                ///< largest tensile normal stress, Pa
  double sigma_c = 0.0;                                ///< largest compressive normal stress, Pa
  double tau = 0.0;                                    ///< largest shear stress, Pa
  double limit_t = 0.0, limit_c = 0.0, limit_s = 0.0;  ///< the bond's strengths, Pa
  double released_energy = 0.0;                        ///< elastic energy stored in the bond, J
};

struct BondContext {
  const ParticleStore& particles;  ///< positions at n+1, velocities at n+½
  double dt;  ///< s; increments are dt·v½ and dt·w½ (0 for the initial evaluation)
};

class BondModel : public PluginObject {
 public:
  /// The plugin kind of this interface (the registry deduces it from the type).
  static constexpr PluginKind kind = PluginKind::bond;
  virtual void configure(const nlohmann::json& params) = 0;
  /// Sizes the model's state and initialises every bond (geometry, frame, strengths).
  /// Strengths must depend on `seed` and the bond's own geometry only, so they do not
  /// change when particles are renumbered.
  virtual void initialize(const ParticleStore& particles, BondStore& bonds, std::uint64_t seed) = 0;
  /// Loads of every intact bond; bonds that fail are marked broken (no load applied) and reported.
  virtual void evaluate(const BondContext& ctx, BondStore& bonds,
                        std::vector<BreakEvent>& breaks) = 0;
  /// Stable time-step bound of the bond network (s).
  virtual double critical_timestep(const ParticleStore& particles,
                                   const BondStore& bonds) const = 0;
  /// Elastic energy stored in the intact bonds (J).
  virtual double strain_energy(const BondStore& bonds) const = 0;
};

}  // namespace pelletdem
