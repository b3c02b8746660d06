// SPDX-License-Identifier: MIT
//
// Vectorised Timoshenko beam bond update (EBPM: Brown, Chen & Ooi 2014, Granular Matter
// 16:299–311; the target paper's Eqs. 7–19; pelletdem docs/theory.md §3.3–3.5). Per bond and step:
//   n = (x_β − x_α)/|x_β − x_α|,  e1m = (e1 + n)/|e1 + n|,  ψ = ½(ω_α + ω_β)·n Δt,
//   mid-step frame (e1m, e2m, e3m) = swing e1 → e1m, then twist ψ/2 about e1m;
//   new frame (n, e2n, e3n)        = swing e1 → n,   then twist ψ   about n;
//   Δu = [Δt v_α, Δt ω_α, Δt v_β, Δt ω_β] in the mid-step frame,  f ← f − K Δu,  u ← u + Δu,
//   total-form axial force N = (E_b A/L0)(L − L0) if chosen;
//   σ_t = N/A + M_b r_b/I,  σ_c = −N/A + M_b r_b/I,  τ = V/A + M_t r_b/J  (break flags);
//   loads on the particles = (f − β_R K Δu/Δt) in the new frame.
// The swing is Rodrigues with cos φ = a·b and sin φ k = a × b, without trigonometry;
// sin/cos of the twist come from Taylor polynomials after reduction by π/2.
//
// How it vectorises: state is one column per component (structure of arrays), the body
// has no branches (selects only), sqrt needs -fno-math-errno, and each instruction-set
// variant (AVX-512, AVX2, baseline SSE2; chosen at run time) runs the same IEEE operations in
// the same order (-ffp-contract=off), so all three give bit-identical results.
#include "beam_kernel.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include "beam_law.hpp"
#include "pelletdem/bond_model.hpp"
#include "pelletdem/kernel_v3.hpp"

