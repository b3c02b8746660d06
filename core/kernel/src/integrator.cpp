// SPDX-License-Identifier: MIT
#include "pelletdem/integrator.hpp"

namespace pelletdem {

void kick(ParticleStore& p, double dt) {
  const double half = 0.5 * dt;
  const auto n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for schedule(static) if (n > 2048)
  for (std::ptrdiff_t i = 0; i < n; ++i) {
    p.velocity[i] += (half * p.inv_mass[i]) * p.force[i];
    p.angular_velocity[i] += (half * p.inv_inertia[i]) * p.torque[i];
  }
}

void kick_drift(ParticleStore& p, double dt) {
  kick(p, dt);
  const auto n = static_cast<std::ptrdiff_t>(p.size());
#pragma omp parallel for schedule(static) if (n > 2048)
  for (std::ptrdiff_t i = 0; i < n; ++i) p.position[i] += dt * p.velocity[i];
}

}  // namespace pelletdem
