// SPDX-License-Identifier: MIT
//
// Hertz–Mindlin (no slip) contact, as documented for EDEM (DEM Solutions /
// Altair, "Hertz-Mindlin (no slip)"), following Mindlin (1949) and Tsuji,
// Tanaka & Ishida (1992); pelletdem docs/theory.md §2.
//
//   1/E* = (1−ν_i²)/E_i + (1−ν_j²)/E_j        1/R* = 1/r_i + 1/r_j
//   1/G* = 2(2−ν_i)(1+ν_i)/E_i + 2(2−ν_j)(1+ν_j)/E_j        1/m* = 1/m_i + 1/m_j
//   β    = ln e / sqrt(ln² e + π²)
//
// Normal (δ_n = r_i + r_j − d > 0, v_n = v_c·n > 0 while approaching):
//   F_n = (4/3) E* sqrt(R*) δ_n^{3/2} + c_n v_n,   S_n = 2 E* sqrt(R* δ_n),
//   c_n = −2 sqrt(5/6) β sqrt(S_n m*)            (load on j: +F_n n; on i: −F_n n)
//
// Tangential (history δ_t, re-projected on the tangent plane keeping its length):
//   δ_t += v_t Δt,  S_t = 8 G* sqrt(R* δ_n),  F_s = −S_t δ_t,  F_d = −c_t v_t,
//   c_t = −2 sqrt(5/6) β sqrt(S_t m*);  if |F_s| > μ_s max(F_n, 0): δ_t scaled
//   back to the cap, F_d = 0 (sliding).                         F_t = F_s + F_d (on i)
//
// Rolling friction (docs/theory.md §2.4):
//   CDT (EDEM standard, default): τ_i = −μ_r F_n R_i ŵ_i with each particle's own
//     ω and lever arm R_i = r_i − δ_n/2. Limit (optional): the sum over all of a
//     particle's contacts is scaled so |Σ τ_i| ≤ I_i|ω_i|/Δt (stops, never reverses).
//   EPSD (Ai, Chen, Rotter & Ooi 2011, Powder Technol. 206:269–282, "type C"):
//     k_r = 2.25 S_n μ_r² R_r²,  M_k ← proj(M_k) − k_r Δθ_r,  |M_k| ≤ μ_r R_r F_n,
//     M_d = −η_r 2 sqrt(I_r k_r) ω_rel,t while not fully mobilised.
//
// Plates: R* = r_i, m* = m_i, the wall's E and ν enter E*, G*; v_c subtracts the
// wall velocity.
//
// The sphere–sphere and the wall contacts go through the vectorised kernels of pair_kernel.cpp
// and wall_kernel.cpp, which equal the scalar law of contact_law.hpp bit for bit; the EPSD
// moments are added after them with the scalar law.
#include "hertz_mindlin.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <pelletdem/bond_stability.hpp>

#include "contact_law.hpp"
#include "pair_kernel.hpp"
#include "step_limit_kernel.hpp"
#include "wall_kernel.hpp"

