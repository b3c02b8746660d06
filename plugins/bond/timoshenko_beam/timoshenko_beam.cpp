// SPDX-License-Identifier: MIT
//
// Timoshenko–Ehrenfest beam bond: the Edinburgh Bonded Particle Model (EBPM).
//   Brown, N.J., Chen, J.-F., Ooi, J.Y. (2014), "A bond model for DEM simulation of
//   cementitious materials and deformable structures", Granular Matter 16:299–311.
//   Breakage of biomass pellets (the target paper), Eqs. 7–19; pelletdem spec §3.
//
// Geometry (fixed at creation):  r_b = λ_b·min(r_α, r_β),  L0 = |x_β − x_α|,
//   A = π r_b²,  I = π r_b⁴/4,  J = 2I,  G_b = E_b/(2(1+ν_b)),  k = E_b I/L0,
//   Φ = 12 E_b I f_s/(G_b A L0²)   (f_s = 10/9 solid circle, or Cowper 1/κ).
//
// Local stiffness, DOF [d_x d_y d_z θ_x θ_y θ_z] at α then β, c = 1+Φ (Eqs. 8–16):
//   K1 = diag(E_b A/L0, 12k/(L0² c), 12k/(L0² c))
//   K2 = [[0,0,0],[0,0,−6k/(L0 c)],[0,6k/(L0 c),0]]
//   K3 = diag(k/(1+ν_b), k(4+Φ)/c, k(4+Φ)/c),   K4 = diag(−k/(1+ν_b), k(2−Φ)/c, k(2−Φ)/c)
//   K  = [[K1,−K2,−K1,−K2],[K2,K3,−K2,K4],[−K1,K2,K1,K2],[K2,K4,−K2,K3]]
// Eq. 7 ΔF = K Δu gives the loads on the beam ends; the loads on the particles are −K Δu.
//
// Incremental update (spec §3.3), per bond and step, increments Δd = Δt v½, Δθ = Δt ω½:
//   swing of the axis (φ about e1×n), twist ψ = ½(ω½_α+ω½_β)·n Δt; increments are
//   projected on the mid-step frame (so a rigid rotation loads nothing), f ← f − K Δu
//   is accumulated in local components of a frame that follows the bond, the axial
//   force optionally taken in total form N = (E_b A/L0)(L − L0), and the loads are applied
//   at the particle centres through the new frame.
//
// Failure (spec §3.5): N = f[0], V = |f[1..2]|, M_t = |f[3]|, M_b = max of both ends' bending:
//   σ_t = N/A + M_b r_b/I,  σ_c = −N/A + M_b r_b/I,  τ = V/A + M_t r_b/J;
//   the bond breaks in every mode whose stress reaches its per-bond limit (Eqs. 17–19).
//
// Damping (spec §3.4): stiffness proportional, f_d = −β_R K Δu/Δt, β_R = 2ξ_b/ω_max.
// Time step (spec §1.3): element-eigenvalue bound Δt = 2/sqrt(max_b λ_max(M̃^−½ K_b M̃^−½))
// with lumped mass shares m/z, I/z (z = bonds of the particle), times sqrt(1+ξ²) − ξ.
#include "timoshenko_beam.hpp"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <pelletdem/bond_stability.hpp>

