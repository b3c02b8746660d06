// SPDX-License-Identifier: MIT
#pragma once
/// Materials and pairwise interaction properties (particle–particle and
/// particle–geometry): friction, rolling friction, restitution.
#include <optional>
#include <string>
#include <vector>

#include "pelletdem/types.hpp"

namespace pelletdem {

struct Material {
  std::string name;
  double youngs_modulus = 0.0;  ///< Pa
  double poisson_ratio = 0.0;   ///< -
  double density = 0.0;         ///< kg/m³
  double shear_modulus() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }
};

struct InteractionProperties {
  double friction = 0.0;          ///< sliding friction coefficient μ_s
  double rolling_friction = 0.0;  ///< rolling friction coefficient μ_r
  double restitution = 1.0;       ///< coefficient of restitution e in (0, 1]
};

/// Materials by index, and a symmetric table of interaction properties.
class MaterialTable {
 public:
  Index add(Material m);
  std::optional<Index> find(const std::string& name) const;
  const Material& operator[](Index i) const { return materials_[i]; }
  void set_density(Index i, double density) { materials_[i].density = density; }
  std::size_t size() const { return materials_.size(); }

  void set_interaction(Index a, Index b, const InteractionProperties& p);
  bool has_interaction(Index a, Index b) const { return defined_[a * size() + b] != 0; }
  const InteractionProperties& interaction(Index a, Index b) const {
    return props_[a * size() + b];
  }

 private:
  std::vector<Material> materials_;
  std::vector<InteractionProperties> props_;
  std::vector<std::uint8_t> defined_;
};

}  // namespace pelletdem
