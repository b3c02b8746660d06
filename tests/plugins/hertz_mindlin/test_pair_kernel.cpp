// SPDX-License-Identifier: MIT
// The vectorised Hertz–Mindlin pair kernel equals the scalar law of contact_law.hpp bit for bit,
// on every instruction set it is compiled for and for any split of the contacts into ranges:
// the property that keeps results independent of the CPU and of the thread count.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <pelletdem/random.hpp>
#include <vector>

#include "contact_law.hpp"
#include "pair_kernel.hpp"
#include "test_support.hpp"

using namespace pelletdem;
using namespace pelletdem::hertz_mindlin;

namespace {

/// Random overlapping pairs among random particles of two materials, with springs that are
/// zero, along the normal (no tangent part left), small (sticking) or large (sliding); a few
/// contacts pull apart fast enough for an attractive normal force; one material pair has no
/// friction, and the last contacts are between two resting particles of that pair (no spring,
/// no tangential velocity, no friction: a zero tangential force to scale).
struct PairCase {
  static constexpr std::size_t kParticles = 150, kContacts = 777, kResting = 5;
  std::vector<Index> first, second, material;
  std::vector<double> normal, overlap, spring, velocity, angular_velocity, radius, mass;
  std::vector<double> e_star, g_star, beta, mu_s, mu_r;
  std::vector<double> force, torque_i, torque_j, f_n, cdt_i, cdt_j;

  PairCase() {
    Rng rng(4242);
    const auto u = [&](double lo, double hi) { return rng.uniform(lo, hi); };
    for (std::size_t p = 0; p < kParticles; ++p) {
      radius.push_back(u(0.1e-3, 0.4e-3));
      mass.push_back(1200.0 * 4.0 / 3.0 * kPi * std::pow(radius.back(), 3));
      material.push_back(static_cast<Index>(p % 4 < 2));  // all four ordered material pairs occur
      for (int a = 0; a < 3; ++a) {
        velocity.push_back(u(-0.5, 0.5));
        angular_velocity.push_back(u(-3e3, 3e3));
      }
    }
    // Material pairs (0,0), (0,1), (1,0), (1,1); (1,1) frictionless in sliding and rolling.
    // (0,1) and (1,0) differ, so a transposed index would show.
    e_star = {3.0e8, 1.1e9, 0.9e9, 4.0e9};
    g_star = {1.2e8, 4.0e8, 3.5e8, 1.5e9};
    beta = {-0.30, -0.45, -0.40, -0.05};
    mu_s = {0.5, 0.3, 0.35, 0.0};
    mu_r = {0.05, 0.01, 0.02, 0.0};
    for (std::size_t k = 0; k < kContacts; ++k) {
      const auto i = static_cast<Index>(k % kParticles);
      const auto j = static_cast<Index>((k * 11 + 5) % kParticles == i ? (i + 1) % kParticles
                                                                       : (k * 11 + 5) % kParticles);
      first.push_back(std::min(i, j));
      second.push_back(std::max(i, j));
      const std::size_t kind = k % 5;
      // Kind 1: a spring exactly along an axis normal, so nothing of it lies in the tangent plane.
      double n[3] = {u(-1.0, 1.0), u(-1.0, 1.0), u(-1.0, 1.0)};
      if (kind == 1) n[0] = n[1] = 0.0;
      const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      for (double& c : n) normal.push_back(c / len);
      overlap.push_back(u(1e-8, 1e-5));
      for (int a = 0; a < 3; ++a) {
        const double nc = normal[3 * k + static_cast<std::size_t>(a)];
        spring.push_back(kind == 0   ? 0.0               // new contact
                         : kind == 1 ? 2e-6 * nc         // along the normal
                         : kind == 2 ? u(-1e-8, 1e-8)    // sticking
                                     : u(-1e-5, 1e-5));  // sliding
      }
      if (k % 17 == 0) {  // fast separation: F_n < 0 before the clip
        for (int a = 0; a < 3; ++a) velocity[3 * i + a] = -50.0 * normal[3 * k + a];
      }
    }
    // Particles 145 and 148 (both material 1) at rest; the last kResting contacts join them.
    for (const std::size_t p : {145, 148}) {
      for (std::size_t a = 0; a < 3; ++a) velocity[3 * p + a] = angular_velocity[3 * p + a] = 0.0;
    }
    for (std::size_t k = kContacts - kResting; k < kContacts; ++k) {
      first[k] = 145;
      second[k] = 148;
      for (std::size_t a = 0; a < 3; ++a) spring[3 * k + a] = 0.0;
    }
  }

