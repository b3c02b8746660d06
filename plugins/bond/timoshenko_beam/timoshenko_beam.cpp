// SPDX-License-Identifier: MIT
//
// Timoshenko–Ehrenfest beam bond: the Edinburgh Bonded Particle Model (EBPM).
//   Brown, N.J., Chen, J.-F., Ooi, J.Y. (2014), "A bond model for DEM simulation of
//   cementitious materials and deformable structures", Granular Matter 16:299–311.
//   Breakage of biomass pellets (the target paper), Eqs. 7–19; pelletdem docs/theory.md §3.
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
// Incremental update (docs/theory.md §3.3), per bond and step, increments Δd = Δt v½, Δθ = Δt ω½:
//   swing of the axis (φ about e1×n), twist ψ = ½(ω½_α+ω½_β)·n Δt; increments are
//   projected on the mid-step frame (so a rigid rotation loads nothing), f ← f − K Δu
//   is accumulated in local components of a frame that follows the bond, the axial
//   force optionally taken in total form N = (E_b A/L0)(L − L0), and the loads are applied
//   at the particle centres through the new frame.
//
// Failure (docs/theory.md §3.5): N = f[0], V = |f[1..2]|, M_t = |f[3]|, M_b = max of both ends'
// bending:
//   σ_t = N/A + M_b r_b/I,  σ_c = −N/A + M_b r_b/I,  τ = V/A + M_t r_b/J;
//   the bond breaks in every mode whose stress reaches its per-bond limit (Eqs. 17–19).
//
// Damping (docs/theory.md §3.4): stiffness proportional, f_d = −β_R K Δu/Δt, β_R = 2ξ_b/ω_max.
// Time step (docs/theory.md §1.3): element-eigenvalue bound Δt = 2/sqrt(max_b λ_max(M̃^−½ K_b M̃^−½))
// with lumped mass shares m/z, I/z (z = bonds of the particle), times sqrt(1+ξ²) − ξ.
#include "timoshenko_beam.hpp"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <pelletdem/bond_stability.hpp>
#include <stdexcept>

#include "beam_kernel.hpp"

