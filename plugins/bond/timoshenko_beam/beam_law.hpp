// SPDX-License-Identifier: MIT
#pragma once
/// The two formulas of the Timoshenko beam bond that both the vectorised kernel and the scalar
/// paths (stiffness matrix, stored energy, break records) use, written once, branch-free.
///   K·u in block form (docs/theory.md §3.2, paper Eqs. 8–16), DOF order [d_α θ_α d_β θ_β] local;
///   σ_t = N/A + M_b r_b/I,  σ_c = −N/A + M_b r_b/I,  τ = V/A + M_t r_b/J  (docs/theory.md §3.5),
///   with N = f[0], V = |f[1..2]|, M_t = |f[3]|, A = π r_b², I = π r_b⁴/4, J = 2I.
/// The bending moment M_b of the failure check is one of (A11, docs/theory.md §3.5):
///   larger_end   max(|M_α|, |M_β|)          (default: the most loaded section)
///   mean_of_ends (|M_α| + |M_β|)/2
///   mid_span     |M_β − M_α|/2              (the moment at mid-span, which is the
///                                             relative-rotation part E_b I (θ_β − θ_α)/L0)
/// with M_α = f[4..5], M_β = f[10..11]; the shear term is c_V V/A with c_V = 1 (section mean)
/// or 4/3 (the peak of a solid circular section at its neutral axis).
#include <bit>
#include <cmath>
#include <cstdint>
#include <pelletdem/select_bits.hpp>
#include <pelletdem/types.hpp>

