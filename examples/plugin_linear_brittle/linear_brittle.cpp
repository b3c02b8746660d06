// SPDX-License-Identifier: MIT
//
// Linear elastic–brittle spring: an example of a third-party bond model for pelletdem.
//   N = k (L − L0)   (tension > 0), loads on the particles: F_α = +N n, F_β = −N n,
//   n = (x_β − x_α)/L; the bond breaks when N ≥ F_t (tension) or −N ≥ F_c (compression).
// A central force carries no moment, so angular momentum is conserved exactly.
// Stability: one spring between lumped shares m/z of its particles, Δt ≤ 2/sqrt(k(z_α/m_α +
// z_β/m_β)).
#include <boost/dll/alias.hpp>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <pelletdem/bond_model.hpp>

extern const char pelletdem_schema_linear_brittle[];

namespace {

using pelletdem::BondStore;
using pelletdem::Vec3;

enum Slot : std::size_t { kLength = 0, kStretch = 1, kStride = 2 };

class LinearBrittle final : public pelletdem::BondModel {
 public:
  void configure(const nlohmann::json& p) override {
    k_ = p.at("stiffness").get<double>();
    tensile_ = p.at("tensile_force").get<double>();
    compressive_ = p.at("compressive_force").get<double>();
  }
  void initialize(const pelletdem::ParticleStore& p, BondStore& bonds, std::uint64_t) override {
    bonds.state.resize(bonds.size() * kStride);
    std::vector<double> z(p.size(), 0.0);
    for (std::size_t b = 0; b < bonds.size(); ++b) {
      bonds.state[b * kStride + kLength] =
          (p.position[bonds.second[b]] - p.position[bonds.first[b]]).norm();
      z[bonds.first[b]] += 1.0;
      z[bonds.second[b]] += 1.0;
    }
    for (std::size_t b = 0; b < bonds.size(); ++b) {
      const double lambda = k_ * (z[bonds.first[b]] / p.mass[bonds.first[b]] +
                                  z[bonds.second[b]] / p.mass[bonds.second[b]]);
      lambda_max_ = std::max(lambda_max_, lambda);
    }
  }
  void evaluate(const pelletdem::BondContext& ctx, BondStore& bonds,
                std::vector<pelletdem::BreakEvent>& breaks) override {
    const auto& p = ctx.particles;
    for (std::size_t b = 0; b < bonds.size(); ++b) {  // one call per step, the whole batch
      if (!bonds.intact[b]) continue;
      const Vec3 d = p.position[bonds.second[b]] - p.position[bonds.first[b]];
      const double length = d.norm();
      const Vec3 n = d / length;
      const double stretch = length - bonds.state[b * kStride + kLength];
      bonds.state[b * kStride + kStretch] = stretch;
      const double force = k_ * stretch;
      bonds.ratio_tension[b] = std::max(0.0, force / tensile_);
      bonds.ratio_compression[b] = std::max(0.0, -force / compressive_);
      bonds.ratio_shear[b] = 0.0;
      std::uint8_t modes = 0;
      if (force >= tensile_) modes |= pelletdem::kTension;
      if (-force >= compressive_) modes |= pelletdem::kCompression;
      if (modes != 0) {
        bonds.intact[b] = 0;
        breaks.push_back(pelletdem::BreakEvent{b, modes, force, -force, 0.0, tensile_, compressive_,
                                               std::numeric_limits<double>::infinity(),
                                               0.5 * force * force / k_});
        continue;
      }
      bonds.force_on_first[b] = force * n;
      bonds.force_on_second[b] = -force * n;
      bonds.torque_on_first[b] = Vec3::Zero();
      bonds.torque_on_second[b] = Vec3::Zero();
    }
  }
  double critical_timestep(const pelletdem::ParticleStore&, const BondStore&) const override {
    return lambda_max_ > 0.0 ? 2.0 / std::sqrt(lambda_max_)
                             : std::numeric_limits<double>::infinity();
  }
  double strain_energy(const BondStore& bonds) const override {
    double e = 0.0;
    for (std::size_t b = 0; b < bonds.size(); ++b) {
      const double s = bonds.state[b * kStride + kStretch];
      if (bonds.intact[b]) e += 0.5 * k_ * s * s;
    }
    return e;
  }

 private:
  double k_ = 0.0, tensile_ = 0.0, compressive_ = 0.0, lambda_max_ = 0.0;
};

pelletdem::PluginObject* make_linear_brittle() {
  return new LinearBrittle();
}

}  // namespace

PELLETDEM_PLUGIN_TABLE(pelletdem::PluginEntry{
    pelletdem::PluginKind::bond, "linear_brittle", "0.1.0",
    "Example: linear elastic-brittle central spring", pelletdem_schema_linear_brittle,
    &make_linear_brittle})
