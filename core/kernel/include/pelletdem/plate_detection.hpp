// SPDX-License-Identifier: MIT
#pragma once
/// Contact detection for planes (kernel plates and plane plugins) from a candidate list: the
/// contacts `Plane::detect` appends, in the same order and with the same bits, from a pass over
/// the few particles near the plane instead of over all of them.
#include <cstdint>
#include <vector>

#include "pelletdem/contact_batch.hpp"
#include "pelletdem/geometry.hpp"
#include "pelletdem/particle_store.hpp"

namespace pelletdem {

/// The particles with δ_n > −margin on `plate`, ascending.
std::vector<Index> plate_candidates(const ParticleStore& particles, const Plane& plate,
                                    double margin);

/// One plane's candidates, kept between steps.
///
/// Between two rebuilds of the neighbour list no particle moves more than half its skin s from
/// where it was at the rebuild (the list's rule), so no more than s between two of those steps;
/// while the plane has moved less than s/2 along its normal since the candidates were found,
/// every δ_n changed by less than 1.5 s, and only the candidates, the particles with
/// δ_n > −1.5 s then, can touch it. The candidates are found again when the list was
/// rebuilt (`epoch`, its rebuild count, changed), the plane moved s/2 or turned, the particle
/// count changed, or after reset() (a restored state).
class PlateCandidates {
 public:
  /// Appends the contacts of `plate` as wall `wall`, in particle order.
  void detect(const ParticleStore& particles, const Plane& plate, Index wall, double skin,
              std::uint64_t epoch, WallContactBatch& out);
  void reset() { valid_ = false; }
  std::size_t size() const { return candidates_.size(); }
  /// How many times the candidates were found (for tests and diagnostics).
  std::uint64_t searches() const { return searches_; }

 private:
  bool valid_ = false;
  std::uint64_t epoch_ = 0, searches_ = 0;
  std::size_t particles_ = 0;
  Vec3 point_ = Vec3::Zero(), normal_ = Vec3::Zero();
  std::vector<Index> candidates_;
};

}  // namespace pelletdem
