// SPDX-License-Identifier: MIT
#pragma once
/// Contact-model plugin interface: one call per step computes every active
/// particle–particle and particle–geometry contact.
#include <nlohmann/json_fwd.hpp>
#include <span>

#include "pelletdem/contact_batch.hpp"
#include "pelletdem/materials.hpp"
#include "pelletdem/particle_store.hpp"
#include "pelletdem/plugin_api.hpp"

namespace pelletdem {

struct ContactContext {
  const ParticleStore& particles;
  const MaterialTable& materials;
  std::span<const Index> wall_material;  ///< material of each geometry
  double dt;                             ///< s
};

class ContactModel : public PluginObject {
 public:
  /// The plugin kind of this interface (the registry deduces it from the type).
  static constexpr PluginKind kind = PluginKind::contact;
  /// Reads the schema-validated, default-filled `params` once.
  virtual void configure(const nlohmann::json& params) = 0;
  /// Precomputes per-material-pair constants (called once before the run).
  virtual void prepare(const MaterialTable& materials) = 0;
  /// Computes loads and updates history for the whole batch.
  virtual void evaluate(const ContactContext& ctx, PairContactBatch& pairs,
                        WallContactBatch& walls) = 0;
  /// Smallest contact oscillation period bound 2·sqrt(m*/S_n) over the batch (s), for the runtime
  /// guard.
  virtual double contact_period_bound(const ContactContext& ctx, const PairContactBatch& pairs,
                                      const WallContactBatch& walls) const = 0;
};

}  // namespace pelletdem