  PairKernelArgs args(bool clip) {
    for (auto* v : {&force, &torque_i, &torque_j}) v->assign(3 * kContacts, 0.0);
    for (auto* v : {&f_n, &cdt_i, &cdt_j}) v->assign(kContacts, 0.0);
    return PairKernelArgs{first.data(),
                          second.data(),
                          normal.data(),
                          overlap.data(),
                          spring.data(),
                          velocity.data(),
                          angular_velocity.data(),
                          radius.data(),
                          mass.data(),
                          material.data(),
                          2,
                          e_star.data(),
                          g_star.data(),
                          beta.data(),
                          mu_s.data(),
                          mu_r.data(),
                          1e-7,
                          clip,
                          force.data(),
                          torque_i.data(),
                          torque_j.data(),
                          f_n.data(),
                          cdt_i.data(),
                          cdt_j.data()};
  }
};

template <class T>
bool same_bits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}
bool same_bits(const Vec3& a, const Vec3& b) {
  return same_bits(a.x(), b.x()) && same_bits(a.y(), b.y()) && same_bits(a.z(), b.z());
}
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

/// Every output of `x` (after the kernel) against the scalar law run on `initial`.
std::size_t check_against_scalar_law(const PairCase& initial, const PairCase& x, bool clip) {
  std::size_t sliding = 0, attractive = 0, mismatches = 0, along_normal = 0;
  for (std::size_t k = 0; k < PairCase::kContacts; ++k) {
    const Index i = initial.first[k], j = initial.second[k];
    const std::size_t c = initial.material[i] * 2 + initial.material[j];
    const PairConstants pc{initial.e_star[c], initial.g_star[c], initial.beta[c], initial.mu_s[c],
                           initial.mu_r[c]};
    const Vec3 n = test::vec3_at(initial.normal, k);
    const double delta = initial.overlap[k];
    const double r_i = initial.radius[i], r_j = initial.radius[j];
    const double lever_i = r_i - 0.5 * delta, lever_j = r_j - 0.5 * delta;
    const Vec3 v_c = (test::vec3_at(initial.velocity, i) +
                      test::vec3_at(initial.angular_velocity, i).cross(lever_i * n)) -
                     (test::vec3_at(initial.velocity, j) +
                      test::vec3_at(initial.angular_velocity, j).cross(-lever_j * n));
    const Kinematics kin{n, delta, r_i * r_j / (r_i + r_j),
                         initial.mass[i] * initial.mass[j] / (initial.mass[i] + initial.mass[j]),
                         v_c};
    Vec3 spring = test::vec3_at(initial.spring, k);
    const Loads loads = normal_and_tangential(kin, pc, clip, 1e-7, spring);
    const Vec3 f_t = loads.force_on_first + loads.f_n * n;
    const bool same = same_bits(spring, test::vec3_at(x.spring, k)) &&
                      same_bits(loads.force_on_first, test::vec3_at(x.force, k)) &&
                      same_bits(Vec3((lever_i * n).cross(f_t)), test::vec3_at(x.torque_i, k)) &&
                      same_bits(Vec3((lever_j * n).cross(f_t)), test::vec3_at(x.torque_j, k)) &&
                      same_bits(loads.f_n, x.f_n[k]) &&
                      same_bits(cdt_magnitude(pc.mu_r, loads.f_n, lever_i), x.cdt_i[k]) &&
                      same_bits(cdt_magnitude(pc.mu_r, loads.f_n, lever_j), x.cdt_j[k]);
    mismatches += !same;
    attractive += x.f_n[k] < 0.0;  // the kernel's
    const double cap = pc.mu_s * std::max(loads.f_n, 0.0);
    const double s_t = 8.0 * pc.g_star * std::sqrt(kin.r_eff * delta);
    sliding += cap > 0.0 && std::abs(s_t * spring.norm() - cap) <= 1e-9 * cap;
    const Vec3 old = test::vec3_at(initial.spring, k);
    along_normal += old.squaredNorm() > 0.0 && (old - old.dot(n) * n).squaredNorm() == 0.0;
  }
  CHECK(along_normal > 0);
  // The resting frictionless contacts: no tangential load, the zero spring stays zero.
  for (std::size_t k = PairCase::kContacts - PairCase::kResting; k < PairCase::kContacts; ++k) {
    CHECK(test::vec3_at(x.spring, k).squaredNorm() == 0.0);
    CHECK((test::vec3_at(x.force, k) + x.f_n[k] * test::vec3_at(x.normal, k)).norm() <=
          1e-15 * std::abs(x.f_n[k]));
  }
  std::size_t pair_kinds[4] = {0, 0, 0, 0};
  for (std::size_t k = 0; k < PairCase::kContacts; ++k)
    ++pair_kinds[x.material[x.first[k]] * 2 + x.material[x.second[k]]];
  for (const std::size_t count : pair_kinds) CHECK(count > 20);  // every material pair
  CHECK(mismatches == 0);
  // The case reaches the branches it should: sliding contacts, and attraction without the clip.
  CHECK(sliding > 50);
  if (!clip) CHECK(attractive > 5);
  if (clip) CHECK(attractive == 0);
  return mismatches;
}