namespace pelletdem::timoshenko_beam {
namespace {

using namespace pelletdem::kernel;

/// The smallest rotation taking unit `from` to unit `to`, applied to v ((1−c)/s² = 1/(1+c)).
[[gnu::always_inline]] inline V3 swing(V3 v, V3 from, V3 to) {
  const V3 a = cross(from, to);
  const double c = dot(from, to);
  return v * c + cross(a, v) + a * (dot(a, v) / (1.0 + c));
}

/// Rotation of v about the unit axis k by the angle with the given cosine and sine.
[[gnu::always_inline]] inline V3 rotate(V3 v, V3 k, double c, double s) {
  return v * c + cross(k, v) * s + k * (dot(k, v) * (1.0 - c));
}

/// Makes v unit length when |v|² = 1 − ε: one Newton step for 1/sqrt, error O(ε²).
[[gnu::always_inline]] inline V3 renormalize(V3 v) {
  return v * (1.5 - 0.5 * dot(v, v));
}

/// live ? a : b through a bit mask (all ones or zero), so the compiler keeps the store
/// unconditional and the loop free of branches.
[[gnu::always_inline]] inline double blend(std::uint64_t mask, double a, double b) {
  return std::bit_cast<double>((std::bit_cast<std::uint64_t>(a) & mask) |
                               (std::bit_cast<std::uint64_t>(b) & ~mask));
}

/// All ones for an intact bond (flag non-zero), zero for a broken one.
[[gnu::always_inline]] inline std::uint64_t live_mask_of(std::uint8_t intact) {
  return std::uint64_t{0} - std::uint64_t{intact != 0};
}

/// x rounded to the nearest integer (ties to even) for |x| < 2^51, without a libm call.
[[gnu::always_inline]] inline double round_near(double x) {
  constexpr double kShift = 6755399441055744.0;  // 1.5 · 2^52
  return (x + kShift) - kShift;
}

/// sin and cos of x: x = k π/2 + r (Cody–Waite), Taylor to r^15 / r^16 on |r| ≤ π/4
/// (truncation below 1e-16), quadrant by selects.
[[gnu::always_inline]] inline void sincos_poly(double x, double& sin_x, double& cos_x) {
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kPiOver2Hi = 1.5707963267948966;
  constexpr double kPiOver2Lo = 6.123233995736766e-17;
  const double k = round_near(x * kTwoOverPi);
  const double r = (x - k * kPiOver2Hi) - k * kPiOver2Lo;
  const double r2 = r * r;
  const double s =
      r * (1.0 + r2 * (-1.0 / 6 +
                       r2 * (1.0 / 120 + r2 * (-1.0 / 5040 +
                                               r2 * (1.0 / 362880 +
                                                     r2 * (-1.0 / 39916800 +
                                                           r2 * (1.0 / 6227020800 +
                                                                 r2 * (-1.0 / 1307674368000))))))));
  const double c =
      1.0 +
      r2 * (-0.5 +
            r2 * (1.0 / 24 +
                  r2 * (-1.0 / 720 +
                        r2 * (1.0 / 40320 +
                              r2 * (-1.0 / 3628800 + r2 * (1.0 / 479001600 +
                                                           r2 * (-1.0 / 87178291200 +
                                                                 r2 * (1.0 / 20922789888000))))))));
  const double m = k - 4.0 * round_near(0.25 * k);  // quadrant in {−2, −1, 0, 1, 2}
  sin_x = select_bits(m == 0.0, s, select_bits(m == 1.0, c, select_bits(m == -1.0, -c, -s)));
  cos_x = select_bits(m == 0.0, c, select_bits(m == 1.0, -s, select_bits(m == -1.0, s, -c)));
}

/// The whole update; inlined into one function per instruction set below.
template <BendingMoment kMoment>
[[gnu::always_inline]] inline void update_bonds_body(const KernelArgs& a, std::size_t begin,
                                                     std::size_t end) {
  const std::size_t n_b = a.bond_count;
  double* const __restrict st = a.state;
  const auto col = [&](std::size_t c) { return st + c * n_b; };
  double* const __restrict e1c = col(kE1);
  double* const __restrict e2c = col(kE2);
  double* const __restrict fc = col(kF);
  const double* const __restrict l0c = col(kL0);
  const double* const __restrict rbc = col(kRb);
  const double* const __restrict ltc = col(kLimitT);
  const double* const __restrict lcc = col(kLimitC);
  const double* const __restrict lsc = col(kLimitS);
  const Index* const __restrict first = a.first;
  const Index* const __restrict second = a.second;
  const std::uint8_t* const __restrict intact = a.intact;
  const double* const __restrict pos = a.position;
  const double* const __restrict vel = a.velocity;
  const double* const __restrict omg = a.angular_velocity;
  double* const __restrict kept_ffa = a.kept_force_on_first;
  double* const __restrict kept_tfa = a.kept_torque_on_first;
  double* const __restrict kept_tfb = a.kept_torque_on_second;
  const bool keep = kept_ffa != nullptr;
  double* const __restrict sum_force = a.loads->target().force->data();
  double* const __restrict sum_torque = a.loads->target().torque->data();
  const std::uint32_t* const __restrict lowest = a.loads->target().lowest_bond;
  const std::size_t range_begin = a.loads->range_begin();
  std::uint8_t* const __restrict broke = a.broke_now;
  const double dt = a.dt;
  const double damp = a.damping_per_dt;
  const bool total_form = a.axial_total_form;
  const bool breakage = a.breakage;
  const double shear_factor = a.shear_stress_factor;
  const BeamMaterial material = a.material;

  // Two passes over blocks that stay in L1: fewer live values per loop, so fewer register spills.
  constexpr std::size_t kBlock = 256;
  // Δu (12) and the bond length of each bond in the block; pass 2 overwrites rows 0–8 of a bond,
  // once read, with its loads at the centres (fa, ma, mb) for pass 3.
  alignas(64) double scratch[13][kBlock];
  // The flags in and out as 64-bit lanes: a byte in the main loops would set their vector length
  // by the byte (64 lanes) and stop GCC vectorising them.
  alignas(64) std::uint64_t live_block[kBlock], broke_block[kBlock];
  std::uint64_t any_broke = 0;
  for (std::size_t b0 = begin; b0 < end; b0 += kBlock) {
    const std::size_t b1 = std::min(b0 + kBlock, end);
    for (std::size_t b = b0; b < b1; ++b) live_block[b - b0] = live_mask_of(intact[b]);
      // Pass 1: the mid-step and new frames, and the increments in the mid-step frame.
#pragma GCC ivdep
    for (std::size_t b = b0; b < b1; ++b) {
      const std::uint64_t live = live_block[b - b0];
      const std::size_t i = first[b], j = second[b];
      const V3 e1{e1c[b], e1c[n_b + b], e1c[2 * n_b + b]};
      const V3 e2{e2c[b], e2c[n_b + b], e2c[2 * n_b + b]};
      const V3 chord = load3(pos, j) - load3(pos, i);
      const double length = std::sqrt(dot(chord, chord));
      const V3 n = chord * (1.0 / length);
      const V3 wa = load3(omg, i), wb = load3(omg, j);
      const V3 va = load3(vel, i), vb = load3(vel, j);

      // Swing e1 → n (the half swing to the bisector) and the twist ψ about the axis.
      const V3 bis = e1 + n;
      const V3 e1m = bis * (1.0 / std::sqrt(dot(bis, bis)));
      const double psi = 0.5 * dot(wa + wb, n) * dt;
      double sin_half, cos_half;
      sincos_poly(0.5 * psi, sin_half, cos_half);
      const double sin_full = 2.0 * sin_half * cos_half;
      const double cos_full = 1.0 - 2.0 * sin_half * sin_half;

      V3 e2m = rotate(swing(e2, e1, e1m), e1m, cos_half, sin_half);
      e2m = renormalize(e2m - e1m * dot(e2m, e1m));
      const V3 e3m = cross(e1m, e2m);
      V3 e2n = rotate(swing(e2, e1, n), n, cos_full, sin_full);
      e2n = renormalize(e2n - n * dot(e2n, n));

      // Increments in the mid-step frame.
      const V3 dva = va * dt, dwa = wa * dt, dvb = vb * dt, dwb = wb * dt;
      const double du[12] = {dot(e1m, dva), dot(e2m, dva), dot(e3m, dva), dot(e1m, dwa),
                             dot(e2m, dwa), dot(e3m, dwa), dot(e1m, dvb), dot(e2m, dvb),
                             dot(e3m, dvb), dot(e1m, dwb), dot(e2m, dwb), dot(e3m, dwb)};
      const std::size_t k = b - b0;
#pragma GCC unroll 12
      for (int c = 0; c < 12; ++c) scratch[c][k] = du[c];
      scratch[12][k] = length;

      // Broken bonds keep their frame (selects, so the loop has no branch).
      e1c[b] = blend(live, n.x, e1c[b]);
      e1c[n_b + b] = blend(live, n.y, e1c[n_b + b]);
      e1c[2 * n_b + b] = blend(live, n.z, e1c[2 * n_b + b]);
      e2c[b] = blend(live, e2n.x, e2c[b]);
      e2c[n_b + b] = blend(live, e2n.y, e2c[n_b + b]);
      e2c[2 * n_b + b] = blend(live, e2n.z, e2c[2 * n_b + b]);
    }

    // Pass 2: accumulated loads, stresses, break flags and the loads at the particle centres
    // (the force on the second particle is the negative of the first's: l[6..8] = −l[0..2]).
#pragma GCC ivdep
    for (std::size_t b = b0; b < b1; ++b) {
      const std::size_t k = b - b0;
      const std::uint64_t live = live_block[k];
      double du[12];
#pragma GCC unroll 12
      for (int c = 0; c < 12; ++c) du[c] = scratch[c][k];
      const double length = scratch[12][k];
      // The new frame, as pass 1 stored it (garbage for broken bonds, whose loads are not read).
      const V3 n{e1c[b], e1c[n_b + b], e1c[2 * n_b + b]};
      const V3 e2n{e2c[b], e2c[n_b + b], e2c[2 * n_b + b]};
      const V3 e3n = cross(n, e2n);

      // K·Δu in block form (docs/theory.md §3.2), the stiffnesses recomputed from r_b and L0.
      const double r_b = rbc[b];
      const BeamStiffness stiffness = beam_stiffness(material, r_b, l0c[b]);
      const double ka = stiffness.axial;
      double kdu[12];
      stiffness_times(stiffness, du, kdu);

      // The stored components, then the four that follow from them (beam_law.hpp, expand_loads).
      double f[12];
#pragma GCC unroll 8
      for (int c = 0; c < static_cast<int>(kStoredLoads); ++c) {
        const int full = stored_load_index(c);
        f[full] = fc[static_cast<std::size_t>(c) * n_b + b] - kdu[full];
      }
      f[0] = select_bits(total_form, ka * (length - l0c[b]), f[0]);
      derive_dependent_loads(f);

      // Stresses and break flags (docs/theory.md §3.5).
      const auto [sigma_t, sigma_c, tau] = beam_stresses<kMoment>(f, r_b, shear_factor);
      const double lim_t = ltc[b], lim_c = lcc[b], lim_s = lsc[b];
      const std::uint64_t modes = (std::uint64_t{sigma_t >= lim_t} * kTension) |
                                  (std::uint64_t{sigma_c >= lim_c} * kCompression) |
                                  (std::uint64_t{tau >= lim_s} * kShear);
      broke_block[k] = modes & live & (breakage ? std::uint64_t{7} : std::uint64_t{0});

      // Broken bonds keep their state.
#pragma GCC unroll 8
      for (int c = 0; c < static_cast<int>(kStoredLoads); ++c) {
        double& stored = fc[static_cast<std::size_t>(c) * n_b + b];
        stored = blend(live, f[stored_load_index(c)], stored);
      }

      // Loads at the particle centres, in the new frame (used only for intact bonds).
      double l[12];
#pragma GCC unroll 12
      for (int c = 0; c < 12; ++c) l[c] = f[c] - damp * kdu[c];
      const V3 load[3] = {n * l[0] + e2n * l[1] + e3n * l[2], n * l[3] + e2n * l[4] + e3n * l[5],
                          n * l[9] + e2n * l[10] + e3n * l[11]};
#pragma GCC unroll 3
      for (int v = 0; v < 3; ++v) {
        scratch[3 * v][k] = load[v].x;
        scratch[3 * v + 1][k] = load[v].y;
        scratch[3 * v + 2][k] = load[v].z;
      }
    }

    for (std::size_t b = b0; b < b1; ++b) {
      broke[b] = static_cast<std::uint8_t>(broke_block[b - b0]);
      any_broke |= broke_block[b - b0];
    }
    if (keep) {
      for (std::size_t b = b0; b < b1; ++b) {
        for (int c = 0; c < 3; ++c) {
          kept_ffa[3 * b + c] = scratch[c][b - b0];
          kept_tfa[3 * b + c] = scratch[3 + c][b - b0];
          kept_tfb[3 * b + c] = scratch[6 + c][b - b0];
        }
      }
    }
    // Pass 3, scalar: the loads of the bonds that hold into the particles' sums in bond order
    // (two bonds of one vector may share a particle), as BondLoadWriter::add does, with plain
    // double stores through restrict pointers so that nothing is reloaded between bonds.
    for (std::size_t b = b0; b < b1; ++b) {
      const std::size_t k = b - b0;
      if (live_block[k] == 0 || broke_block[k] != 0) continue;
      const std::size_t i = first[b], j = second[b];
      if (lowest[i] >= range_begin) [[likely]] {
        for (int c = 0; c < 3; ++c) {
          sum_force[3 * i + c] += scratch[c][k];
          sum_torque[3 * i + c] += scratch[3 + c][k];
        }
      } else {
        a.loads->defer(first[b], Vec3(scratch[0][k], scratch[1][k], scratch[2][k]),
                       Vec3(scratch[3][k], scratch[4][k], scratch[5][k]));
      }
      if (lowest[j] >= range_begin) [[likely]] {
        for (int c = 0; c < 3; ++c) {
          sum_force[3 * j + c] -= scratch[c][k];  // + (−F): the same bits
          sum_torque[3 * j + c] += scratch[6 + c][k];
        }
      } else {
        a.loads->defer(second[b], -Vec3(scratch[0][k], scratch[1][k], scratch[2][k]),
                       Vec3(scratch[6][k], scratch[7][k], scratch[8][k]));
      }
    }
  }
  // The serial break scan (TimoshenkoBeam::evaluate) visits only the ranges that note one.
  if (any_broke != 0) a.loads->note_break();
}

/// One inlined copy of the body per bending-moment definition.
[[gnu::always_inline]] inline void dispatch_moment(const KernelArgs& a, std::size_t begin,
                                                   std::size_t end) {
  switch (a.moment) {
    case BendingMoment::mean_of_ends:
      update_bonds_body<BendingMoment::mean_of_ends>(a, begin, end);
      return;
    case BendingMoment::mid_span:
      update_bonds_body<BendingMoment::mid_span>(a, begin, end);
      return;
    case BendingMoment::larger_end:
      update_bonds_body<BendingMoment::larger_end>(a, begin, end);
      return;
  }
}

}  // namespace

void update_bonds(KernelIsa isa, const KernelArgs& a, std::size_t begin, std::size_t end) {
  KernelVariants<KernelArgs, dispatch_moment>::run(isa, a, begin, end);
}

}  // namespace pelletdem::timoshenko_beam
