// SPDX-License-Identifier: MIT
#pragma once
/// Bond-model plugin interface. The core owns the bond list (pairs, intact
/// flags, a per-bond state block of fixed stride, output loads); a bond model
/// owns the law and processes every bond in one call per step.
#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "pelletdem/materials.hpp"
#include "pelletdem/particle_store.hpp"
#include "pelletdem/plugin_api.hpp"

namespace pelletdem {

struct BondStore {
  std::vector<Index> first;          ///< particle α (lower stable id)
  std::vector<Index> second;         ///< particle β
  std::vector<std::uint8_t> intact;  ///< 0 once broken; never re-formed
  std::size_t state_stride = 0;      ///< doubles of model state per bond
  std::vector<double> state;         ///< size() * state_stride
  std::vector<Vec3> force_on_first, torque_on_first, force_on_second, torque_on_second;
  std::size_t size() const { return first.size(); }
};

struct BondContext {
  const ParticleStore& particles;
  double dt;    ///< s
  double time;  ///< s, after the step
};

class BondModel : public PluginObject {
 public:
  virtual void configure(const nlohmann::json& params) = 0;
  /// Sets the state stride and initialises the state of every bond in `bonds` (created by the core).
  virtual void initialize(const ParticleStore& particles, BondStore& bonds, std::uint64_t seed) = 0;
  /// Computes the loads of every intact bond and marks bonds that break in this step.
  virtual void evaluate(const BondContext& ctx, BondStore& bonds) = 0;
  /// Stable time step bound of the bond network (s).
  virtual double critical_timestep(const ParticleStore& particles, const BondStore& bonds) const = 0;
};

}  // namespace pelletdem
