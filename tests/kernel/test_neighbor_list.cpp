// SPDX-License-Identifier: MIT
// Neighbour list: the cell-list build finds exactly the brute-force pairs within
// r_i + r_j + skin, excludes listed pairs, and carries contact history over rebuilds.
#include <catch2/catch.hpp>
#include <pelletdem/neighbor_list.hpp>
#include <pelletdem/random.hpp>
#include <set>

#include "test_support.hpp"

using namespace pelletdem;

namespace {

ParticleStore random_cloud(std::size_t n, std::uint64_t seed) {
  return test::random_spheres(n, seed, Vec3(0.01, 0.004, 0.02), 0.2e-3, 0.35e-3);
}

std::set<std::uint64_t> brute_force(const ParticleStore& p, double skin) {
  std::set<std::uint64_t> out;
  for (Index i = 0; i < p.size(); ++i) {
    for (Index j = i + 1; j < p.size(); ++j) {
      const double range = p.radius[i] + p.radius[j] + skin;
      if ((p.position[j] - p.position[i]).squaredNorm() < range * range)
        out.insert(NeighborList::key(i, j));
    }
  }
  return out;
}

}  // namespace

TEST_CASE("Neighbour list equals brute force", "[neighbor]") {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    auto p = random_cloud(1500, seed);
    NeighborList list;
    list.set_skin(0.1e-3);
    list.rebuild(p, {});
    std::set<std::uint64_t> found;
    for (std::size_t k = 0; k < list.size(); ++k) {
      REQUIRE(list.first[k] < list.second[k]);
      if (k > 0)
        REQUIRE(NeighborList::key(list.first[k - 1], list.second[k - 1]) <
                NeighborList::key(list.first[k], list.second[k]));
      found.insert(NeighborList::key(list.first[k], list.second[k]));
    }
    const auto expected = brute_force(p, 0.1e-3);
    CHECK(found.size() > 100);
    CHECK(found == expected);
  }
}

TEST_CASE("Neighbour list skips excluded pairs and keeps history across rebuilds", "[neighbor]") {
  auto p = random_cloud(800, 9);
  NeighborList list;
  list.set_skin(0.1e-3);
  list.rebuild(p, {});
  REQUIRE(list.size() > 10);
  const std::uint64_t excluded = NeighborList::key(list.first[0], list.second[0]);
  for (std::size_t k = 0; k < list.size(); ++k) {
    list.tangential_spring[k] = Vec3(static_cast<double>(k), 1.0, 2.0);
    list.rolling_spring[k] = Vec3(0.0, static_cast<double>(k), 3.0);
  }
  std::vector<std::pair<std::uint64_t, double>> before;
  for (std::size_t k = 0; k < list.size(); ++k)
    before.emplace_back(NeighborList::key(list.first[k], list.second[k]), static_cast<double>(k));

  CHECK_FALSE(list.needs_rebuild(p));
  p.position[5] += Vec3(0.06e-3, 0, 0);  // more than skin/2
  CHECK(list.needs_rebuild(p));
  list.rebuild(p, {excluded});
  std::size_t carried = 0;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const auto key = NeighborList::key(list.first[k], list.second[k]);
    REQUIRE(key != excluded);
    auto it = std::lower_bound(before.begin(), before.end(), std::make_pair(key, -1.0));
    if (it != before.end() && it->first == key) {
      CHECK(list.tangential_spring[k] == Vec3(it->second, 1.0, 2.0));
      CHECK(list.rolling_spring[k] == Vec3(0.0, it->second, 3.0));
      ++carried;
    } else {
      CHECK(list.tangential_spring[k] == Vec3::Zero());
    }
  }
  CHECK(carried + 3 >= before.size());
}

TEST_CASE("Neighbour list asks for a rebuild when any one particle moves half the skin",
          "[neighbor]") {
  // 3000 particles: the check runs over the threads (more than 2048), and the mover is the last.
  auto p = random_cloud(3000, 4);
  NeighborList list;
  list.set_skin(0.1e-3);
  list.rebuild(p, {});
  CHECK_FALSE(list.needs_rebuild(p));
  for (const std::size_t who : {std::size_t{0}, std::size_t{1500}, std::size_t{2999}}) {
    const Vec3 kept = p.position[who];
    p.position[who].x() += 0.49 * 0.1e-3;  // under half the skin: no rebuild yet
    CHECK_FALSE(list.needs_rebuild(p));
    p.position[who].x() = kept.x() + 0.51 * 0.1e-3;
    CHECK(list.needs_rebuild(p));
    p.position[who] = kept;
  }
}

TEST_CASE("Inserting pairs a list excluded gives the rebuilt list, histories kept", "[neighbor]") {
  auto p = random_cloud(1500, 5);
  NeighborList full;
  full.set_skin(0.1e-3);
  full.rebuild(p, {});
  REQUIRE(full.size() > 100);
  // Exclude every seventh pair, as bonds exclude theirs, and give each listed pair a history.
  std::vector<std::uint64_t> excluded;
  for (std::size_t k = 0; k < full.size(); k += 7)
    excluded.push_back(NeighborList::key(full.first[k], full.second[k]));
  NeighborList list;
  list.set_skin(0.1e-3);
  list.rebuild(p, excluded);
  REQUIRE(list.size() + excluded.size() == full.size());
  for (std::size_t k = 0; k < list.size(); ++k)
    list.tangential_spring[k] = Vec3(static_cast<double>(k), 1.0, 2.0);
  const std::vector<Vec3> springs = list.tangential_spring;
  const std::vector<Index> before_first = list.first, before_second = list.second;
  // The excluded pairs "break", given in any order, one twice, and one pair already listed.
  std::vector<std::uint64_t> broken(excluded.rbegin(), excluded.rend());
  broken.push_back(excluded.front());
  broken.push_back(NeighborList::key(list.first[3], list.second[3]));
  list.insert(broken);
  REQUIRE(list.size() == full.size());
  CHECK(list.first == full.first);
  CHECK(list.second == full.second);
  // The old pairs keep their histories; the added ones start from zero.
  std::size_t old_k = 0, added = 0;
  for (std::size_t k = 0; k < list.size(); ++k) {
    if (old_k < before_first.size() && list.first[k] == before_first[old_k] &&
        list.second[k] == before_second[old_k]) {
      CHECK(list.tangential_spring[k] == springs[old_k]);
      ++old_k;
    } else {
      CHECK(list.tangential_spring[k] == Vec3::Zero());
      ++added;
    }
  }
  CHECK(added == excluded.size());
  // The per-particle index is that of the rebuilt list.
  full.index_particles(p.size());
  CHECK(list.first_offset == full.first_offset);
  CHECK(list.second_offset == full.second_offset);
  CHECK(list.as_second == full.as_second);
}