void check_pair_kernel(bool clip) {
  const PairCase initial;
  PairCase reference = initial;
  evaluate_pair_range(KernelIsa::baseline, reference.args(clip), 0, PairCase::kContacts);
  check_against_scalar_law(initial, reference, clip);

  for (const KernelIsa isa : {KernelIsa::avx2, KernelIsa::avx512}) {
    if (!kernel_isa_supported(isa)) {
      WARN("instruction set " << static_cast<int>(isa) << " not available on this CPU");
      continue;
    }
    PairCase other = initial;
    evaluate_pair_range(isa, other.args(clip), 0, PairCase::kContacts);
    for (const auto& [a, b] : {std::pair{&reference.spring, &other.spring},
                               {&reference.force, &other.force},
                               {&reference.torque_i, &other.torque_i},
                               {&reference.torque_j, &other.torque_j},
                               {&reference.f_n, &other.f_n},
                               {&reference.cdt_i, &other.cdt_i},
                               {&reference.cdt_j, &other.cdt_j}}) {
      CHECK(same_bits(*a, *b));
    }
  }
  // Ranges that cut vectors anywhere give the same as one call.
  PairCase split = initial;
  const PairKernelArgs args = split.args(clip);
  for (const auto& [k0, k1] :
       {std::pair<std::size_t, std::size_t>{0, 5}, {5, 6}, {6, 389}, {389, PairCase::kContacts}}) {
    evaluate_pair_range(best_kernel_isa(), args, k0, k1);
  }
  CHECK(same_bits(split.spring, reference.spring));
  CHECK(same_bits(split.force, reference.force));
  CHECK(same_bits(split.torque_i, reference.torque_i));
  CHECK(same_bits(split.torque_j, reference.torque_j));
  CHECK(same_bits(split.f_n, reference.f_n));
  CHECK(same_bits(split.cdt_i, reference.cdt_i));
  CHECK(same_bits(split.cdt_j, reference.cdt_j));
}

}  // namespace

TEST_CASE("The Hertz-Mindlin pair kernel equals the scalar law on every instruction set",
          "[contact][kernel]") {
  check_pair_kernel(false);
  check_pair_kernel(true);
}

TEST_CASE("The one-material pair kernel equals the general one on every instruction set",
          "[contact][kernel]") {
  // All particles of one material: every contact is of the pair (m,m), row-major entry 3m.
  // Material 0 has friction (sticking and sliding springs), material 1 none.
  for (const Index m : {Index{0}, Index{1}}) {
    INFO("material " << m);
    PairCase initial;
    for (Index& mat : initial.material) mat = m;
    PairCase general = initial;
    evaluate_pair_range(KernelIsa::baseline, general.args(false), 0, PairCase::kContacts);
    for (const KernelIsa isa : {KernelIsa::baseline, KernelIsa::avx2, KernelIsa::avx512}) {
      if (!kernel_isa_supported(isa)) continue;
      INFO("instruction set " << static_cast<int>(isa));
      PairCase uniform = initial;
      PairKernelArgs args = uniform.args(false);
      args.uniform = true;
      args.uniform_pair = 3 * m;
      evaluate_pair_range(isa, args, 0, 400);
      evaluate_pair_range(isa, args, 400, PairCase::kContacts);
      CHECK(same_bits(uniform.spring, general.spring));
      CHECK(same_bits(uniform.force, general.force));
      CHECK(same_bits(uniform.torque_i, general.torque_i));
      CHECK(same_bits(uniform.torque_j, general.torque_j));
      CHECK(same_bits(uniform.f_n, general.f_n));
      CHECK(same_bits(uniform.cdt_i, general.cdt_i));
      CHECK(same_bits(uniform.cdt_j, general.cdt_j));
    }
    // The pair index is used: the constants of the other material's pair give other forces.
    PairCase other = initial;
    PairKernelArgs args = other.args(false);
    args.uniform = true;
    args.uniform_pair = 3 * (1 - m);
    evaluate_pair_range(best_kernel_isa(), args, 0, PairCase::kContacts);
    CHECK_FALSE(same_bits(other.force, general.force));
    if (m == 0) CHECK_FALSE(same_bits(other.spring, general.spring));  // the tangential part
  }
}

