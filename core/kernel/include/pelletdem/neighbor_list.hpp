// SPDX-License-Identifier: MIT
#pragma once
/// Verlet neighbour list built from a cell list, with a skin. Pairs are kept
/// sorted by (i, j); contact history lives beside each pair and is carried
/// over to the new list at every rebuild, so it survives rebuilds.
#include <cstdint>
#include <vector>

#include "pelletdem/particle_store.hpp"
#include "pelletdem/state_archive.hpp"

namespace pelletdem {

class NeighborList {
 public:
  std::vector<Index> first;  ///< i < j
  std::vector<Index> second;
  std::vector<Vec3> tangential_spring;  ///< contact history per pair (zero while apart)
  std::vector<Vec3> rolling_spring;

  void set_skin(double skin) { skin_ = skin; }
  double skin() const { return skin_; }
  std::size_t size() const { return first.size(); }
  std::uint64_t rebuild_count() const { return rebuilds_; }

  /// Forces a rebuild at the next check (e.g. after a bond broke).
  void invalidate() { reference_position_.clear(); }
  /// True if some particle moved more than half the skin since the last build.
  bool needs_rebuild(const ParticleStore& particles) const;
  /// True if the list has no reference position per particle (with particles: never built,
  /// invalidated, or the particles changed in number): the displacement test cannot clear it.
  bool stale(const ParticleStore& particles) const {
    return reference_position_.size() != particles.size();
  }
  /// The positions of the last build, for a displacement test folded into the drift
  /// (kick_drift's DriftWatch); needs_rebuild is that test when !stale.
  const std::vector<Vec3>& reference_positions() const { return reference_position_; }
  /// |x − x_ref|² above which a particle has moved more than half the skin.
  double rebuild_distance2() const { return 0.25 * skin_ * skin_; }
  /// Adds the pairs of `keys` (i < j; e.g. bonds that just broke, which the list excluded) that
  /// it lacks, with fresh history, keeping it sorted and indexed; a pair already in it is left
  /// alone. Instead of a rebuild: the list stays a superset of the pairs within reach, and the
  /// contacts found from it (the touching pairs, in key order) are those a rebuild would give.
  void insert(std::vector<std::uint64_t> keys);
  /// Rebuilds from a cell list; pairs whose key is in `excluded` (sorted keys, e.g. bonded pairs)
  /// are skipped.
  void rebuild(const ParticleStore& particles, const std::vector<std::uint64_t>& excluded);

  /// Checkpoints: the pairs with their histories, the rebuild count and the reference positions
  /// (so the next rebuild happens at the same step).
  void save_state(StateWriter& out) const;
  void restore_state(StateReader& in);

  static std::uint64_t key(Index i, Index j) { return (static_cast<std::uint64_t>(i) << 32) | j; }

  /// The pairs of each particle, for a scatter that runs in parallel over particles and still
  /// adds every particle's loads in pair order: the pairs with particle i first are the slots
  /// [first_offset[i], first_offset[i+1]) (the list is sorted by key), those with i second are
  /// as_second[second_offset[i] .. second_offset[i+1]), in ascending slot order. Built by
  /// rebuild(), and by index_particles() after a restore.
  std::vector<std::size_t> first_offset, second_offset;
  std::vector<std::uint32_t> as_second;
  /// Builds the per-particle index for `particles` particles; throws StateFormatError if the
  /// pairs are not sorted by key with i < j < particles (a restored list).
  void index_particles(std::size_t particles);

 private:
  double skin_ = 0.0;
  std::uint64_t rebuilds_ = 0;
  std::vector<Vec3> reference_position_;
};

}  // namespace pelletdem
