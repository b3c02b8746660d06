// SPDX-License-Identifier: MIT
#include "pelletdem/timestep.hpp"

#include <cmath>
#include <limits>

namespace pelletdem {

double rayleigh_timestep(const ParticleStore& p, const MaterialTable& materials) {
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Material& m = materials[p.material[i]];
    const double g = m.shear_modulus();
    const double value =
        kPi * p.radius[i] * std::sqrt(m.density / g) / (0.1631 * m.poisson_ratio + 0.8766);
    dt = std::min(dt, value);
  }
  return dt;
}

}  // namespace pelletdem
