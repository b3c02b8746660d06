// SPDX-License-Identifier: MIT
#pragma once
/// Structure-of-arrays particle store: one contiguous column per field.
#include <vector>

#include "pelletdem/types.hpp"

namespace pelletdem {

/// Initial state of one sphere, as read from a scenario, a file or a generator.
struct ParticleInit {
  Vec3 position = Vec3::Zero();          ///< m
  double radius = 0.0;                   ///< m
  Vec3 velocity = Vec3::Zero();          ///< m/s
  Vec3 angular_velocity = Vec3::Zero();  ///< rad/s
  Index material = 0;
  bool kinematic = false;  ///< prescribed v, w (not integrated)
};

class ParticleStore {
 public:
  std::vector<Vec3> position;           ///< m
  std::vector<Vec3> velocity;           ///< m/s
  std::vector<Vec3> angular_velocity;   ///< rad/s
  std::vector<Vec3> force;              ///< N, zeroed every step
  std::vector<Vec3> torque;             ///< N·m, zeroed every step
  std::vector<double> radius;           ///< m
  std::vector<double> mass;             ///< kg
  std::vector<double> inv_mass;         ///< 1/kg (0 for kinematic particles)
  std::vector<double> inertia;          ///< kg·m², solid sphere 2/5 m r²
  std::vector<double> inv_inertia;      ///< 1/(kg·m²) (0 for kinematic particles)
  std::vector<Index> material;          ///< index into the MaterialTable
  std::vector<std::uint8_t> kinematic;  ///< 1 = prescribed motion
  std::vector<std::uint64_t> id;        ///< stable id (input order), survives reordering
  /// Orientation, integrated from the angular velocity only when an output asks for it (empty
  /// otherwise: the dynamics of spheres do not depend on it). See track_orientation().
  std::vector<Quaternion> orientation;

  std::size_t size() const { return position.size(); }
  /// Appends a sphere of the given density (kg/m³); returns its index.
  Index add(const ParticleInit& init, double density);
  void reserve(std::size_t n);
  void zero_loads();
  /// Starts integrating the orientation of every sphere, from the identity now.
  void track_orientation() { orientation.assign(size(), Quaternion{}); }
  bool tracks_orientation() const { return !orientation.empty() && orientation.size() == size(); }
};

}  // namespace pelletdem
