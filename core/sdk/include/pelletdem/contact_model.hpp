// SPDX-License-Identifier: MIT
#pragma once
/// Contact-model plugin interface: one call per step computes every active
/// particle–particle and particle–geometry contact.
#include <nlohmann/json_fwd.hpp>
#include <span>
#include <vector>

#include "pelletdem/contact_batch.hpp"
#include "pelletdem/materials.hpp"
#include "pelletdem/particle_store.hpp"
#include "pelletdem/plugin_api.hpp"

namespace pelletdem {

struct ContactContext {
  const ParticleStore& particles;
  const MaterialTable& materials;
  std::span<const Index> wall_material;  ///< material of each geometry
  double dt;                             ///< s, advances the contact histories (0 at t = 0)
  double step_dt = 0.0;                  ///< s, the time step these loads are integrated over
  /// For critical_timestep() only: when set, each particle's mass and inertia are divided by its
  /// entry (its number of contacts: the element-eigenvalue partition of its mass among them), so
  /// the result bounds the contact network, not one contact (docs/theory.md §1.3).
  const std::vector<double>* mass_shares = nullptr;
};

class ContactModel : public PluginObject {
 public:
  /// The plugin kind of this interface (the registry deduces it from the type).
  static constexpr PluginKind kind = PluginKind::contact;
  /// Reads the schema-validated, default-filled `params` once.
  virtual void configure(const nlohmann::json& params) = 0;
  /// Precomputes per-material-pair constants (called once before the run).
  virtual void prepare(const MaterialTable& materials) = 0;
  /// Computes loads and updates history for the whole batch. It may run on one thread while
  /// other threads add bond loads into the particles' force and torque sums (docs/theory.md
  /// §1.5), so it must not read ctx.particles.force or .torque.
  virtual void evaluate(const ContactContext& ctx, PairContactBatch& pairs,
                        WallContactBatch& walls) = 0;
  /// Largest stable time step of the current contacts, s: the smallest over the batch of each
  /// contact's own explicit-integration limit (every load mode, damping included; infinity when
  /// there are none), with the masses of ctx.mass_shares when given. The kernel keeps an automatic
  /// dt below a fraction of the per-contact limit and every dt below the network limit combined
  /// with the bonds' (docs/theory.md §1.3).
  virtual double critical_timestep(const ContactContext& ctx, const PairContactBatch& pairs,
                                   const WallContactBatch& walls) const = 0;
  /// Whether evaluate() reads and updates the sphere pairs' rolling history
  /// (PairContactBatch::rolling_spring), asked once per step after configure(). A model that
  /// answers false gets that column empty (and must leave it so) and the kernel keeps no
  /// rolling history for it: two copies of 24 bytes per contact and step fewer. Wall contacts
  /// keep theirs either way.
  virtual bool uses_rolling_history() const { return true; }
};

}  // namespace pelletdem
