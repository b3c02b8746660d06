// SPDX-License-Identifier: MIT
#pragma once
/// Geometry: rigid, kinematic boundaries. `Plane` is the one-sided moving plane (a plate) as a
/// value type: the kernel owns the plates a protocol adds (Simulation::add_plate) and the
/// `plane` plugin wraps the same type for scenario-declared walls. `Geometry` is the plugin
/// interface for any other shape.
#include <algorithm>
#include <nlohmann/json_fwd.hpp>

#include "pelletdem/contact_batch.hpp"
#include "pelletdem/particle_store.hpp"
#include "pelletdem/plugin_api.hpp"

namespace pelletdem {

/// A rigid one-sided plane through `point` with unit `normal` pointing into the particle side,
/// moving at `velocity` (docs/theory.md §2.5): h = (x_i − p)·n, δ_n = r_i − h > 0, contact
/// normal (particle → wall) −n.
struct Plane {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  Vec3 velocity = Vec3::Zero();

  /// Appends every particle that overlaps the plane, in particle order.
  /// Per block of particles the overlaps are computed first (a loop without a branch, which
  /// vectorises) and then scanned for the few that touch.
  void detect(const ParticleStore& p, Index wall_index, WallContactBatch& out) const {
    const Vec3 n = -normal;
    constexpr std::size_t kBlock = 256;
    double delta[kBlock];
    for (std::size_t b0 = 0; b0 < p.size(); b0 += kBlock) {
      const std::size_t m = std::min(kBlock, p.size() - b0);
      for (std::size_t k = 0; k < m; ++k)
        delta[k] = p.radius[b0 + k] - (p.position[b0 + k] - point).dot(normal);
      for (std::size_t k = 0; k < m; ++k) {
        if (delta[k] > 0.0) out.push(static_cast<Index>(b0 + k), wall_index, n, delta[k], velocity);
      }
    }
  }
  void advance(double dt) { point += dt * velocity; }
};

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
  /// The geometry's reference point, moving with it (m): for output and the automatic domain.
  virtual Vec3 anchor() const = 0;
  /// Checkpoints: the geometry's moving state (position, velocity, …) as doubles, restored on
  /// a geometry configured from the same parameters.
  virtual std::vector<double> save_state() const = 0;
  virtual void restore_state(const std::vector<double>& state) = 0;
};

}  // namespace pelletdem
