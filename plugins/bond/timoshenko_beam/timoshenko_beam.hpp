// SPDX-License-Identifier: MIT
#pragma once
/// Timoshenko–Ehrenfest beam bond (Edinburgh Bonded Particle Model). Equations,
/// algorithm and citations at the top of timoshenko_beam.cpp.
#include <Eigen/Core>
#include <pelletdem/bond_load_sums.hpp>
#include <pelletdem/bond_model.hpp>
#include <pelletdem/bond_strength.hpp>

#include "beam_kernel.hpp"
#include "beam_law.hpp"

namespace pelletdem::timoshenko_beam {

struct Parameters {
  double youngs_modulus = 0.0;  ///< E_b, Pa
  double poisson_ratio = 0.0;   ///< ν_b
  double radius_multiplier = 1.0;
  double shear_form_factor = 10.0 / 9.0;
  double compressive_strength = 70e6, tensile_strength = 35e6, shear_strength = 15e6;  ///< Pa
  double compressive_cov = 0.8, tensile_cov = 0.8, shear_cov = 0.8;
  StrengthTruncation truncation = StrengthTruncation::reject;
  bool shared_normal_draw = false;
  BendingMoment moment = BendingMoment::larger_end;  ///< bending moment of the failure check
  double shear_stress_factor = 1.0;                  ///< c_V: 1 (mean) or 4/3 (solid-circle peak)
  bool breakage = true;
  bool axial_total_form = true;
  bool stiffness_damping = false;
  double damping_ratio = 0.1;  ///< ξ_b at ω_max
};

/// Geometry and stiffness of a bond between spheres of radii r_a, r_b at distance L0.
BeamStiffness beam_stiffness(const Parameters& p, double bond_radius, double length);
/// The full 12×12 local stiffness matrix K (DOF order [d_α θ_α d_β θ_β]).
Eigen::Matrix<double, 12, 12> stiffness_matrix(const BeamStiffness& k);

class TimoshenkoBeam final : public BondModel {
 public:
  void configure(const nlohmann::json& params) override;
  /// Tension σ_t, compression σ_c and shear τ (docs/theory.md §3.5), in this flag order.
  std::vector<FailureMode> failure_modes() const override;
  void initialize(const ParticleStore& particles, BondStore& bonds, std::uint64_t seed) override;
  void evaluate(const BondContext& ctx, BondStore& bonds, std::vector<BreakEvent>& breaks) override;
  double critical_timestep(const ParticleStore& particles, const BondStore& bonds) const override;
  double strain_energy(const BondStore& bonds) const override;
  /// σ_t/S_T, σ_c/S_C, τ/S_S (modes 0, 1, 2) from the accumulated loads, as the kernel's check.
  void stress_ratios(const BondStore& bonds, std::size_t mode,
                     std::vector<double>& out) const override;
  /// The frequency bound and the stiffness-damping coefficient of initialize().
  std::vector<double> save_state() const override;
  void restore_state(const std::vector<double>& state, const BondStore& bonds) override;
  const Parameters& parameters() const { return params_; }

 private:
  Parameters params_;
  std::vector<std::uint8_t> broke_now_;  ///< modes of bonds breaking in this step
  BondLoadSums load_sums_;               ///< the split into ranges and the loads kept aside
  KernelIsa isa_ = best_kernel_isa();    ///< instruction set of the bond kernel
  double omega_max_ = 0.0;  ///< highest bond frequency bound, rad/s (set by initialize)
  double stiffness_damping_beta_ = 0.0;  ///< β_R = 2ξ/ω_max
};

}  // namespace pelletdem::timoshenko_beam
