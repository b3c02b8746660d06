// SPDX-License-Identifier: MIT
#include "pelletdem/integrator.hpp"

namespace pelletdem {

void kick(ParticleStore& p, double dt) {
  const double half = 0.5 * dt;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.velocity[i] += (half * p.inv_mass[i]) * p.force[i];
    p.angular_velocity[i] += (half * p.inv_inertia[i]) * p.torque[i];
  }
}

void kick_drift(ParticleStore& p, double dt) {
  kick(p, dt);
  for (std::size_t i = 0; i < p.size(); ++i) p.position[i] += dt * p.velocity[i];
}

}  // namespace pelletdem
