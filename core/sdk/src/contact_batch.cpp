// SPDX-License-Identifier: MIT
#include "pelletdem/contact_batch.hpp"

namespace pelletdem {

void PairContactBatch::clear() {
  first.clear();
  second.clear();
  normal.clear();
  distance.clear();
  overlap.clear();
  tangential_spring.clear();
  rolling_spring.clear();
}

void PairContactBatch::push(Index i, Index j, const Vec3& n, double d, double delta,
                            const Vec3& spring, const Vec3& rolling) {
  first.push_back(i);
  second.push_back(j);
  normal.push_back(n);
  distance.push_back(d);
  overlap.push_back(delta);
  tangential_spring.push_back(spring);
  rolling_spring.push_back(rolling);
}

void PairContactBatch::resize(std::size_t n, bool rolling_history) {
  first.resize(n);
  second.resize(n);
  normal.resize(n);
  distance.resize(n);
  overlap.resize(n);
  tangential_spring.resize(n);
  rolling_spring.resize(rolling_history ? n : 0);
}

void PairContactBatch::resize_outputs() {
  force_on_first.assign(size(), Vec3::Zero());
  torque_on_first.assign(size(), Vec3::Zero());
  torque_on_second.assign(size(), Vec3::Zero());
}

void WallContactBatch::clear() {
  particle.clear();
  wall.clear();
  normal.clear();
  overlap.clear();
  wall_velocity.clear();
  tangential_spring.clear();
  rolling_spring.clear();
}

void WallContactBatch::push(Index p, Index w, const Vec3& n, double delta, const Vec3& wall_v) {
  particle.push_back(p);
  wall.push_back(w);
  normal.push_back(n);
  overlap.push_back(delta);
  wall_velocity.push_back(wall_v);
}

void WallContactBatch::drop_particles(const std::vector<std::uint8_t>& drop) {
  std::size_t kept = 0;
  for (std::size_t k = 0; k < size(); ++k) {
    if (particle[k] < drop.size() && drop[particle[k]]) continue;
    particle[kept] = particle[k];
    wall[kept] = wall[k];
    normal[kept] = normal[k];
    overlap[kept] = overlap[k];
    wall_velocity[kept] = wall_velocity[k];
    ++kept;
  }
  particle.resize(kept);
  wall.resize(kept);
  normal.resize(kept);
  overlap.resize(kept);
  wall_velocity.resize(kept);
}

void WallContactBatch::resize_outputs() {
  tangential_spring.resize(size(), Vec3::Zero());
  rolling_spring.resize(size(), Vec3::Zero());
  force_on_particle.assign(size(), Vec3::Zero());
  torque_on_particle.assign(size(), Vec3::Zero());
}

}  // namespace pelletdem
