// SPDX-License-Identifier: MIT
#pragma once
/// The bond loop, written once (docs/theory.md §4): BondLoop<Law> turns a small per-bond law
/// into a BondModel. The loop owns the OpenMP split, the intact skip, the mode ratios (on
/// demand, for output), the break records, the energy sum and the stability bound; the law owns one
/// bond:
///
///   struct MyLaw {
///     static constexpr std::size_t state_size = ...;            // doubles per bond
///     void configure(const nlohmann::json& params);             // schema-validated params
///     std::vector<FailureMode> failure_modes() const;           // flag order
///     void init(const BondEnds& at_creation, KeyedRng& rng, double* state) const;
///     BondLoads advance(const BondEnds& now, double dt, double* state) const;
///     void measure(const double* state, BondMeasure& out) const;  // per mode: value, limit
///     double energy(const double* state) const;                  // J
///     bool breakage() const;                                     // optional, default true
///   };
///
/// A bond breaks in the step where the measure of any declared mode reaches its limit; its
/// loads of that step are not applied. The stability bound is the element-eigenvalue bound
/// (pelletdem/bond_stability.hpp) of the law's own stiffness, probed at creation by unit
/// increments through `advance`. Each bond reads the particles and writes only its own state,
/// and the particles receive the loads in bond order (pelletdem/bond_load_sums.hpp), so results
/// do not depend on the thread count.
#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <nlohmann/json_fwd.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "pelletdem/bond_load_sums.hpp"
#include "pelletdem/bond_model.hpp"
#include "pelletdem/bond_stability.hpp"
#include "pelletdem/bond_strength.hpp"
#include "pelletdem/error.hpp"

namespace pelletdem {

/// One end of a bond: centre, half-step velocity and angular velocity, radius.
struct BondEnd {
  Vec3 x, v, w;
  double radius;
};
struct BondEnds {
  BondEnd a, b;  ///< α (first) and β (second)
};
/// Loads on the particles, at their centres: the force on α and the torques on α and β. The
/// force on β is −fa (Newton's third law; the store keeps only fa).
struct BondLoads {
  Vec3 fa, ma, mb;
};
/// Per declared mode: the measure (a stress or a force, in the mode's unit) and the bond's limit.
struct BondMeasure {
  std::array<double, kMaxFailureModes> value{};
  std::array<double, kMaxFailureModes> limit{};
};

template <class Law>
concept BondLaw = requires(Law law, const Law claw, const nlohmann::json& j, const BondEnds& e,
                           KeyedRng& rng, double* s, const double* cs, BondMeasure& m) {
  { Law::state_size } -> std::convertible_to<std::size_t>;
  law.configure(j);
  { claw.failure_modes() } -> std::same_as<std::vector<FailureMode>>;
  claw.init(e, rng, s);
  { claw.advance(e, 1.0, s) } -> std::same_as<BondLoads>;
  claw.measure(cs, m);
  { claw.energy(cs) } -> std::convertible_to<double>;
};

template <BondLaw Law>
class BondLoop : public BondModel {
 public:
  static constexpr std::size_t kStride = Law::state_size;

  void configure(const nlohmann::json& params) override {
    law_.configure(params);
    modes_ = law_.failure_modes().size();
  }
  std::vector<FailureMode> failure_modes() const override { return law_.failure_modes(); }

  void initialize(const ParticleStore& p, BondStore& bonds, std::uint64_t seed) override {
    bonds.state.assign(bonds.size() * kStride, 0.0);
    const std::vector<double> bonds_of = bonds_per_particle(p, bonds);
    double lambda_max = 0.0;
    for (std::size_t b = 0; b < bonds.size(); ++b) {
      double* s = &bonds.state[b * kStride];
      const Index i = bonds.first[b], j = bonds.second[b];
      KeyedRng rng(bond_stream_seed(seed, p.position[i], p.radius[i], p.position[j], p.radius[j]));
      law_.init(BondEnds{{p.position[i], Vec3::Zero(), Vec3::Zero(), p.radius[i]},
                         {p.position[j], Vec3::Zero(), Vec3::Zero(), p.radius[j]}},
                rng, s);
      lambda_max = std::max(lambda_max,
                            bond_eigenvalue_bound(probe_stiffness(p, i, j, s), p, i, j, bonds_of));
    }
    omega_max_ = std::sqrt(lambda_max);
  }