TEST_CASE("The CDT torque kernel equals the scalar rolling law on every instruction set",
          "[contact][kernel]") {
  // Particles at rest (|ω| = 0), barely turning (below the 1e-12 rad/s cut) and turning; some
  // contact sides without load (magnitude 0) and limit scales below one.
  constexpr std::size_t kParticles = 90, kContacts = 555;
  Rng rng(99);
  std::vector<double> omega, spin, scale;
  for (std::size_t i = 0; i < kParticles; ++i) {
    const double size = i % 9 == 0 ? 0.0 : i % 9 == 1 ? 1e-14 : 1e3;
    for (int a = 0; a < 3; ++a) omega.push_back(size * rng.uniform(-1.0, 1.0));
    spin.push_back(test::vec3_at(omega, i).norm());
    scale.push_back(i % 4 == 0 ? rng.uniform(0.1, 1.0) : 1.0);
  }
  std::vector<Index> first, second;
  std::vector<double> m_i, m_j, t_i, t_j;
  for (std::size_t k = 0; k < kContacts; ++k) {
    first.push_back(static_cast<Index>(k % kParticles));
    second.push_back(static_cast<Index>((k * 7 + 1) % kParticles));
    m_i.push_back(k % 6 == 0 ? 0.0 : rng.uniform(0.0, 1e-5));
    m_j.push_back(k % 7 == 0 ? 0.0 : rng.uniform(0.0, 1e-5));
    for (int a = 0; a < 3; ++a) {
      t_i.push_back(k % 5 == 0 ? -0.0 : rng.uniform(-1e-5, 1e-5));  // −0 + 0 is +0
      t_j.push_back(rng.uniform(-1e-5, 1e-5));
    }
  }
  const auto scalar_side = [&](const Vec3& t, Index i, double m) -> Vec3 {
    const Vec3 w = test::vec3_at(omega, i);
    return t + cdt_torque(w, w.norm(), m, scale[i]);
  };
  std::vector<double> expect_i(t_i), expect_j(t_j);
  std::size_t turning = 0;
  for (std::size_t k = 0; k < kContacts; ++k) {
    const Vec3 a = scalar_side(test::vec3_at(t_i, k), first[k], m_i[k]);
    const Vec3 b = scalar_side(test::vec3_at(t_j, k), second[k], m_j[k]);
    turning += !same_bits(a, test::vec3_at(t_i, k));
    for (int c = 0; c < 3; ++c) {
      expect_i[3 * k + static_cast<std::size_t>(c)] = a[c];
      expect_j[3 * k + static_cast<std::size_t>(c)] = b[c];
    }
  }
  CHECK(turning > 300);
  CHECK(turning < kContacts - 100);
  for (const KernelIsa isa : {KernelIsa::baseline, KernelIsa::avx2, KernelIsa::avx512}) {
    if (!kernel_isa_supported(isa)) continue;
    std::vector<double> out_i(t_i), out_j(t_j);
    const CdtKernelArgs args{first.data(), second.data(), omega.data(), spin.data(), scale.data(),
                             m_i.data(),   m_j.data(),    out_i.data(), out_j.data()};
    add_cdt_range(isa, args, 0, 300);
    add_cdt_range(isa, args, 300, kContacts);
    CHECK(same_bits(out_i, expect_i));
    CHECK(same_bits(out_j, expect_j));
  }
}
