// SPDX-License-Identifier: MIT
// The vectorised Timoshenko bond kernel gives bit-identical results on every instruction set
// it is compiled for (AVX-512, AVX2, baseline) and for any split of the bonds into ranges:
// the property that makes the results independent of the CPU and of the thread count.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <pelletdem/random.hpp>
#include <vector>

#include "beam_kernel.hpp"

using namespace pelletdem;
using namespace pelletdem::timoshenko_beam;

namespace {

/// Random bonds between random particles, with a tenth of the bonds broken, strengths low
/// enough that some bonds break, and a few twist increments large enough to need the
/// quadrant reduction of the polynomial sine and cosine.
/// E_b 1 GPa, ν_b 0.3, f_s 10/9: the kernel's stiffnesses, recomputed per bond from r_b and L0.
constexpr BeamMaterial kMaterial{1e9, 0.3, 10.0 / 9.0};

struct KernelCase {
  static constexpr std::size_t kParticles = 200, kBonds = 701;
  std::vector<Index> first, second;
  std::vector<std::uint8_t> live;
  std::vector<double> position, velocity, angular_velocity, state;
  std::vector<double> force_a, torque_a, torque_b;  // the kept per-bond loads
  std::vector<std::uint8_t> broke;
  std::vector<Vec3> particle_force, particle_torque;  // the particles' sums, from a random start
  std::vector<std::uint32_t> lowest_bond;

  KernelCase() {
    Rng rng(2026);
    const auto u = [&](double lo, double hi) { return rng.uniform(lo, hi); };
    for (std::size_t p = 0; p < kParticles; ++p) {
      for (int a = 0; a < 3; ++a) {
        position.push_back(u(0.0, 5e-3));
        velocity.push_back(u(-1.0, 1.0));
        angular_velocity.push_back(u(-2e3, 2e3) * (p % 37 == 0 ? 1e4 : 1.0));
      }
    }
    state.assign(kColumns * kBonds, 0.0);
    const auto at = [&](std::size_t column, std::size_t b) -> double& {
      return state[column * kBonds + b];
    };
    for (std::size_t b = 0; b < kBonds; ++b) {
      const auto i = static_cast<Index>(b % kParticles);
      const auto j = static_cast<Index>((b * 7 + 3) % kParticles == i ? (i + 1) % kParticles
                                                                      : (b * 7 + 3) % kParticles);
      first.push_back(i);
      second.push_back(j);
      live.push_back(b % 10 == 3 ? 0 : (b % 7 == 1 ? 2 : 1));  // any non-zero flag is intact
      double d[3], len2 = 0.0;
      for (int a = 0; a < 3; ++a) {
        d[a] = position[3 * j + a] - position[3 * i + a];
        len2 += d[a] * d[a];
      }
      const double len = std::sqrt(len2);
      // e1 slightly off the current axis, e2 ⟂ e1 (from the least parallel global axis).
      double e1[3];
      for (int a = 0; a < 3; ++a) e1[a] = d[a] / len + u(-1e-3, 1e-3);
      const double n1 = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
      for (double& c : e1) c /= n1;
      const double g[3] = {std::abs(e1[0]) < 0.5 ? 1.0 : 0.0, std::abs(e1[0]) < 0.5 ? 0.0 : 1.0,
                           0.0};
      double e2[3] = {g[1] * e1[2] - g[2] * e1[1], g[2] * e1[0] - g[0] * e1[2],
                      g[0] * e1[1] - g[1] * e1[0]};
      const double n2 = std::sqrt(e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2]);
      for (int a = 0; a < 3; ++a) {
        at(kE1 + a, b) = e1[a];
        at(kE2 + a, b) = e2[a] / n2;
      }
      for (std::size_t c = 0; c < kStoredLoads; ++c)
        at(kF + c, b) = u(-1.0, 1.0) * (c < 3 ? 1.0 : 1e-4);
      at(kL0, b) = len * (1.0 + u(-1e-3, 1e-3));
      at(kRb, b) = u(0.1e-3, 0.3e-3);
      at(kLimitT, b) = u(1e6, 60e6);
      at(kLimitC, b) = u(1e6, 120e6);
      at(kLimitS, b) = u(1e6, 30e6);
    }
    for (auto* v : {&force_a, &torque_a, &torque_b}) v->assign(3 * kBonds, 0.0);
    broke.assign(kBonds, 0);
    for (std::size_t p = 0; p < kParticles; ++p) {
      particle_force.emplace_back(u(-1.0, 1.0), u(-1.0, 1.0), u(-1.0, 1.0));
      particle_torque.emplace_back(u(-1e-4, 1e-4), u(-1e-4, 1e-4), u(-1e-4, 1e-4));
    }
    lowest_bond.assign(kParticles, std::numeric_limits<std::uint32_t>::max());
    for (std::size_t b = kBonds; b-- > 0;)
      lowest_bond[first[b]] = lowest_bond[second[b]] = static_cast<std::uint32_t>(b);
  }

