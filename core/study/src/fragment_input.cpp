// SPDX-License-Identifier: MIT
#include "pelletdem/fragments.hpp"
#include "pelletdem/simulation.hpp"

namespace pelletdem {

FragmentInput fragment_input(const Simulation& sim) {
  FragmentInput in{sim.particles.position, sim.particles.radius, sim.particles.mass, {}, {}, {}, 0};
  if (!sim.bonds_created()) return in;
  in.first = sim.bonds.first;
  in.second = sim.bonds.second;
  in.intact = sim.bonds.intact();
  const std::vector<std::uint8_t>& debris = sim.bond_removed_with_debris();
  for (std::size_t b = 0; b < debris.size(); ++b) in.intact[b] |= debris[b];
  in.bonds_initial = sim.bonds_initial();
  return in;
}

}  // namespace pelletdem