namespace pelletdem::hertz_mindlin {
namespace {

// Fixed-size chunks of the contact kernels (pairs, walls, step limits): each contact writes only
// its own slots and every kernel variant computes the same IEEE operations, so neither the split
// nor the thread count changes a result.
constexpr std::size_t kPairChunk = 1024;

/// Calls range(begin, end) for the fixed chunks of [0, n), spread over the OpenMP threads.
template <class Range>
void for_each_pair_chunk(std::size_t n, const Range& range) {
  const auto chunks = static_cast<std::ptrdiff_t>((n + kPairChunk - 1) / kPairChunk);
#pragma omp parallel for schedule(static) if (chunks > 1)
  for (std::ptrdiff_t c = 0; c < chunks; ++c) {
    const auto begin = static_cast<std::size_t>(c) * kPairChunk;
    range(begin, std::min(begin + kPairChunk, n));
  }
}

double beta_from_restitution(double e) {
  const double l = std::log(e);
  return l / std::sqrt(l * l + kPi * kPi);
}

/// EPSD rolling torque on the first body; updates the rolling spring.
Vec3 epsd_torque(double mu_r, double f_n, double s_n, double r_roll, double i_roll, const Vec3& n,
                 const Vec3& w_rel, double dt, double eta, Vec3& moment) {
  const double k_r = 2.25 * s_n * mu_r * mu_r * r_roll * r_roll;
  Vec3 w_t = w_rel - w_rel.dot(n) * n;
  moment = reproject(moment, n) - k_r * dt * w_t;
  const double m_max = mu_r * r_roll * std::max(f_n, 0.0);
  const double m_norm = moment.norm();
  if (m_norm >= m_max) {
    moment *= (m_norm > 0.0 ? m_max / m_norm : 0.0);
    return moment;  // fully mobilised: no damping
  }
  const double c_r = eta * 2.0 * std::sqrt(i_roll * k_r);
  return moment - c_r * w_t;
}

PairConstants pair_constants(const Material& a, const Material& b,
                             const InteractionProperties& ip) {
  PairConstants c;
  c.e_star = 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                    (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
  c.g_star = 1.0 / (2.0 * (2.0 - a.poisson_ratio) * (1.0 + a.poisson_ratio) / a.youngs_modulus +
                    2.0 * (2.0 - b.poisson_ratio) * (1.0 + b.poisson_ratio) / b.youngs_modulus);
  c.beta = beta_from_restitution(ip.restitution);
  c.mu_s = ip.friction;
  c.mu_r = ip.rolling_friction;
  return c;
}

}  // namespace

void HertzMindlin::configure(const nlohmann::json& params) {
  params_.rolling = params.at("rolling_model").get<std::string>() == "epsd" ? RollingModel::epsd
                                                                            : RollingModel::cdt;
  params_.clip_attractive_normal = params.at("clip_attractive_normal").get<bool>();
  params_.limit_rolling_torque = params.at("limit_rolling_torque").get<bool>();
  params_.rolling_damping_ratio = params.at("rolling_damping_ratio").get<double>();
}

void HertzMindlin::prepare(const MaterialTable& materials) {
  n_materials_ = materials.size();
  table_.assign(n_materials_ * n_materials_, PairConstants{});
  for (Index a = 0; a < n_materials_; ++a) {
    for (Index b = 0; b < n_materials_; ++b) {
      if (materials.has_interaction(a, b)) {
        table_[a * n_materials_ + b] =
            pair_constants(materials[a], materials[b], materials.interaction(a, b));
      }
    }
  }
  const auto column = [&](double PairConstants::*field) {
    std::vector<double> out;
    for (const PairConstants& c : table_) out.push_back(c.*field);
    return out;
  };
  e_star_ = column(&PairConstants::e_star);
  g_star_ = column(&PairConstants::g_star);
  beta_ = column(&PairConstants::beta);
  mu_s_ = column(&PairConstants::mu_s);
  mu_r_ = column(&PairConstants::mu_r);
}

void HertzMindlin::evaluate(const ContactContext& ctx, PairContactBatch& pairs,
                            WallContactBatch& walls) {
  evaluate_pairs(ctx, pairs);
  evaluate_walls(ctx, walls);
  if (params_.rolling == RollingModel::cdt) apply_cdt(ctx, pairs, walls);
}

void HertzMindlin::apply_cdt(const ContactContext& ctx, PairContactBatch& pairs,
                             WallContactBatch& walls) {
  const ParticleStore& p = ctx.particles;
  const std::size_t n = p.size();
  const bool limit = params_.limit_rolling_torque && ctx.step_dt > 0.0;
  cdt_spin_.resize(n);
  cdt_scale_.resize(n);
  if (cdt_demand_.size() != n) cdt_demand_.assign(n, 0.0);  // all zero between calls
  // Σ μ_r F_n R over each particle's contacts, N·m: serial, a fixed summation order.
  const auto add_demand = [&] {
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      cdt_demand_[pairs.first[k]] += cdt_first_[k];
      cdt_demand_[pairs.second[k]] += cdt_second_[k];
    }
    for (std::size_t k = 0; k < walls.size(); ++k) cdt_demand_[walls.particle[k]] += cdt_wall_[k];
  };
  // Per-particle scale: the torques of all contacts together stop a rotation at most.
  const auto scale_of = [&](std::size_t i) {
    const double stop = p.inertia[i] * cdt_spin_[i] / ctx.step_dt;
    return cdt_demand_[i] > stop ? stop / cdt_demand_[i] : 1.0;
  };
  // |ω| and the scale are read for the contacts' particles only. With few contacts a particle
  // (a bonded pellet: its bonded pairs are no contacts) they are formed for those alone, in
  // passes over the contacts; with many (a bed), over all particles in parallel. The same values
  // either way.
  if (8 * (2 * pairs.size() + walls.size()) < n) {
    const auto each_particle = [&](const auto& f) {
      for (std::size_t k = 0; k < pairs.size(); ++k) {
        f(pairs.first[k]);
        f(pairs.second[k]);
      }
      for (std::size_t k = 0; k < walls.size(); ++k) f(walls.particle[k]);
    };
    each_particle([&](Index i) { cdt_spin_[i] = p.angular_velocity[i].norm(); });
    if (limit) {
      add_demand();
      each_particle([&](Index i) { cdt_scale_[i] = scale_of(i); });
      each_particle([&](Index i) { cdt_demand_[i] = 0.0; });
    } else {
      each_particle([&](Index i) { cdt_scale_[i] = 1.0; });
    }
  } else {
    const auto count = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static) if (count > 4096)
    for (std::ptrdiff_t ii = 0; ii < count; ++ii) {
      const auto i = static_cast<std::size_t>(ii);
      cdt_spin_[i] = p.angular_velocity[i].norm();
      cdt_scale_[i] = 1.0;
    }
    if (limit) {
      add_demand();
#pragma omp parallel for schedule(static) if (count > 4096)
      for (std::ptrdiff_t ii = 0; ii < count; ++ii) {
        const auto i = static_cast<std::size_t>(ii);
        cdt_scale_[i] = scale_of(i);
        cdt_demand_[i] = 0.0;
      }
    }
  }
  if (pairs.size() > 0) add_cdt_pairs(ctx, pairs);
  for (std::size_t k = 0; k < walls.size(); ++k) {
    const Index i = walls.particle[k];
    walls.torque_on_particle[k] +=
        cdt_torque(p.angular_velocity[i], cdt_spin_[i], cdt_wall_[k], cdt_scale_[i]);
  }
}