namespace pelletdem::timoshenko_beam {
namespace {

// Layout of a bond's state block.
enum Slot : std::size_t {
  kE1 = 0,  // bond axis of the previous step (3)
  kE2 = 3,  // second frame vector (3); e3 = e1 × e2
  kF = 6,   // accumulated loads on the particles, local [F_α M_α F_β M_β] (12)
  kU = 18,  // accumulated local deformation (12), for the stored energy
  kL0 = 30,
  kRb = 31,
  kLimitT = 32,
  kLimitC = 33,
  kLimitS = 34,
  kKAxial = 35,
  kKShear = 36,
  kKCoupling = 37,
  kKTorsion = 38,
  kKNear = 39,
  kKFar = 40,
  kStride = 41
};

using Vec12 = Eigen::Matrix<double, 12, 1>;

/// The smallest rotation taking unit vector `from` to unit vector `to`, applied to v:
/// Rodrigues with cos φ = from·to and sin φ·k = from × to, written without trigonometry
/// ((1 − cos φ)/sin² φ = 1/(1 + cos φ)); exact, and regular as φ → 0.
[[gnu::always_inline]] inline Vec3 swing(const Vec3& v, const Vec3& from, const Vec3& to) {
  const Vec3 a = from.cross(to);
  const double c = from.dot(to);
  return c * v + a.cross(v) + a * (a.dot(v) / (1.0 + c));
}

/// Rotation of v about the unit axis k by the angle whose cosine and sine are given.
[[gnu::always_inline]] inline Vec3 rotate(const Vec3& v, const Vec3& k, double cos_angle,
                                          double sin_angle) {
  return v * cos_angle + k.cross(v) * sin_angle + k * (k.dot(v) * (1.0 - cos_angle));
}

BeamStiffness load_stiffness(const double* s) {
  return BeamStiffness{s[kKAxial], s[kKShear], s[kKCoupling], s[kKTorsion], s[kKNear], s[kKFar]};
}

/// K·u for the block structure of K (no 12×12 product).
[[gnu::always_inline]] inline Vec12 apply_stiffness(const BeamStiffness& k, const Vec12& u) {
  const Vec3 da = u.segment<3>(0), ta = u.segment<3>(3), db = u.segment<3>(6), tb = u.segment<3>(9);
  const Vec3 dd = da - db;
  const Vec3 ts = ta + tb;
  const auto k2 = [&](const Vec3& v) { return Vec3(0.0, -k.coupling * v.z(), k.coupling * v.y()); };
  Vec12 out;
  const Vec3 force_a(k.axial * dd.x(), k.shear * dd.y(), k.shear * dd.z());
  out.segment<3>(0) = force_a - k2(ts);
  out.segment<3>(6) = -out.segment<3>(0);
  const Vec3 k2dd = k2(dd);
  out.segment<3>(3) = k2dd + Vec3(k.torsion * ta.x(), k.bend_near * ta.y(), k.bend_near * ta.z()) +
                      Vec3(-k.torsion * tb.x(), k.bend_far * tb.y(), k.bend_far * tb.z());
  out.segment<3>(9) = k2dd + Vec3(-k.torsion * ta.x(), k.bend_far * ta.y(), k.bend_far * ta.z()) +
                      Vec3(k.torsion * tb.x(), k.bend_near * tb.y(), k.bend_near * tb.z());
  return out;
}

struct Stresses {
  double sigma_t, sigma_c, tau;
};

[[gnu::always_inline]] inline Stresses bond_stresses(const double* f, double r_b) {
  const double area = kPi * r_b * r_b;
  const double inertia = 0.25 * kPi * r_b * r_b * r_b * r_b;
  const double polar = 2.0 * inertia;
  const double axial = f[0];
  const double shear = std::sqrt(f[1] * f[1] + f[2] * f[2]);
  const double twist = std::abs(f[3]);
  const double bend = std::sqrt(std::max(f[4] * f[4] + f[5] * f[5], f[10] * f[10] + f[11] * f[11]));
  const double bending_stress = bend * r_b / inertia;
  return Stresses{axial / area + bending_stress, -axial / area + bending_stress,
                  shear / area + twist * r_b / polar};
}

/// Makes v unit length when it already nearly is (|v|² = 1 − ε): one Newton step for
/// 1/sqrt, error O(ε²), no square root or division in the bond loop.
[[gnu::always_inline]] inline Vec3 renormalize(const Vec3& v) {
  return v * (1.5 - 0.5 * v.squaredNorm());
}

/// Unit vector perpendicular to e, built from the global axis least parallel to e.
Vec3 perpendicular(const Vec3& e) {
  Eigen::Index axis = 0;
  e.cwiseAbs().minCoeff(&axis);
  return Vec3::Unit(axis).cross(e).normalized();
}

}  // namespace

BeamStiffness beam_stiffness(const Parameters& p, double r_b, double length) {
  const double area = kPi * r_b * r_b;
  const double inertia = 0.25 * kPi * r_b * r_b * r_b * r_b;
  const double g = p.youngs_modulus / (2.0 * (1.0 + p.poisson_ratio));
  const double phi =
      12.0 * p.youngs_modulus * inertia * p.shear_form_factor / (g * area * length * length);
  const double k = p.youngs_modulus * inertia / length;
  const double c = 1.0 + phi;
  return BeamStiffness{p.youngs_modulus * area / length,
                       12.0 * k / (length * length * c),
                       6.0 * k / (length * c),
                       k / (1.0 + p.poisson_ratio),
                       k * (4.0 + phi) / c,
                       k * (2.0 - phi) / c};
}

Eigen::Matrix<double, 12, 12> stiffness_matrix(const BeamStiffness& k) {
  Eigen::Matrix<double, 12, 12> m;
  for (int c = 0; c < 12; ++c) m.col(c) = apply_stiffness(k, Vec12::Unit(c));
  return m;
}

void TimoshenkoBeam::configure(const nlohmann::json& j) {
  params_.youngs_modulus = j.at("youngs_modulus").get<double>();
  params_.poisson_ratio = j.at("poisson_ratio").get<double>();
  params_.radius_multiplier = j.at("radius_multiplier").get<double>();
  params_.shear_form_factor = j.at("shear_form_factor").get<double>();
  if (j.at("cowper_shear_coefficient").get<bool>()) {
    const double nu = params_.poisson_ratio;
    params_.shear_form_factor = (7.0 + 6.0 * nu) / (6.0 * (1.0 + nu));
  }
  params_.compressive_strength = j.at("compressive_strength").get<double>();
  params_.tensile_strength = j.at("tensile_strength").get<double>();
  params_.shear_strength = j.at("shear_strength").get<double>();
  params_.compressive_cov = j.at("compressive_cov").get<double>();
  params_.tensile_cov = j.at("tensile_cov").get<double>();
  params_.shear_cov = j.at("shear_cov").get<double>();
  params_.truncation = j.at("strength_truncation") == "clamp" ? StrengthTruncation::clamp
                                                              : StrengthTruncation::reject;
  params_.shared_normal_draw = j.at("shared_normal_draw").get<bool>();
  params_.breakage = j.at("breakage").get<bool>();
  params_.axial_total_form = j.at("axial_total_form").get<bool>();
  params_.stiffness_damping = j.at("damping").at("type") == "stiffness_proportional";
  params_.damping_ratio = j.at("damping").at("ratio").get<double>();
}

void TimoshenkoBeam::initialize(const ParticleStore& p, BondStore& bonds, std::uint64_t seed) {
  bonds.state_stride = kStride;
  bonds.state.assign(bonds.size() * kStride, 0.0);
  const std::vector<double> bonds_of = bonds_per_particle(p, bonds);
  double lambda_max = 0.0;
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    double* s = &bonds.state[b * kStride];
    const Index i = bonds.first[b], j = bonds.second[b];
    const Vec3 d = p.position[j] - p.position[i];
    const double length = d.norm();
    const double r_b = params_.radius_multiplier * std::min(p.radius[i], p.radius[j]);
    const Vec3 e1 = d / length;
    const Vec3 e2 = perpendicular(e1);
    for (int a = 0; a < 3; ++a) {
      s[kE1 + a] = e1[a];
      s[kE2 + a] = e2[a];
    }
    s[kL0] = length;
    s[kRb] = r_b;
    const BeamStiffness k = beam_stiffness(params_, r_b, length);
    s[kKAxial] = k.axial;
    s[kKShear] = k.shear;
    s[kKCoupling] = k.coupling;
    s[kKTorsion] = k.torsion;
    s[kKNear] = k.bend_near;
    s[kKFar] = k.bend_far;

    // Strengths from a stream keyed by the bond's geometry: independent of numbering and order.
    KeyedRng rng(bond_stream_seed(seed, p.position[i], p.radius[i], p.position[j], p.radius[j]));
    if (params_.shared_normal_draw) {
      const double cov_max =
          std::max({params_.tensile_cov, params_.compressive_cov, params_.shear_cov});
      double n = rng.normal();
      while (params_.truncation == StrengthTruncation::reject && std::abs(cov_max * n) > 1.0)
        n = rng.normal();
      const auto limit = [&](double mean, double cov) {
        return std::clamp(mean * (1.0 + cov * n), 0.0, 2.0 * mean);
      };
      s[kLimitT] = limit(params_.tensile_strength, params_.tensile_cov);
      s[kLimitC] = limit(params_.compressive_strength, params_.compressive_cov);
      s[kLimitS] = limit(params_.shear_strength, params_.shear_cov);
    } else {
      s[kLimitT] =
          draw_strength(rng, params_.tensile_strength, params_.tensile_cov, params_.truncation);
      s[kLimitC] = draw_strength(rng, params_.compressive_strength, params_.compressive_cov,
                                 params_.truncation);
      s[kLimitS] =
          draw_strength(rng, params_.shear_strength, params_.shear_cov, params_.truncation);
    }

    // Element eigenvalue bound with lumped mass shares (spec §1.3).
    lambda_max =
        std::max(lambda_max, bond_eigenvalue_bound(stiffness_matrix(k), p, i, j, bonds_of));
  }
  omega_max_ = std::sqrt(lambda_max);
  stiffness_damping_beta_ = params_.stiffness_damping && omega_max_ > 0.0
                                ? 2.0 * params_.damping_ratio / omega_max_
                                : 0.0;
}