namespace pelletdem::timoshenko_beam {

/// The six distinct entries of the local stiffness matrix.
struct BeamStiffness {
  double axial;      ///< E_b A / L0
  double shear;      ///< 12 k / (L0² (1+Φ))
  double coupling;   ///< 6 k / (L0 (1+Φ))
  double torsion;    ///< G_b J / L0 = k/(1+ν_b)
  double bend_near;  ///< k (4+Φ)/(1+Φ)
  double bend_far;   ///< k (2−Φ)/(1+Φ)
};

/// The accumulated loads f = [F_α M_α F_β M_β] (local, 12) have 8 independent components: every
/// increment K·Δu has F_β = −F_α and M_β,x = −M_α,x (K's rows 7–10 are the negatives of rows 1–4),
/// so from a zero start F_β = −F_α and M_β,x = −M_α,x hold exactly (IEEE negation and
/// subtraction are symmetric). The state stores [F_α M_α M_β,y M_β,z]; expand_loads and
/// stored_loads convert.
inline constexpr std::size_t kStoredLoads = 8;

/// Sets the four dependent components f[6..9] from f[0..3].
[[gnu::always_inline]] inline void derive_dependent_loads(double* f) {
  f[6] = -f[0];
  f[7] = -f[1];
  f[8] = -f[2];
  f[9] = -f[3];
}

[[gnu::always_inline]] inline void expand_loads(const double* stored, double* f) {
  for (int c = 0; c < 6; ++c) f[c] = stored[c];
  f[10] = stored[6];
  f[11] = stored[7];
  derive_dependent_loads(f);
}

/// The stored component c (0–7) of the full load index: 0–5, then 10 and 11.
constexpr int stored_load_index(int c) {
  return c < 6 ? c : c + 4;
}

/// The bond material of the stiffnesses.
struct BeamMaterial {
  double youngs_modulus;     ///< E_b, Pa
  double poisson_ratio;      ///< ν_b
  double shear_form_factor;  ///< f_s (10/9 solid circle, or Cowper's 1/κ)
};

/// The stiffnesses of a bond of radius r_b and length L0 (docs/theory.md §3.2, paper Eqs. 8–16):
///   A = π r_b², I = π r_b⁴/4, G_b = E_b/(2(1+ν_b)), Φ = 12 E_b I f_s/(G_b A L0²), k = E_b I/L0,
///   k_axial = E_b A/L0, k_shear = 12k/(L0²(1+Φ)), k_coupling = 6k/(L0(1+Φ)),
///   k_torsion = G_b J/L0 = k/(1+ν_b), k_near = k(4+Φ)/(1+Φ), k_far = k(2−Φ)/(1+Φ).
/// Since E_b/G_b = 2(1+ν_b) and I/A = r_b²/4, Φ = 6(1+ν_b) f_s r_b²/L0²: with 1/L0 and 1/(1+Φ)
/// formed once, a bond costs two divisions (the material's constants are loop-invariant). The
/// kernel recomputes the stiffnesses every step with these same operations, so the scalar paths
/// (energy, break records, stability bound) and the kernel agree bit for bit.
[[gnu::always_inline]] inline BeamStiffness beam_stiffness(const BeamMaterial& m, double r_b,
                                                           double length) {
  const double e = m.youngs_modulus;
  const double r2 = r_b * r_b;
  const double area = kPi * r2;
  const double inertia = 0.25 * area * r2;
  const double inv_l = 1.0 / length;
  const double phi = 6.0 * (1.0 + m.poisson_ratio) * m.shear_form_factor * r2 * (inv_l * inv_l);
  const double k = e * inertia * inv_l;
  const double inv_c = 1.0 / (1.0 + phi);
  const double k_over_c = k * inv_c;
  return BeamStiffness{e * area * inv_l,       12.0 * k_over_c * (inv_l * inv_l),
                       6.0 * k_over_c * inv_l, k * (1.0 / (1.0 + m.poisson_ratio)),
                       k_over_c * (4.0 + phi), k_over_c * (2.0 - phi)};
}

/// out = K·u without forming K.
[[gnu::always_inline]] inline void stiffness_times(const BeamStiffness& k, const double* u,
                                                   double* out) {
  const double ddx = u[0] - u[6], ddy = u[1] - u[7], ddz = u[2] - u[8];
  const double tsy = u[4] + u[10], tsz = u[5] + u[11];
  out[0] = k.axial * ddx;
  out[1] = k.shear * ddy + k.coupling * tsz;
  out[2] = k.shear * ddz - k.coupling * tsy;
  out[6] = -out[0];
  out[7] = -out[1];
  out[8] = -out[2];
  const double k2y = -k.coupling * ddz, k2z = k.coupling * ddy;
  out[3] = k.torsion * u[3] - k.torsion * u[9];
  out[4] = k2y + k.bend_near * u[4] + k.bend_far * u[10];
  out[5] = k2z + k.bend_near * u[5] + k.bend_far * u[11];
  out[9] = -k.torsion * u[3] + k.torsion * u[9];
  out[10] = k2y + k.bend_far * u[4] + k.bend_near * u[10];
  out[11] = k2z + k.bend_far * u[5] + k.bend_near * u[11];
}

/// The strain energy ½ uᵀK u of a bond whose accumulated loads on the particles are f = −K·u,
/// from f alone (the deformation is not stored): K is singular only in the six rigid-body modes,
/// so u may be taken with end α held (d_α = θ_α = 0), and the energy is ½ f_βᵀ K_β⁻¹ f_β with
/// K_β the 6×6 block of end β, which splits into axial, torsion and the two bending planes:
///   ½ [ F_x²/k_a + M_x²/k_t + (k_n F_y² + 2 k_c F_y M_z + k_s M_z²)/det
///       + (k_n F_z² − 2 k_c F_z M_y + k_s M_y²)/det ],   det = k_s k_n − k_c² = 12k²/(L0²(1+Φ))
/// with F = f[6..8], M = f[9..11] (docs/theory.md §3.3).
inline double strain_energy_of_loads(const BeamStiffness& k, const double* f) {
  const double det = k.shear * k.bend_near - k.coupling * k.coupling;
  const double fy = f[7], fz = f[8], mx = f[9], my = f[10], mz = f[11];
  return 0.5 * (f[6] * f[6] / k.axial + mx * mx / k.torsion +
                (k.bend_near * (fy * fy + fz * fz) + 2.0 * k.coupling * (fy * mz - fz * my) +
                 k.shear * (my * my + mz * mz)) /
                    det);
}

/// Which bending moment enters the failure stress.
enum class BendingMoment : std::uint8_t { larger_end, mean_of_ends, mid_span };

struct BeamStresses {
  double sigma_t;  ///< largest tensile normal stress, Pa
  double sigma_c;  ///< largest compressive normal stress (magnitude), Pa
  double tau;      ///< largest shear stress, Pa
};

/// The bending moment magnitude of the failure check (the template keeps the bond loop
/// free of a per-bond switch).
template <BendingMoment kMoment>
[[gnu::always_inline]] inline double failure_moment(const double* f) {
  if constexpr (kMoment == BendingMoment::larger_end) {
    const double bend_a = f[4] * f[4] + f[5] * f[5], bend_b = f[10] * f[10] + f[11] * f[11];
    return std::sqrt(select_bits(bend_a > bend_b, bend_a, bend_b));
  } else if constexpr (kMoment == BendingMoment::mean_of_ends) {
    return 0.5 * (std::sqrt(f[4] * f[4] + f[5] * f[5]) + std::sqrt(f[10] * f[10] + f[11] * f[11]));
  } else {
    const double dy = f[10] - f[4], dz = f[11] - f[5];
    return 0.5 * std::sqrt(dy * dy + dz * dz);
  }
}

/// Stresses of the loads f (local, on the particles) in a bond of radius r_b; shear_factor is
/// c_V (1 or 4/3).
template <BendingMoment kMoment>
[[gnu::always_inline]] inline BeamStresses beam_stresses(const double* f, double r_b,
                                                         double shear_factor) {
  // 1/I formed once: 1/A = r_b²/(4I), r_b/I and r_b/J = r_b/(2I) follow by multiplication.
  const double r2 = r_b * r_b;
  const double inv_inertia = 1.0 / (0.25 * kPi * r2 * r2);
  const double inv_area = 0.25 * r2 * inv_inertia;
  const double r_over_i = r_b * inv_inertia;
  const double shear = std::sqrt(f[1] * f[1] + f[2] * f[2]);
  const double twist = std::fabs(f[3]);
  const double bending_stress = failure_moment<kMoment>(f) * r_over_i;
  const double axial_stress = f[0] * inv_area;
  return BeamStresses{axial_stress + bending_stress, bending_stress - axial_stress,
                      shear * inv_area * shear_factor + twist * (0.5 * r_over_i)};
}

/// The same, with the moment definition chosen at run time (the scalar paths).
inline BeamStresses beam_stresses(const double* f, double r_b, BendingMoment moment,
                                  double shear_factor) {
  switch (moment) {
    case BendingMoment::mean_of_ends:
      return beam_stresses<BendingMoment::mean_of_ends>(f, r_b, shear_factor);
    case BendingMoment::mid_span:
      return beam_stresses<BendingMoment::mid_span>(f, r_b, shear_factor);
    case BendingMoment::larger_end:
      break;
  }
  return beam_stresses<BendingMoment::larger_end>(f, r_b, shear_factor);
}

}  // namespace pelletdem::timoshenko_beam