  /// Runs the kernel on [b0, b1) as one range of BondLoadSums would, keeping aside in
  /// `deferred` the loads of the particles an earlier range owns. Returns the range's break
  /// note (BondLoadWriter::note_break).
  std::uint8_t update(KernelIsa isa, BendingMoment moment, double shear_factor, std::size_t b0,
                      std::size_t b1, std::vector<DeferredBondLoad>& deferred) {
    const BondLoadTarget target{particle_force.data(), particle_torque.data(), lowest_bond.data()};
    std::uint8_t noted = 0;
    BondLoadWriter writer(target, b0, deferred, noted);
    KernelArgs a = args(moment, shear_factor);
    a.loads = &writer;
    update_bonds(isa, a, b0, b1);
    return noted;
  }
  void update_all(KernelIsa isa, BendingMoment moment, double shear_factor) {
    std::vector<DeferredBondLoad> deferred;
    CHECK(update(isa, moment, shear_factor, 0, kBonds, deferred) == 1);  // bonds break
    REQUIRE(deferred.empty());  // one range owns every particle
  }
  void add_deferred(const std::vector<DeferredBondLoad>& deferred) {
    for (const DeferredBondLoad& d : deferred) {
      particle_force[d.particle] += d.force;
      particle_torque[d.particle] += d.torque;
    }
  }

  KernelArgs args(BendingMoment moment = BendingMoment::larger_end, double shear_factor = 1.0) {
    return KernelArgs{first.data(),
                      second.data(),
                      live.data(),
                      position.data(),
                      velocity.data(),
                      angular_velocity.data(),
                      state.data(),
                      kBonds,
                      force_a.data(),
                      torque_a.data(),
                      torque_b.data(),
                      nullptr,
                      broke.data(),
                      kMaterial,
                      1e-7,
                      0.05,
                      true,
                      true,
                      moment,
                      shear_factor};
  }
};

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

void require_identical(const KernelCase& x, const KernelCase& y) {
  CHECK(same_bits(x.state, y.state));
  CHECK(same_bits(x.force_a, y.force_a));
  CHECK(same_bits(x.torque_a, y.torque_a));
  CHECK(same_bits(x.torque_b, y.torque_b));
  CHECK(same_bits(x.broke, y.broke));
  CHECK(same_bits(x.particle_force, y.particle_force));
  CHECK(same_bits(x.particle_torque, y.particle_torque));
}

}  // namespace

