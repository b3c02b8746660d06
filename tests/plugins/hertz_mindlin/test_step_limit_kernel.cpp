// SPDX-License-Identifier: MIT
// The vectorised contact step limit equals the scalar contact_step_limit bit for bit, on every
// instruction set, with and without mass shares, and for any split into ranges; the scalar limit
// itself is held to the analytic damped-oscillator bound in test_contact_timestep.cpp (T1c).
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <pelletdem/random.hpp>
#include <vector>

#include "step_limit_kernel.hpp"
#include "test_support.hpp"

using namespace pelletdem;
using namespace pelletdem::hertz_mindlin;

namespace {

/// Random contacts among particles of two materials (one material pair frictionless), a few with
/// no overlap (δ_n = 0) or a negative one, which have no limit (infinity).
struct LimitCase {
  static constexpr std::size_t kParticles = 120, kContacts = 613;
  std::vector<Index> first, second, material;
  std::vector<double> overlap, radius, mass, inertia, shares;
  std::vector<double> e_star{3.0e8, 1.1e9, 0.9e9, 4.0e9}, g_star{1.2e8, 4.0e8, 3.5e8, 1.5e9},
      beta{-0.30, -0.45, -0.40, -0.05}, mu_s{0.5, 0.3, 0.35, 0.0};

  LimitCase() {
    Rng rng(2718);
    for (std::size_t p = 0; p < kParticles; ++p) {
      radius.push_back(rng.uniform(0.1e-3, 0.4e-3));
      mass.push_back(1200.0 * 4.0 / 3.0 * kPi * std::pow(radius.back(), 3));
      inertia.push_back(0.4 * mass.back() * radius.back() * radius.back());
      material.push_back(static_cast<Index>(p % 4 < 2));
      shares.push_back(static_cast<double>(1 + p % 7));
    }
    for (std::size_t k = 0; k < kContacts; ++k) {
      const auto i = static_cast<Index>(k % kParticles);
      auto j = static_cast<Index>((k * 13 + 7) % kParticles);
      if (j == i) j = static_cast<Index>((i + 1) % kParticles);
      first.push_back(std::min(i, j));
      second.push_back(std::max(i, j));
      overlap.push_back(k % 41 == 0 ? 0.0 : k % 43 == 0 ? -1e-7 : rng.uniform(1e-8, 1e-5));
    }
  }

  std::vector<double> limits(KernelIsa isa, bool with_shares,
                             const std::vector<std::pair<std::size_t, std::size_t>>& ranges) {
    std::vector<double> out(kContacts, -1.0);
    const StepLimitKernelArgs args{first.data(),
                                   second.data(),
                                   overlap.data(),
                                   radius.data(),
                                   mass.data(),
                                   inertia.data(),
                                   with_shares ? shares.data() : nullptr,
                                   material.data(),
                                   2,
                                   e_star.data(),
                                   g_star.data(),
                                   beta.data(),
                                   mu_s.data(),
                                   out.data()};
    for (const auto& [k0, k1] : ranges) step_limit_range(isa, args, k0, k1);
    return out;
  }

  /// The scalar limit of contact k, formed as critical_timestep forms it.
  double scalar(std::size_t k, bool with_shares) const {
    const Index i = first[k], j = second[k];
    const std::size_t c = material[i] * 2 + material[j];
    const PairConstants pc{e_star[c], g_star[c], beta[c], mu_s[c], 0.0};
    const double delta = overlap[k];
    const double l_i = radius[i] - 0.5 * delta, l_j = radius[j] - 0.5 * delta;
    const double r_eff = radius[i] * radius[j] / (radius[i] + radius[j]);
    const double n_i = with_shares ? shares[i] : 1.0, n_j = with_shares ? shares[j] : 1.0;
    const double inv_m = n_i / mass[i] + n_j / mass[j];
    const double inv_m_t = inv_m + n_i * l_i * l_i / inertia[i] + n_j * l_j * l_j / inertia[j];
    return contact_step_limit(pc, r_eff * delta, inv_m, inv_m_t);
  }
};

}  // namespace

TEST_CASE("The contact step-limit kernel equals the scalar limit on every instruction set",
          "[contact][kernel][timestep]") {
  LimitCase x;
  const std::vector<std::pair<std::size_t, std::size_t>> whole{{0, LimitCase::kContacts}};
  for (const bool with_shares : {false, true}) {
    INFO("mass shares " << with_shares);
    std::vector<double> expect;
    std::size_t unbounded = 0, frictionless = 0;
    for (std::size_t k = 0; k < LimitCase::kContacts; ++k) {
      expect.push_back(x.scalar(k, with_shares));
      unbounded += std::isinf(expect.back());
      frictionless += x.material[x.first[k]] == 1 && x.material[x.second[k]] == 1;
    }
    CHECK(unbounded >= 20);  // δ_n ≤ 0: no limit
    CHECK(frictionless >= 20);
    const std::vector<double> baseline = x.limits(KernelIsa::baseline, with_shares, whole);
    CHECK(test::same_bits(baseline, expect));
    for (const KernelIsa isa : {KernelIsa::avx2, KernelIsa::avx512}) {
      if (!kernel_isa_supported(isa)) {
        WARN("instruction set " << static_cast<int>(isa) << " not available on this CPU");
        continue;
      }
      CHECK(test::same_bits(x.limits(isa, with_shares, whole), expect));
    }
    CHECK(test::same_bits(
        x.limits(best_kernel_isa(), with_shares, {{0, 3}, {3, 4}, {4, 300}, {300, 613}}), expect));
  }
  // Shares n lower the limits (more mass on each contact's stiffness). With the same n = 2 for
  // every particle, 1/m* and 1/m_t double and ξ_t is unchanged, so every limit is exactly the
  // unshared one / sqrt(2).
  const std::vector<double> plain = x.limits(best_kernel_isa(), false, whole);
  const std::vector<double> shared = x.limits(best_kernel_isa(), true, whole);
  std::size_t lower = 0;
  for (std::size_t k = 0; k < LimitCase::kContacts; ++k)
    lower += std::isfinite(plain[k]) && shared[k] < plain[k];
  CHECK(lower > 500);
  x.shares.assign(LimitCase::kParticles, 2.0);
  const std::vector<double> doubled = x.limits(best_kernel_isa(), true, whole);
  std::size_t finite = 0;
  for (std::size_t k = 0; k < LimitCase::kContacts; ++k) {
    if (!std::isfinite(plain[k])) {
      CHECK(std::isinf(doubled[k]));
      continue;
    }
    ++finite;
    CHECK(doubled[k] == Approx(plain[k] / std::sqrt(2.0)).epsilon(1e-14));
  }
  CHECK(finite > 500);
}
