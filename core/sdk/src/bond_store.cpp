// SPDX-License-Identifier: MIT
#include "pelletdem/bond_model.hpp"

namespace pelletdem {

void BondStore::add(Index a, Index b) {
  first.push_back(a);
  second.push_back(b);
  intact_.push_back(1);
  if (keep_loads_) {
    force_on_first.emplace_back(Vec3::Zero());
    torque_on_first.emplace_back(Vec3::Zero());
    torque_on_second.emplace_back(Vec3::Zero());
  }
}

void BondStore::reserve(std::size_t n) {
  first.reserve(n);
  second.reserve(n);
  intact_.reserve(n);
  if (keep_loads_) {
    force_on_first.reserve(n);
    torque_on_first.reserve(n);
    torque_on_second.reserve(n);
  }
}

void BondStore::keep_loads(bool keep) {
  keep_loads_ = keep;
  for (auto* column : {&force_on_first, &torque_on_first, &torque_on_second}) {
    if (keep) {
      column->resize(size(), Vec3::Zero());
    } else {
      *column = {};
    }
  }
}

void BondStore::set_failure_modes(std::size_t modes) {
  modes_ = modes;
}

bool BondStore::mark_broken(std::size_t b) {
  if (!intact_[b]) return false;
  intact_[b] = 0;
  return true;
}

}  // namespace pelletdem