void HertzMindlin::add_cdt_pairs(const ContactContext& ctx, PairContactBatch& pairs) {
  const ParticleStore& p = ctx.particles;
  const CdtKernelArgs args{pairs.first.data(),
                           pairs.second.data(),
                           p.angular_velocity.data()->data(),
                           cdt_spin_.data(),
                           cdt_scale_.data(),
                           cdt_first_.data(),
                           cdt_second_.data(),
                           pairs.torque_on_first.data()->data(),
                           pairs.torque_on_second.data()->data()};
  for_each_pair_chunk(pairs.size(), [&](std::size_t begin, std::size_t end) {
    add_cdt_range(isa_, args, begin, end);
  });
}

void HertzMindlin::evaluate_pairs(const ContactContext& ctx, PairContactBatch& b) {
  const ParticleStore& p = ctx.particles;
  const std::size_t n = b.size();
  // The kernel writes every output slot, so they are sized, not zeroed.
  b.force_on_first.resize(n);
  b.torque_on_first.resize(n);
  b.torque_on_second.resize(n);
  normal_force_.resize(n);
  cdt_first_.resize(n);
  cdt_second_.resize(n);
  if (n == 0) return;  // no arrays to point into (never allocated before the first contact)
  PairKernelArgs args{b.first.data(),
                      b.second.data(),
                      b.normal.data()->data(),
                      b.overlap.data(),
                      b.tangential_spring.data()->data(),
                      p.velocity.data()->data(),
                      p.angular_velocity.data()->data(),
                      p.radius.data(),
                      p.mass.data(),
                      p.material.data(),
                      n_materials_,
                      e_star_.data(),
                      g_star_.data(),
                      beta_.data(),
                      mu_s_.data(),
                      mu_r_.data(),
                      ctx.dt,
                      params_.clip_attractive_normal,
                      b.force_on_first.data()->data(),
                      b.torque_on_first.data()->data(),
                      b.torque_on_second.data()->data(),
                      normal_force_.data(),
                      cdt_first_.data(),
                      cdt_second_.data()};
  // All particles of one material (a pellet, a bed): one material pair, its constants read once.
  if (!p.material.empty()) {
    const auto [lowest, highest] = std::minmax_element(p.material.begin(), p.material.end());
    args.uniform = *lowest == *highest;
    args.uniform_pair = static_cast<std::size_t>(*lowest) * n_materials_ + *lowest;
  }
  for_each_pair_chunk(
      n, [&](std::size_t begin, std::size_t end) { evaluate_pair_range(isa_, args, begin, end); });
  if (params_.rolling == RollingModel::epsd) add_epsd_pairs(ctx, b);
}