namespace pelletdem::timoshenko_beam {
namespace {

using Vec12 = Eigen::Matrix<double, 12, 1>;

/// Column accessor of the structure-of-arrays state (beam_kernel.hpp).
struct Columns {
  double* state;
  std::size_t count;
  double& operator()(std::size_t column, std::size_t bond) const {
    return state[column * count + bond];
  }
};

BeamMaterial material_of(const Parameters& p) {
  return BeamMaterial{p.youngs_modulus, p.poisson_ratio, p.shear_form_factor};
}

/// The stiffnesses of bond b, as the kernel recomputes them.
BeamStiffness stiffness_of(const Parameters& p, const Columns& s, std::size_t b) {
  return beam_stiffness(material_of(p), s(kRb, b), s(kL0, b));
}

/// The full accumulated loads [F_α M_α F_β M_β] of bond b (beam_law.hpp, expand_loads).
Vec12 loads_of(const Columns& s, std::size_t b) {
  double stored[kStoredLoads];
  for (std::size_t c = 0; c < kStoredLoads; ++c) stored[c] = s(kF + c, b);
  Vec12 f;
  expand_loads(stored, f.data());
  return f;
}

/// K·u (beam_law.hpp, the kernel's own formula).
Vec12 apply_stiffness(const BeamStiffness& k, const Vec12& u) {
  Vec12 out;
  stiffness_times(k, u.data(), out.data());
  return out;
}

/// Unit vector perpendicular to e, built from the global axis least parallel to e.
Vec3 perpendicular(const Vec3& e) {
  Eigen::Index axis = 0;
  e.cwiseAbs().minCoeff(&axis);
  return Vec3::Unit(axis).cross(e).normalized();
}

}  // namespace

BeamStiffness beam_stiffness(const Parameters& p, double r_b, double length) {
  return beam_stiffness(material_of(p), r_b, length);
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
  const std::string moment = j.at("bending_moment").get<std::string>();
  params_.moment = moment == "mean_of_ends" ? BendingMoment::mean_of_ends
                   : moment == "mid_span"   ? BendingMoment::mid_span
                                            : BendingMoment::larger_end;
  params_.shear_stress_factor = j.at("shear_stress") == "solid_circle_peak" ? 4.0 / 3.0 : 1.0;
  params_.breakage = j.at("breakage").get<bool>();
  params_.axial_total_form = j.at("axial_total_form").get<bool>();
  params_.stiffness_damping = j.at("damping").at("type") == "stiffness_proportional";
  params_.damping_ratio = j.at("damping").at("ratio").get<double>();
}

void TimoshenkoBeam::initialize(const ParticleStore& p, BondStore& bonds, std::uint64_t seed) {
  bonds.state.assign(bonds.size() * kColumns, 0.0);
  const Columns s{bonds.state.data(), bonds.size()};
  const std::vector<double> bonds_of = bonds_per_particle(p, bonds);
  double lambda_max = 0.0;
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    const Index i = bonds.first[b], j = bonds.second[b];
    const Vec3 d = p.position[j] - p.position[i];
    const double length = d.norm();
    const double r_b = params_.radius_multiplier * std::min(p.radius[i], p.radius[j]);
    const Vec3 e1 = d / length;
    const Vec3 e2 = perpendicular(e1);
    for (int a = 0; a < 3; ++a) {
      s(kE1 + static_cast<std::size_t>(a), b) = e1[a];
      s(kE2 + static_cast<std::size_t>(a), b) = e2[a];
    }
    s(kL0, b) = length;
    s(kRb, b) = r_b;
    const BeamStiffness k = beam_stiffness(params_, r_b, length);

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
      s(kLimitT, b) = limit(params_.tensile_strength, params_.tensile_cov);
      s(kLimitC, b) = limit(params_.compressive_strength, params_.compressive_cov);
      s(kLimitS, b) = limit(params_.shear_strength, params_.shear_cov);
    } else {
      s(kLimitT, b) =
          draw_strength(rng, params_.tensile_strength, params_.tensile_cov, params_.truncation);
      s(kLimitC, b) = draw_strength(rng, params_.compressive_strength, params_.compressive_cov,
                                    params_.truncation);
      s(kLimitS, b) =
          draw_strength(rng, params_.shear_strength, params_.shear_cov, params_.truncation);
    }

    // Element eigenvalue bound with lumped mass shares (docs/theory.md §1.3).
    lambda_max =
        std::max(lambda_max, bond_eigenvalue_bound(stiffness_matrix(k), p, i, j, bonds_of));
  }
  omega_max_ = std::sqrt(lambda_max);
  stiffness_damping_beta_ = params_.stiffness_damping && omega_max_ > 0.0
                                ? 2.0 * params_.damping_ratio / omega_max_
                                : 0.0;
}

std::vector<FailureMode> TimoshenkoBeam::failure_modes() const {
  return {{"tension", "Pa"}, {"compression", "Pa"}, {"shear", "Pa"}};
}

std::vector<double> TimoshenkoBeam::save_state() const {
  return {omega_max_, stiffness_damping_beta_};
}

void TimoshenkoBeam::restore_state(const std::vector<double>& state, const BondStore& bonds) {
  if (state.size() != 2 || bonds.state.size() != bonds.size() * kColumns)
    throw std::invalid_argument("the per-bond state does not match the beam's layout");
  omega_max_ = state[0];
  stiffness_damping_beta_ = state[1];
}

double TimoshenkoBeam::critical_timestep(const ParticleStore&, const BondStore&) const {
  if (!(omega_max_ > 0.0)) return std::numeric_limits<double>::infinity();
  return damped_step_limit(omega_max_, params_.stiffness_damping ? params_.damping_ratio : 0.0);
}