double TimoshenkoBeam::critical_timestep(const ParticleStore&, const BondStore&) const {
  if (!(omega_max_ > 0.0)) return std::numeric_limits<double>::infinity();
  const double xi = params_.stiffness_damping ? params_.damping_ratio : 0.0;
  return 2.0 / omega_max_ * (std::sqrt(1.0 + xi * xi) - xi);
}

void TimoshenkoBeam::evaluate(const BondContext& ctx, BondStore& bonds,
                              std::vector<BreakEvent>& breaks) {
  const ParticleStore& p = ctx.particles;
  const double dt = ctx.dt;
  broke_now_.assign(bonds.size(), 0);
  const auto count = static_cast<std::ptrdiff_t>(bonds.size());
  // Each bond reads the particles and writes only its own state and output slots, so the
  // loop runs in parallel with results independent of the thread count.
#pragma omp parallel for schedule(static) if (count > 64)
  for (std::ptrdiff_t bb = 0; bb < count; ++bb) {
    const auto b = static_cast<std::size_t>(bb);
    if (!bonds.intact[b]) continue;
    double* s = &bonds.state[b * kStride];
    const Index i = bonds.first[b], j = bonds.second[b];
    const BeamStiffness k = load_stiffness(s);
    const Vec3 e1(s[kE1], s[kE1 + 1], s[kE1 + 2]);
    const Vec3 e2(s[kE2], s[kE2 + 1], s[kE2 + 2]);
    const Vec3 chord = p.position[j] - p.position[i];
    const double length = chord.norm();
    const Vec3 n = chord / length;

    // Swing of the axis e1 → n (the half swing takes e1 to the bisector), and the twist
    // ψ = ½(ω½_α + ω½_β)·n Δt about it; one sincos of ψ/2 gives both ψ/2 and ψ.
    const Vec3 e1m = (e1 + n).normalized();
    const double psi = 0.5 * (p.angular_velocity[i] + p.angular_velocity[j]).dot(n) * dt;
    double sin_half = 0.0, cos_half = 1.0;
    if (psi != 0.0) {
      sin_half = std::sin(0.5 * psi);
      cos_half = std::cos(0.5 * psi);
    }
    const double sin_full = 2.0 * sin_half * cos_half, cos_full = 1.0 - 2.0 * sin_half * sin_half;

    // Mid-step frame, for projecting the increments.
    Vec3 e2m = rotate(swing(e2, e1, e1m), e1m, cos_half, sin_half);
    e2m = renormalize(e2m - e2m.dot(e1m) * e1m);
    const Vec3 e3m = e1m.cross(e2m);

    // New frame, which the accumulated loads follow.
    Vec3 e2n = rotate(swing(e2, e1, n), n, cos_full, sin_full);
    e2n = renormalize(e2n - e2n.dot(n) * n);
    const Vec3 e3n = n.cross(e2n);

    const auto local = [&](const Vec3& v) { return Vec3(e1m.dot(v), e2m.dot(v), e3m.dot(v)); };
    Vec12 du;
    du << local(dt * p.velocity[i]), local(dt * p.angular_velocity[i]), local(dt * p.velocity[j]),
        local(dt * p.angular_velocity[j]);
    const Vec12 k_du = apply_stiffness(k, du);
    Eigen::Map<Vec12> f(s + kF);
    Eigen::Map<Vec12> u(s + kU);
    f -= k_du;
    u += du;
    if (params_.axial_total_form) {
      const double stretch = length - s[kL0];
      f[0] = k.axial * stretch;
      f[6] = -f[0];
      u[6] = u[0] + stretch;
    }
    for (int a = 0; a < 3; ++a) {
      s[kE1 + a] = n[a];
      s[kE2 + a] = e2n[a];
    }

    const Stresses st = bond_stresses(s + kF, s[kRb]);
    bonds.ratio_tension[b] = st.sigma_t / s[kLimitT];
    bonds.ratio_compression[b] = st.sigma_c / s[kLimitC];
    bonds.ratio_shear[b] = st.tau / s[kLimitS];
    if (params_.breakage) {
      std::uint8_t modes = 0;
      if (st.sigma_t >= s[kLimitT]) modes |= kTension;
      if (st.sigma_c >= s[kLimitC]) modes |= kCompression;
      if (st.tau >= s[kLimitS]) modes |= kShear;
      if (modes != 0) {
        bonds.intact[b] = 0;  // no load in the breaking step (LAMMPS behaviour)
        broke_now_[b] = modes;
        continue;
      }
    }

    Vec12 loads = f;
    if (stiffness_damping_beta_ > 0.0 && dt > 0.0) loads -= (stiffness_damping_beta_ / dt) * k_du;
    const auto global = [&](int at) {
      return Vec3(n * loads[at] + e2n * loads[at + 1] + e3n * loads[at + 2]);
    };
    bonds.force_on_first[b] = global(0);
    bonds.torque_on_first[b] = global(3);
    bonds.force_on_second[b] = global(6);
    bonds.torque_on_second[b] = global(9);
  }
  // Break records in bond order, from the loads of the breaking step.
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    if (!broke_now_[b]) continue;
    const double* s = &bonds.state[b * kStride];
    const Stresses st = bond_stresses(s + kF, s[kRb]);
    const Vec12 u = Eigen::Map<const Vec12>(s + kU);
    breaks.push_back(BreakEvent{b, broke_now_[b], st.sigma_t, st.sigma_c, st.tau, s[kLimitT],
                                s[kLimitC], s[kLimitS],
                                0.5 * u.dot(apply_stiffness(load_stiffness(s), u))});
  }
}

double TimoshenkoBeam::strain_energy(const BondStore& bonds) const {
  double energy = 0.0;
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    if (!bonds.intact[b]) continue;
    const double* s = &bonds.state[b * kStride];
    const Vec12 u = Eigen::Map<const Vec12>(s + kU);
    energy += 0.5 * u.dot(apply_stiffness(load_stiffness(s), u));
  }
  return energy;
}

}  // namespace pelletdem::timoshenko_beam