void HertzMindlin::add_epsd_pairs(const ContactContext& ctx, PairContactBatch& b) {
  const ParticleStore& p = ctx.particles;
  const auto count = static_cast<std::ptrdiff_t>(b.size());
#pragma omp parallel for schedule(static) if (count > 64)
  for (std::ptrdiff_t kk = 0; kk < count; ++kk) {
    const auto k = static_cast<std::size_t>(kk);
    const Index i = b.first[k];
    const Index j = b.second[k];
    const PairConstants& c = constants(p.material[i], p.material[j]);
    if (!(c.mu_r > 0.0)) continue;
    const Vec3& n = b.normal[k];
    const double r_roll = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);  // R*
    const double s_n = 2.0 * c.e_star * std::sqrt(r_roll * b.overlap[k]);  // as in the kernel
    const double i_roll = 1.0 / (1.0 / (p.inertia[i] + p.mass[i] * p.radius[i] * p.radius[i]) +
                                 1.0 / (p.inertia[j] + p.mass[j] * p.radius[j] * p.radius[j]));
    const Vec3 m = epsd_torque(c.mu_r, normal_force_[k], s_n, r_roll, i_roll, n,
                               p.angular_velocity[i] - p.angular_velocity[j], ctx.dt,
                               params_.rolling_damping_ratio, b.rolling_spring[k]);
    b.torque_on_first[k] += m;
    b.torque_on_second[k] -= m;
  }
}

void HertzMindlin::evaluate_walls(const ContactContext& ctx, WallContactBatch& b) {
  const ParticleStore& p = ctx.particles;
  const std::size_t n = b.size();
  // The kernel writes every output slot, so they are sized, not zeroed; the springs come filled
  // by the gather (a new one would start at zero).
  b.force_on_particle.resize(n);
  b.torque_on_particle.resize(n);
  b.tangential_spring.resize(n, Vec3::Zero());
  b.rolling_spring.resize(n, Vec3::Zero());
  cdt_wall_.resize(n);
  wall_normal_force_.resize(n);
  if (n == 0) return;  // no arrays to point into
  const WallKernelArgs args{b.particle.data(),
                            b.wall.data(),
                            b.normal.data()->data(),
                            b.overlap.data(),
                            b.wall_velocity.data()->data(),
                            b.tangential_spring.data()->data(),
                            p.velocity.data()->data(),
                            p.angular_velocity.data()->data(),
                            p.radius.data(),
                            p.mass.data(),
                            p.material.data(),
                            ctx.wall_material.data(),
                            n_materials_,
                            e_star_.data(),
                            g_star_.data(),
                            beta_.data(),
                            mu_s_.data(),
                            mu_r_.data(),
                            ctx.dt,
                            params_.clip_attractive_normal,
                            b.force_on_particle.data()->data(),
                            b.torque_on_particle.data()->data(),
                            wall_normal_force_.data(),
                            cdt_wall_.data()};
  for_each_pair_chunk(
      n, [&](std::size_t begin, std::size_t end) { evaluate_wall_range(isa_, args, begin, end); });
  if (params_.rolling == RollingModel::epsd) add_epsd_walls(ctx, b);
}

