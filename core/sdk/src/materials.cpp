// SPDX-License-Identifier: MIT
#include "pelletdem/materials.hpp"

namespace pelletdem {

Index MaterialTable::add(Material m) {
  const std::size_t old_n = materials_.size();
  const std::size_t n = old_n + 1;
  std::vector<InteractionProperties> props(n * n);
  std::vector<std::uint8_t> defined(n * n, 0);
  for (std::size_t a = 0; a < old_n; ++a) {
    for (std::size_t b = 0; b < old_n; ++b) {
      props[a * n + b] = props_[a * old_n + b];
      defined[a * n + b] = defined_[a * old_n + b];
    }
  }
  props_ = std::move(props);
  defined_ = std::move(defined);
  materials_.push_back(std::move(m));
  return static_cast<Index>(old_n);
}

std::optional<Index> MaterialTable::find(const std::string& name) const {
  for (std::size_t i = 0; i < materials_.size(); ++i) {
    if (materials_[i].name == name) return static_cast<Index>(i);
  }
  return std::nullopt;
}

void MaterialTable::set_interaction(Index a, Index b, const InteractionProperties& p) {
  const std::size_t n = size();
  props_[a * n + b] = p;
  props_[b * n + a] = p;
  defined_[a * n + b] = 1;
  defined_[b * n + a] = 1;
}

}  // namespace pelletdem