namespace {

void check_kernel_identity(BendingMoment moment, double shear_factor) {
  KernelCase reference;
  const KernelCase initial = reference;
  reference.update_all(KernelIsa::baseline, moment, shear_factor);

  // The particles' sums are the serial loop's: each particle adds the kept loads of its intact,
  // unbroken bonds in bond order, −F at the β end (the same bits as the kernel's sums).
  {
    std::vector<Vec3> force = initial.particle_force, torque = initial.particle_torque;
    const auto vec = [](const std::vector<double>& v, std::size_t b) {
      return Vec3(v[3 * b], v[3 * b + 1], v[3 * b + 2]);
    };
    std::size_t added = 0;
    for (std::size_t b = 0; b < KernelCase::kBonds; ++b) {
      if (reference.live[b] == 0 || reference.broke[b] != 0) continue;
      ++added;
      force[reference.first[b]] += vec(reference.force_a, b);
      torque[reference.first[b]] += vec(reference.torque_a, b);
      force[reference.second[b]] += -1.0 * vec(reference.force_a, b);
      torque[reference.second[b]] += vec(reference.torque_b, b);
    }
    CHECK(added > 200);  // of 701 bonds: a tenth broken before, many breaking now
    CHECK(same_bits(force, reference.particle_force));
    CHECK(same_bits(torque, reference.particle_torque));
    CHECK(!same_bits(force, initial.particle_force));
  }

  // The case exercises what it should: some bonds break, broken bonds keep their state.
  std::size_t breaking = 0;
  for (std::size_t b = 0; b < KernelCase::kBonds; ++b) {
    breaking += reference.broke[b] != 0;
    if (reference.live[b] == 0) {
      CHECK(reference.broke[b] == 0);
      for (std::size_t c = 0; c < kColumns; ++c) {
        CHECK(reference.state[c * KernelCase::kBonds + b] ==
              initial.state[c * KernelCase::kBonds + b]);
      }
    }
  }
  CHECK(breaking > 10);
  CHECK(breaking + 100 < KernelCase::kBonds);  // and many that hold

  // The kernel's break flags are exactly the modes whose stress, computed by the scalar path
  // (beam_stresses on the stored loads, as stress_ratios and the break records compute it),
  // reaches the bond's limit: the output ratios and the break decision cannot disagree.
  const std::size_t n_b = KernelCase::kBonds;
  for (std::size_t b = 0; b < n_b; ++b) {
    if (reference.live[b] == 0) continue;
    double stored[kStoredLoads], f[12];
    for (std::size_t c = 0; c < kStoredLoads; ++c) stored[c] = reference.state[(kF + c) * n_b + b];
    expand_loads(stored, f);
    const BeamStresses st = beam_stresses(f, reference.state[kRb * n_b + b], moment, shear_factor);
    const unsigned expected = (st.sigma_t >= reference.state[kLimitT * n_b + b] ? 1u : 0u) |
                              (st.sigma_c >= reference.state[kLimitC * n_b + b] ? 2u : 0u) |
                              (st.tau >= reference.state[kLimitS * n_b + b] ? 4u : 0u);
    INFO("bond " << b);
    CHECK(reference.broke[b] == expected);
  }

  for (const KernelIsa isa : {KernelIsa::avx2, KernelIsa::avx512}) {
    if (!kernel_isa_supported(isa)) {
      WARN("instruction set " << static_cast<int>(isa) << " not available on this CPU");
      continue;
    }
    KernelCase other = initial;
    other.update_all(isa, moment, shear_factor);
    require_identical(reference, other);
  }
  // Ranges that cut vectors and blocks anywhere, their kept-aside loads added in range order
  // afterwards (BondLoadSums chains them in range order too), run here in reverse order: in place,
  // a range touches only the particles it owns, so the order the ranges run in does not matter.
  KernelCase split = initial;
  const KernelIsa best = best_kernel_isa();
  // The one-bond range holds a bond that does not break (so one range has no break to note).
  std::size_t holds = 260;
  while (reference.broke[holds] != 0) ++holds;
  REQUIRE(holds + 1 < 640);
  const std::vector<std::pair<std::size_t, std::size_t>> ranges = {
      {0, 3}, {3, holds}, {holds, holds + 1}, {holds + 1, 640}, {640, KernelCase::kBonds}};
  std::vector<std::vector<DeferredBondLoad>> deferred(ranges.size());
  std::size_t ranges_breaking = 0;
  for (std::size_t r = ranges.size(); r-- > 0;) {
    const std::uint8_t noted =
        split.update(best, moment, shear_factor, ranges[r].first, ranges[r].second, deferred[r]);
    // A range notes a break exactly when one of its bonds breaks (the break scan visits only
    // the ranges that note one).
    bool breaks = false;
    for (std::size_t b = ranges[r].first; b < ranges[r].second; ++b)
      breaks = breaks || reference.broke[b] != 0;
    INFO("range " << r);
    CHECK(noted == (breaks ? 1 : 0));
    ranges_breaking += breaks ? 1 : 0;
  }
  CHECK(ranges_breaking >= 2);
  CHECK(ranges_breaking < ranges.size());  // some range without a break, to be left unnoted
  CHECK(deferred[0].empty());
  CHECK(deferred[4].size() > 40);  // the random bonds straddle the ranges
  for (const auto& d : deferred) split.add_deferred(d);
  require_identical(reference, split);
}

}  // namespace

TEST_CASE("The bond kernel is bit-identical on every instruction set and for any split",
          "[bond][kernel]") {
  check_kernel_identity(BendingMoment::larger_end, 1.0);
  check_kernel_identity(BendingMoment::mean_of_ends, 4.0 / 3.0);
  check_kernel_identity(BendingMoment::mid_span, 1.0);
}

TEST_CASE("The stored energy from the loads alone equals 1/2 u^T K u", "[bond][energy]") {
  // A physical beam (E_b 1 GPa, nu_b 0.3, r_b 0.1 mm, L0 0.3 mm, f_s 10/9: Phi = 1.04) and
  // random deformations, including rigid-body parts that load nothing.
  const double e_b = 1e9, nu = 0.3, r_b = 1e-4, length = 3e-4;
  const double area = kPi * r_b * r_b, inertia = 0.25 * kPi * r_b * r_b * r_b * r_b;
  const double g_b = e_b / (2.0 * (1.0 + nu)), kb = e_b * inertia / length;
  const double phi = 12.0 * e_b * inertia * (10.0 / 9.0) / (g_b * area * length * length);
  const BeamStiffness k{e_b * area / length,
                        12.0 * kb / (length * length * (1.0 + phi)),
                        6.0 * kb / (length * (1.0 + phi)),
                        kb / (1.0 + nu),
                        kb * (4.0 + phi) / (1.0 + phi),
                        kb * (2.0 - phi) / (1.0 + phi)};
  Rng rng(17);
  for (int trial = 0; trial < 200; ++trial) {
    double u[12], ku[12], f[12];
    for (int c = 0; c < 12; ++c) u[c] = rng.uniform(-1e-6, 1e-6) * (c % 6 < 3 ? 1.0 : 1e3);
    stiffness_times(k, u, ku);
    double energy = 0.0;
    for (int c = 0; c < 12; ++c) {
      f[c] = -ku[c];
      energy += 0.5 * u[c] * ku[c];
    }
    REQUIRE(energy > 0.0);
    CHECK(strain_energy_of_loads(k, f) == Approx(energy).epsilon(1e-10));
  }
}