void HertzMindlin::add_epsd_walls(const ContactContext& ctx, WallContactBatch& b) {
  const ParticleStore& p = ctx.particles;
  const auto count = static_cast<std::ptrdiff_t>(b.size());
#pragma omp parallel for schedule(static) if (count > 64)
  for (std::ptrdiff_t kk = 0; kk < count; ++kk) {
    const auto k = static_cast<std::size_t>(kk);
    const Index i = b.particle[k];
    const PairConstants& c = constants(p.material[i], ctx.wall_material[b.wall[k]]);
    if (!(c.mu_r > 0.0)) continue;
    const double s_n = 2.0 * c.e_star * std::sqrt(p.radius[i] * b.overlap[k]);  // as in the kernel
    b.torque_on_particle[k] += epsd_torque(c.mu_r, wall_normal_force_[k], s_n, p.radius[i],
                                           p.inertia[i] + p.mass[i] * p.radius[i] * p.radius[i],
                                           b.normal[k], p.angular_velocity[i], ctx.dt,
                                           params_.rolling_damping_ratio, b.rolling_spring[k]);
  }
}

double HertzMindlin::critical_timestep(const ContactContext& ctx, const PairContactBatch& pairs,
                                       const WallContactBatch& walls) const {
  const ParticleStore& p = ctx.particles;
  // With mass shares n_i (docs/theory.md §1.3) each particle enters with m_i/n_i and I_i/n_i.
  const auto share = [&](Index i) { return ctx.mass_shares ? (*ctx.mass_shares)[i] : 1.0; };
  double bound = std::numeric_limits<double>::infinity();
  const std::size_t n = pairs.size();
  if (n > 0) {
    // Each contact's limit through the vectorised kernel, then the smallest in batch order.
    step_limits_.resize(n);
    const StepLimitKernelArgs args{pairs.first.data(),
                                   pairs.second.data(),
                                   pairs.overlap.data(),
                                   p.radius.data(),
                                   p.mass.data(),
                                   p.inertia.data(),
                                   ctx.mass_shares ? ctx.mass_shares->data() : nullptr,
                                   p.material.data(),
                                   n_materials_,
                                   e_star_.data(),
                                   g_star_.data(),
                                   beta_.data(),
                                   mu_s_.data(),
                                   step_limits_.data()};
    for_each_pair_chunk(
        n, [&](std::size_t begin, std::size_t end) { step_limit_range(isa_, args, begin, end); });
    for (const double limit : step_limits_) bound = std::min(bound, limit);
  }
  for (std::size_t k = 0; k < walls.size(); ++k) {
    const Index i = walls.particle[k];
    const double l = p.radius[i] - 0.5 * walls.overlap[k];
    const double inv_m = share(i) / p.mass[i];
    bound = std::min(bound,
                     contact_step_limit(constants(p.material[i], ctx.wall_material[walls.wall[k]]),
                                        p.radius[i] * walls.overlap[k], inv_m,
                                        inv_m + share(i) * l * l / p.inertia[i]));
  }
  return bound;
}

}  // namespace pelletdem::hertz_mindlin