void TimoshenkoBeam::evaluate(const BondContext& ctx, BondStore& bonds,
                              std::vector<BreakEvent>& breaks) {
  if (bonds.size() == 0) return;  // nothing to load (and no arrays to point into)
  const ParticleStore& p = ctx.particles;
  broke_now_.resize(bonds.size());
  const bool keep = bonds.loads_kept();
  KernelArgs args{bonds.first.data(),
                  bonds.second.data(),
                  bonds.intact().data(),
                  p.position.data()->data(),
                  p.velocity.data()->data(),
                  p.angular_velocity.data()->data(),
                  bonds.state.data(),
                  bonds.size(),
                  keep ? bonds.force_on_first.data()->data() : nullptr,
                  keep ? bonds.torque_on_first.data()->data() : nullptr,
                  keep ? bonds.torque_on_second.data()->data() : nullptr,
                  nullptr,
                  broke_now_.data(),
                  material_of(params_),
                  ctx.dt,
                  ctx.dt > 0.0 ? stiffness_damping_beta_ / ctx.dt : 0.0,
                  params_.axial_total_form,
                  params_.breakage,
                  params_.moment,
                  params_.shear_stress_factor};
  // One range of bonds per thread, in multiples of 64 (about 1.5 µs of work, fine enough for
  // the balance), its boundaries moved by the ranges' measured times (BalancedSplit): each bond
  // reads the particles and writes only its own state, every kernel clone computes the same IEEE
  // operations, and the particles receive the loads in bond order (BondLoadSums), so neither the
  // split nor the thread count changes the results.
  constexpr std::size_t kChunk = 64;
  load_sums_.run(ctx.loads, bonds.size(), kChunk,
                 [&](BondLoadWriter& writer, std::size_t begin, std::size_t end) {
                   KernelArgs range_args = args;
                   range_args.loads = &writer;
                   update_bonds(isa_, range_args, begin, end);
                 });
  // Break records in bond order, from the loads of the breaking step; no load is applied
  // in the breaking step (LAMMPS behaviour). Only the ranges that noted a break are scanned.
  const Columns s{bonds.state.data(), bonds.size()};
  load_sums_.for_each_flagged_bond(broke_now_.data(), [&](std::size_t b) {
    const Vec12 f = loads_of(s, b);
    const BeamStresses st =
        beam_stresses(f.data(), s(kRb, b), params_.moment, params_.shear_stress_factor);
    BreakEvent e;
    e.bond = b;
    e.modes = static_cast<std::uint8_t>(broke_now_[b]);
    e.measure = {st.sigma_t, st.sigma_c, st.tau};
    e.limit = {s(kLimitT, b), s(kLimitC, b), s(kLimitS, b)};
    e.released_energy = strain_energy_of_loads(stiffness_of(params_, s, b), f.data());
    breaks.push_back(e);
  });
}

double TimoshenkoBeam::strain_energy(const BondStore& bonds) const {
  const Columns s{const_cast<double*>(bonds.state.data()), bonds.size()};
  double energy = 0.0;
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    if (!bonds.intact()[b]) continue;
    const Vec12 f = loads_of(s, b);
    energy += strain_energy_of_loads(stiffness_of(params_, s, b), f.data());
  }
  return energy;
}

void TimoshenkoBeam::stress_ratios(const BondStore& bonds, std::size_t mode,
                                   std::vector<double>& out) const {
  const Columns s{const_cast<double*>(bonds.state.data()), bonds.size()};
  const std::size_t limit_column = mode == 0 ? kLimitT : mode == 1 ? kLimitC : kLimitS;
  out.resize(bonds.size());
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    const Vec12 f = loads_of(s, b);
    const BeamStresses st =
        beam_stresses(f.data(), s(kRb, b), params_.moment, params_.shear_stress_factor);
    const double measure = mode == 0 ? st.sigma_t : mode == 1 ? st.sigma_c : st.tau;
    out[b] = measure / s(limit_column, b);
  }
}

}  // namespace pelletdem::timoshenko_beam
