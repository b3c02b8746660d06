// SPDX-License-Identifier: MIT
#pragma once
/// Hertz–Mindlin (no slip) contact law with restitution damping, a history
/// tangential spring with a Coulomb cap, and rolling friction, for unbonded
/// particle–particle and particle–plate contacts. Equations in hertz_mindlin.cpp.
#include <pelletdem/contact_model.hpp>
#include <pelletdem/kernel_isa.hpp>
#include <vector>

namespace pelletdem::hertz_mindlin {

enum class RollingModel { cdt, epsd };

struct Parameters {
  RollingModel rolling = RollingModel::cdt;
  bool clip_attractive_normal = false;
  bool limit_rolling_torque = true;  ///< CDT: |Σ τ| ≤ I|w|/Δt per particle (stop, never reverse)
  double rolling_damping_ratio = 0.3;  ///< EPSD η_r
};

/// Constants of one material pair, computed once in prepare().
struct PairConstants {
  double e_star = 0.0;  ///< effective Young's modulus E*, Pa
  double g_star = 0.0;  ///< effective shear modulus G*, Pa
  double beta = 0.0;    ///< ln(e)/sqrt(ln²e + π²), ≤ 0
  double mu_s = 0.0;
  double mu_r = 0.0;
};

class HertzMindlin final : public ContactModel {
 public:
  void configure(const nlohmann::json& params) override;
  void prepare(const MaterialTable& materials) override;
  void evaluate(const ContactContext& ctx, PairContactBatch& pairs,
                WallContactBatch& walls) override;
  double critical_timestep(const ContactContext& ctx, const PairContactBatch& pairs,
                           const WallContactBatch& walls) const override;
  /// Only EPSD keeps a rolling spring; CDT's torque has no history.
  bool uses_rolling_history() const override { return params_.rolling == RollingModel::epsd; }

  const Parameters& parameters() const { return params_; }
  const PairConstants& constants(Index a, Index b) const { return table_[a * n_materials_ + b]; }

 private:
  /// The sphere–sphere law through the vectorised kernel (pair_kernel.hpp).
  void evaluate_pairs(const ContactContext& ctx, PairContactBatch& pairs);
  /// Adds the EPSD rolling moments of the sphere–sphere contacts (after the kernel).
  void add_epsd_pairs(const ContactContext& ctx, PairContactBatch& pairs);
  /// The wall law through the vectorised kernel (wall_kernel.hpp).
  void evaluate_walls(const ContactContext& ctx, WallContactBatch& walls);
  /// Adds the EPSD rolling moments of the wall contacts (after the kernel).
  void add_epsd_walls(const ContactContext& ctx, WallContactBatch& walls);
  /// Adds the CDT rolling torques, limited per particle over all its contacts.
  void apply_cdt(const ContactContext& ctx, PairContactBatch& pairs, WallContactBatch& walls);
  /// The sphere–sphere half of apply_cdt, through the CDT kernel (pairs not empty).
  void add_cdt_pairs(const ContactContext& ctx, PairContactBatch& pairs);

  Parameters params_;
  std::size_t n_materials_ = 0;
  std::vector<PairConstants> table_;
  // The table's fields as columns, for the kernel.
  std::vector<double> e_star_, g_star_, beta_, mu_s_, mu_r_;
  KernelIsa isa_ = best_kernel_isa();  ///< instruction set of the pair, wall and step-limit kernels
  std::vector<double> wall_normal_force_;    ///< F_n per wall contact (kernel output), N
  std::vector<double> normal_force_;         ///< F_n per pair contact (kernel output), N
  mutable std::vector<double> step_limits_;  ///< critical_timestep's per-contact limits, s
  // CDT scratch, reused between steps: magnitudes per contact side, per-particle sums and scales.
  std::vector<double> cdt_first_, cdt_second_, cdt_wall_, cdt_demand_, cdt_scale_;
  std::vector<double> cdt_spin_;  ///< |ω| per particle, rad/s
};

}  // namespace pelletdem::hertz_mindlin
