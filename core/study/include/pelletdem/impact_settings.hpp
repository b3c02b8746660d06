// SPDX-License-Identifier: MIT
#pragma once
/// The settings of a drop / impact test (`/protocol` with `type: impact`; the protocol itself:
/// impact_protocol.hpp, docs/theory.md §7.8).
#include <cstdint>
#include <optional>
#include <string>

namespace pelletdem {

/// Which way the pellet's axis (the packing's z axis) meets the plate.
enum class ImpactOrientation {
  axial,    ///< axis along the impact direction: an end face hits first
  lateral,  ///< axis across the impact direction: the side hits first
  random,   ///< a uniformly random rotation drawn from the orientation seed
};

struct ImpactSettings {
  std::string plate_material;
  double impact_speed = 0.0;          ///< m/s at the first touch (given, or sqrt(2 g h))
  std::optional<double> drop_height;  ///< m, when the speed comes from a free fall
  ImpactOrientation orientation = ImpactOrientation::axial;
  std::uint64_t orientation_seed = 1;  ///< random orientation (default: from /seed)
  double gap = 1e-4;                   ///< m between the lowest sphere and the plate at t = 0
  double rest_energy_fraction = 0.01;  ///< stop: kinetic energy below this share of the impact's
  double separation_time = 2e-5;  ///< s without plate contact, every fragment moving away: stop
  double max_time = 5e-3;         ///< s, stop (whatever the state)
  double sample_every = 1e-6;     ///< s between the rows of impact.csv
  double broken_largest_fraction = 0.9;  ///< broken when the largest fragment holds less mass
  int impacts = 1;  ///< impacts in the chain: after each, the surviving fragments go again
  bool relaunch_all_above_sieve =
      false;  ///< relaunch every fragment above the sieve, not the largest
};

}  // namespace pelletdem
