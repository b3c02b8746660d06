// SPDX-License-Identifier: MIT
#pragma once
/// Geometry: rigid, kinematic boundaries. `Plane` is the one-sided moving plane (a plate) as a
/// value type: the kernel owns the plates a protocol adds (Simulation::add_plate) and the
/// `plane` plugin wraps the same type for scenario-declared walls. `Geometry` is the plugin
/// interface for any other shape.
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

  /// δ_n of particle i (m; the contact is δ_n > 0): the one formula every plane detection uses.
  double overlap(const ParticleStore& p, std::size_t i) const {
    return p.radius[i] - (p.position[i] - point).dot(normal);
  }
  /// Appends every particle that overlaps the plane, in particle order.
  void detect(const ParticleStore& p, Index wall_index, WallContactBatch& out) const {
    const Vec3 n = -normal;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double delta = overlap(p, i);
      if (delta > 0.0) out.push(static_cast<Index>(i), wall_index, n, delta, velocity);
    }
  }
  void advance(double dt) { point += dt * velocity; }
};

class Geometry : public PluginObject {
 public:
  /// The plugin kind of this interface (the registry deduces it from the type).
  static constexpr PluginKind kind = PluginKind::geometry;
  virtual void configure(const nlohmann::json& params) = 0;
  /// Appends every particle that touches this geometry (one call per geometry per step). It
  /// may run while other threads add bond loads into the particles' force and torque sums
  /// (docs/theory.md §1.5), so it must not read particles.force or .torque.
  virtual void detect(const ParticleStore& particles, Index wall_index,
                      WallContactBatch& out) const = 0;
  /// A plane returns its Plane, and the kernel then finds its contacts itself among the
  /// particles near it (the contacts detect() would append, in the same order); other shapes:
  /// nullptr.
  virtual const Plane* as_plane() const { return nullptr; }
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
