// SPDX-License-Identifier: MIT
#include "pelletdem/bond_model.hpp"

namespace pelletdem {

void BondStore::add(Index a, Index b) {
  first.push_back(a);
  second.push_back(b);
  intact.push_back(1);
  force_on_first.emplace_back(Vec3::Zero());
  torque_on_first.emplace_back(Vec3::Zero());
  force_on_second.emplace_back(Vec3::Zero());
  torque_on_second.emplace_back(Vec3::Zero());
  ratio_tension.push_back(0.0);
  ratio_compression.push_back(0.0);
  ratio_shear.push_back(0.0);
}

}  // namespace pelletdem
