// SPDX-License-Identifier: MIT
#pragma once
/// Batches of active contacts handed to a contact model in one call. The core
/// fills the geometry and the history; the model writes loads and history.
#include <cstdint>
#include <vector>

#include "pelletdem/types.hpp"

namespace pelletdem {

/// Particle–particle contacts (physical spheres overlap, pair not bonded).
struct PairContactBatch {
  std::vector<Index> first;      ///< particle i (i < j)
  std::vector<Index> second;     ///< particle j
  std::vector<Vec3> normal;      ///< unit vector from i to j
  std::vector<double> distance;  ///< centre distance d, m
  std::vector<double> overlap;   ///< δ_n = r_i + r_j − d > 0, m
  // History, read and updated by the model (global components).
  std::vector<Vec3> tangential_spring;  ///< δ_t, m
  std::vector<Vec3> rolling_spring;     ///< elastic rolling moment M_k, N·m
  // Output loads.
  std::vector<Vec3> force_on_first;    ///< N; the load on j is its negative
  std::vector<Vec3> torque_on_first;   ///< N·m
  std::vector<Vec3> torque_on_second;  ///< N·m

  std::size_t size() const { return first.size(); }
  void clear();
  void push(Index i, Index j, const Vec3& n, double d, double delta, const Vec3& spring,
            const Vec3& rolling);
  /// `n` entries in every input column, to be filled in place (in parallel); rolling_spring is
  /// left empty when `rolling_history` is false (ContactModel::uses_rolling_history).
  void resize(std::size_t n, bool rolling_history = true);
  void resize_outputs();
};

/// Particle–geometry contacts.
struct WallContactBatch {
  std::vector<Index> particle;
  std::vector<Index> wall;          ///< index into the simulation's geometry list
  std::vector<Vec3> normal;         ///< unit vector from the particle towards the wall
  std::vector<double> overlap;      ///< δ_n > 0, m
  std::vector<Vec3> wall_velocity;  ///< wall surface velocity at the contact point, m/s
  std::vector<Vec3> tangential_spring;
  std::vector<Vec3> rolling_spring;
  std::vector<Vec3> force_on_particle;   ///< N; the reaction on the wall is its negative
  std::vector<Vec3> torque_on_particle;  ///< N·m

  std::size_t size() const { return particle.size(); }
  void clear();
  void push(Index p, Index w, const Vec3& n, double delta, const Vec3& wall_v);
  /// Drops, in place and keeping the order, the detected contacts whose particle is flagged
  /// in `drop` (indexed by particle); call before the history and outputs are filled.
  void drop_particles(const std::vector<std::uint8_t>& drop);
  void resize_outputs();
};

}  // namespace pelletdem
