// SPDX-License-Identifier: MIT
#include "pelletdem/plate_detection.hpp"

#include <cmath>

namespace pelletdem {

std::vector<Index> plate_candidates(const ParticleStore& particles, const Plane& plate,
                                    double margin) {
  // A serial pass: it runs at neighbour-list rebuilds (and when a plane has moved half a skin),
  // each of which costs far more.
  std::vector<Index> out;
  for (std::size_t i = 0; i < particles.size(); ++i)
    if (plate.overlap(particles, i) > -margin) out.push_back(static_cast<Index>(i));
  return out;
}

void PlateCandidates::detect(const ParticleStore& p, const Plane& plate, Index wall, double skin,
                             std::uint64_t epoch, WallContactBatch& out) {
  // The plane's allowance is a little under s/2, so rounding cannot close the margin.
  const bool moved = std::abs((plate.point - point_).dot(plate.normal)) > 0.499 * skin;
  if (!valid_ || epoch != epoch_ || p.size() != particles_ || plate.normal != normal_ || moved) {
    candidates_ = plate_candidates(p, plate, 1.5 * skin);
    valid_ = true;
    epoch_ = epoch;
    particles_ = p.size();
    point_ = plate.point;
    normal_ = plate.normal;
    ++searches_;
  }
  const Vec3 n = -plate.normal;
  for (const Index i : candidates_) {
    const double delta = plate.overlap(p, i);  // Plane::detect's test and operations
    if (delta > 0.0) out.push(i, wall, n, delta, plate.velocity);
  }
}

}  // namespace pelletdem
