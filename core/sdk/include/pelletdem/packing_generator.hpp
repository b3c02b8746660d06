// SPDX-License-Identifier: MIT
#pragma once
/// Packing-generator plugin interface: makes sphere positions and radii.
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "pelletdem/plugin_api.hpp"
#include "pelletdem/types.hpp"

namespace pelletdem {

struct Sphere {
  Vec3 position;  ///< m
  double radius;  ///< m
};

class PackingGenerator : public PluginObject {
 public:
  /// The plugin kind of this interface (the registry deduces it from the type).
  static constexpr PluginKind kind = PluginKind::packing;
  virtual void configure(const nlohmann::json& params) = 0;
  /// Deterministic for a given seed.
  virtual std::vector<Sphere> generate(std::uint64_t seed) = 0;
};

}  // namespace pelletdem
