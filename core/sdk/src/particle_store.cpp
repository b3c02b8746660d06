// SPDX-License-Identifier: MIT
#include "pelletdem/particle_store.hpp"

namespace pelletdem {

Index ParticleStore::add(const ParticleInit& init, double density) {
  const double m = density * 4.0 / 3.0 * kPi * init.radius * init.radius * init.radius;
  const double inertia_value = 0.4 * m * init.radius * init.radius;
  position.push_back(init.position);
  velocity.push_back(init.velocity);
  angular_velocity.push_back(init.angular_velocity);
  force.push_back(Vec3::Zero());
  torque.push_back(Vec3::Zero());
  radius.push_back(init.radius);
  mass.push_back(m);
  inertia.push_back(inertia_value);
  inv_mass.push_back(init.kinematic ? 0.0 : 1.0 / m);
  inv_inertia.push_back(init.kinematic ? 0.0 : 1.0 / inertia_value);
  material.push_back(init.material);
  kinematic.push_back(init.kinematic ? 1 : 0);
  id.push_back(static_cast<std::uint64_t>(id.size()));
  return static_cast<Index>(position.size() - 1);
}

void ParticleStore::reserve(std::size_t n) {
  position.reserve(n);
  velocity.reserve(n);
  angular_velocity.reserve(n);
  force.reserve(n);
  torque.reserve(n);
  radius.reserve(n);
  mass.reserve(n);
  inv_mass.reserve(n);
  inertia.reserve(n);
  inv_inertia.reserve(n);
  material.reserve(n);
  kinematic.reserve(n);
  id.reserve(n);
}

void ParticleStore::zero_loads() {
  const auto n_force = static_cast<std::ptrdiff_t>(force.size());
  const auto n_torque = static_cast<std::ptrdiff_t>(torque.size());
#pragma omp parallel if (n_force > 2048)
  {
#pragma omp for schedule(static) nowait
    for (std::ptrdiff_t i = 0; i < n_force; ++i) force[i].setZero();
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = 0; i < n_torque; ++i) torque[i].setZero();
  }
}

}  // namespace pelletdem