  void evaluate(const BondContext& ctx, BondStore& bonds,
                std::vector<BreakEvent>& breaks) override {
    const ParticleStore& p = ctx.particles;
    const std::vector<std::uint8_t>& intact = bonds.intact();
    broke_.resize(bonds.size());
    measured_.resize(bonds.size());
    const bool keep = bonds.loads_kept();
    // One range of bonds per thread; each particle receives its loads in bond order. Each range
    // clears its own break flags, and the scan below reads only the ranges that noted a break.
    sums_.run(ctx.loads, bonds.size(), 64,
              [&](BondLoadWriter& writer, std::size_t begin, std::size_t end) {
                std::fill(broke_.begin() + static_cast<std::ptrdiff_t>(begin),
                          broke_.begin() + static_cast<std::ptrdiff_t>(end), std::uint8_t{0});
                bool any_broke = false;  // noted once a range (the notes share a cache line)
                for (std::size_t b = begin; b < end; ++b) {
                  if (!intact[b]) continue;
                  double* s = &bonds.state[b * kStride];
                  const Index i = bonds.first[b], j = bonds.second[b];
                  const BondLoads l = law_.advance(
                      BondEnds{{p.position[i], p.velocity[i], p.angular_velocity[i], p.radius[i]},
                               {p.position[j], p.velocity[j], p.angular_velocity[j], p.radius[j]}},
                      ctx.dt, s);
                  BondMeasure m;
                  law_.measure(s, m);
                  std::uint8_t flags = 0;
                  for (std::size_t k = 0; k < modes_; ++k)
                    if (m.value[k] >= m.limit[k]) flags |= mode_flag(k);
                  if (flags != 0 && breakage()) {
                    broke_[b] = flags;
                    measured_[b] = m;
                    any_broke = true;
                    continue;
                  }
                  writer.add(i, j, l.fa, l.ma, l.mb);
                  if (keep) {
                    bonds.force_on_first[b] = l.fa;
                    bonds.torque_on_first[b] = l.ma;
                    bonds.torque_on_second[b] = l.mb;
                  }
                }
                if (any_broke) writer.note_break();
              });
    sums_.for_each_flagged_bond(broke_.data(), [&](std::size_t b) {
      breaks.push_back(BreakEvent{b, broke_[b], measured_[b].value, measured_[b].limit,
                                  law_.energy(&bonds.state[b * kStride])});
    });
  }

  double critical_timestep(const ParticleStore&, const BondStore&) const override {
    return omega_max_ > 0.0 ? 2.0 / omega_max_ : std::numeric_limits<double>::infinity();
  }

  /// The loop's only state beyond the store is the frequency bound of initialize(); a law keeps
  /// its per-bond state in the store and only its parameters in itself.
  std::vector<double> save_state() const override { return {omega_max_}; }
  void restore_state(const std::vector<double>& state, const BondStore& bonds) override {
    if (state.size() != 1 || bonds.state.size() != bonds.size() * kStride)
      throw std::invalid_argument("the per-bond state does not match the law's layout");
    omega_max_ = state[0];
  }

  double strain_energy(const BondStore& bonds) const override {
    double e = 0.0;
    for (std::size_t b = 0; b < bonds.size(); ++b) {
      if (bonds.intact()[b]) e += law_.energy(&bonds.state[b * kStride]);
    }
    return e;
  }

  void stress_ratios(const BondStore& bonds, std::size_t mode,
                     std::vector<double>& out) const override {
    out.resize(bonds.size());
    for (std::size_t b = 0; b < bonds.size(); ++b) {
      BondMeasure m;
      law_.measure(&bonds.state[b * kStride], m);
      out[b] = m.value[mode] / m.limit[mode];
    }
  }

 protected:
  const Law& law() const { return law_; }

 private:
  bool breakage() const {
    if constexpr (requires(const Law& l) { l.breakage(); })
      return law_.breakage();
    else
      return true;
  }

  /// The bond's 12×12 stiffness (DOF [d_α θ_α d_β θ_β]) by unit increments through the law
  /// itself, on a copy of its state; small, so the geometry does not change.
  Eigen::Matrix<double, 12, 12> probe_stiffness(const ParticleStore& p, Index i, Index j,
                                                const double* s) const {
    constexpr double kProbe = 1e-12;
    Eigen::Matrix<double, 12, 12> k;
    for (int c = 0; c < 12; ++c) {
      std::array<double, kStride> probe;
      std::copy(s, s + kStride, probe.begin());
      Vec3 u[4] = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
      u[c / 3][c % 3] = kProbe;
      const BondLoads l = law_.advance(BondEnds{{p.position[i] + u[0], u[0], u[1], p.radius[i]},
                                                {p.position[j] + u[2], u[2], u[3], p.radius[j]}},
                                       1.0, probe.data());
      Eigen::Matrix<double, 12, 1> col;
      col << l.fa, l.ma, -l.fa, l.mb;
      k.col(c) = -col / kProbe;
    }
    return k;
  }

  Law law_;
  std::size_t modes_ = 0;
  double omega_max_ = 0.0;
  std::vector<std::uint8_t> broke_;
  std::vector<BondMeasure> measured_;
  BondLoadSums sums_;
};

}  // namespace pelletdem
