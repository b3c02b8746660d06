// SPDX-License-Identifier: MIT
#pragma once
/// Geometry plugin interface: rigid, kinematic boundaries (plates, walls).
#include <nlohmann/json_fwd.hpp>

#include "pelletdem/contact_batch.hpp"
#include "pelletdem/particle_store.hpp"
#include "pelletdem/plugin_api.hpp"

namespace pelletdem {

class Geometry : public PluginObject {
 public:
  /// The plugin kind of this interface (the registry deduces it from the type).
  static constexpr PluginKind kind = PluginKind::geometry;
  virtual void configure(const nlohmann::json& params) = 0;
  /// Appends every particle that touches this geometry (one call per geometry per step).
  virtual void detect(const ParticleStore& particles, Index wall_index,
                      WallContactBatch& out) const = 0;
  /// Moves the geometry by its prescribed velocity over dt.
  virtual void advance(double dt) = 0;
  /// A point on the geometry and its inward normal (into the particle side), for protocols and
  /// output.
  virtual Vec3 anchor() const = 0;
  virtual Vec3 inward_normal() const = 0;
};

}  // namespace pelletdem
