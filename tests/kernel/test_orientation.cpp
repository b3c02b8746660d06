// SPDX-License-Identifier: MIT
// The orientation integrated from the angular velocity (docs/theory.md §1.2): a free sphere
// spinning at w for a time t turns by |w|·t about w (the quaternion (cos θ/2, sin θ/2·n)), two
// rotations in turn compose in world order (the later on the left), tracking the orientation
// changes nothing in the dynamics, and the vectorised orientation kernel gives the scalar step's
// bits.
#include <catch2/catch.hpp>
#include <cmath>
#include <pelletdem/orientation_kernel.hpp>
#include <pelletdem/random.hpp>

#include "test_support.hpp"

using namespace pelletdem;
using test::sphere;

namespace {

std::unique_ptr<Simulation> free_sphere(const Vec3& spin) {
  auto doc = test::minimal_scenario();
  doc["particles"]["inline"] =
      nlohmann::json::array({sphere(Vec3::Zero(), 1e-3, Vec3::Zero(), spin)});
  doc["time_step"] = {{"mode", "fixed"}, {"value", 1e-6}};
  auto sim = test::build(doc);
  sim->particles.track_orientation();
  return sim;
}

/// The rotation by `angle` about the unit `axis`.
Eigen::Quaterniond turn(double angle, const Vec3& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

/// The angle between two orientations (rad), whatever the sign of either quaternion.
double angle_between(const Quaternion& q, const Eigen::Quaterniond& expected) {
  const Eigen::Quaterniond got(q.w, q.x, q.y, q.z);
  return got.angularDistance(expected);
}

}  // namespace

TEST_CASE("a free spinning sphere turns by |w|t about w", "[orientation]") {
  const Vec3 axis = Vec3(1.0, 2.0, 2.0) / 3.0;
  const double w = 300.0;  // rad/s: 1.5 rad in 5000 steps of 1 µs
  auto sim = free_sphere(w * axis);
  for (int n = 0; n < 5000; ++n) sim->step();
  const Quaternion& q = sim->particles.orientation[0];
  // The update's angle error is (4/15)(|w|dt/2)^5 = 2e-20 rad per step; what is left is
  // rounding, about 1e-16 per step: 5e-13 rad in 5000 steps at most.
  CHECK(angle_between(q, turn(w * sim->time(), axis)) < 1e-11);
  CHECK(std::abs(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z - 1.0) < 1e-14);
}

TEST_CASE("two rotations in turn compose in world order", "[orientation]") {
  auto sim = free_sphere(Vec3(0.0, 0.0, 500.0));
  for (int n = 0; n < 2000; ++n) sim->step();  // 1 rad about z
  const double t1 = sim->time();
  sim->particles.angular_velocity[0] = Vec3(400.0, 0.0, 0.0);
  for (int n = 0; n < 2000; ++n) sim->step();  // then 0.8 rad about x
  const double t2 = sim->time() - t1;
  const Eigen::Quaterniond expected =
      turn(400.0 * t2, Vec3::UnitX()) * turn(500.0 * t1, Vec3::UnitZ());
  const Eigen::Quaterniond wrong_order =
      turn(500.0 * t1, Vec3::UnitZ()) * turn(400.0 * t2, Vec3::UnitX());
  const Quaternion& q = sim->particles.orientation[0];
  CHECK(angle_between(q, expected) < 1e-11);
  CHECK(angle_between(q, wrong_order) > 0.1);
}

TEST_CASE("tracking the orientation leaves the dynamics bit for bit", "[orientation]") {
  auto doc = test::minimal_scenario();
  doc["interactions"][0]["rolling_friction"] = 0.2;
  doc["particles"]["inline"] = nlohmann::json::array(
      {sphere(Vec3::Zero(), 1e-3, Vec3(0.5, 0.0, 0.0), Vec3(0.0, 200.0, 50.0)),
       sphere(Vec3(2.2e-3, 0.1e-3, 0.0), 1e-3, Vec3(-0.5, 0.0, 0.0), Vec3(30.0, 0.0, -100.0))});
  doc["time_step"] = {{"mode", "fixed"}, {"value", 1e-7}};
  auto plain = test::build(doc);
  auto tracked = test::build(doc);
  tracked->particles.track_orientation();
  REQUIRE_FALSE(plain->particles.tracks_orientation());
  std::size_t touching = 0;
  for (int n = 0; n < 6000; ++n) {
    plain->step();
    tracked->step();
    touching += plain->pair_contacts().size();
  }
  CHECK(touching > 100);  // they collided
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK(plain->particles.position[i] == tracked->particles.position[i]);
    CHECK(plain->particles.angular_velocity[i] == tracked->particles.angular_velocity[i]);
  }
}

TEST_CASE("the orientation kernel gives the scalar step's bits on every instruction set",
          "[orientation][kernel]") {
  // The scalar step, written out: h = (Δt/2)(1 + x²/3) ω, q ← normalise(q + (0, h) ⊗ q).
  const auto scalar = [](Quaternion q, const Vec3& w, double dt) {
    const double half = 0.5 * dt;
    const double x2 = half * half * w.squaredNorm();
    const double scale = half * (1.0 + x2 / 3.0);
    const double hx = scale * w.x(), hy = scale * w.y(), hz = scale * w.z();
    const double nw = q.w - (hx * q.x + hy * q.y + hz * q.z);
    const double nx = q.x + (hx * q.w + hy * q.z - hz * q.y);
    const double ny = q.y + (hy * q.w + hz * q.x - hx * q.z);
    const double nz = q.z + (hz * q.w + hx * q.y - hy * q.x);
    const double inv = 1.0 / std::sqrt(nw * nw + nx * nx + ny * ny + nz * nz);
    return Quaternion{nw * inv, nx * inv, ny * inv, nz * inv};
  };
  Rng rng(31);
  std::vector<Quaternion> start;
  std::vector<Vec3> w;
  for (std::size_t i = 0; i < 1037; ++i) {
    Eigen::Quaterniond q(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1),
                         rng.uniform(-1, 1));
    q.normalize();
    start.push_back(Quaternion{q.w(), q.x(), q.y(), q.z()});
    const Vec3 spin(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    w.push_back(i % 10 == 0 ? Vec3(Vec3::Zero()) : Vec3(1e4 * spin));  // some at rest
  }
  const double dt = 3e-7;
  std::vector<double> expect;
  for (std::size_t i = 0; i < start.size(); ++i) {
    const Quaternion q = scalar(start[i], w[i], dt);
    expect.insert(expect.end(), {q.w, q.x, q.y, q.z});
  }
  for (const KernelIsa isa : {KernelIsa::baseline, KernelIsa::avx2, KernelIsa::avx512}) {
    if (!kernel_isa_supported(isa)) continue;
    INFO("instruction set " << static_cast<int>(isa));
    std::vector<Quaternion> q = start;
    rotate_range(isa, q.data(), w.data(), dt, 0, 5);
    rotate_range(isa, q.data(), w.data(), dt, 5, q.size());
    std::vector<double> got;
    for (const Quaternion& r : q) got.insert(got.end(), {r.w, r.x, r.y, r.z});
    CHECK(test::same_bits(got, expect));
  }
}
