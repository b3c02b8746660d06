// SPDX-License-Identifier: MIT
//
// Linear elastic–brittle spring: an example of a third-party bond model for pelletdem.
//   N = k (L − L0)   (tension > 0), loads on the particles: F_α = +N n, F_β = −N n,
//   n = (x_β − x_α)/L; the bond breaks when N ≥ F_t (tension) or −N ≥ F_c (compression).
// A central force carries no moment, so angular momentum is conserved exactly.
// The law is the whole plugin: pelletdem::BondLoop (pelletdem/bond_loop.hpp) runs it over
// every bond, records the breaks and derives the stable time step from its stiffness
// (one spring between lumped shares m/z of its particles: Δt ≤ 2/sqrt(k(z_α/m_α + z_β/m_β))).
#include <boost/dll/alias.hpp>
#include <nlohmann/json.hpp>
#include <pelletdem/bond_loop.hpp>

extern const char pelletdem_schema_linear_brittle[];

namespace {

using pelletdem::BondEnds;
using pelletdem::BondLoads;
using pelletdem::Vec3;

class LinearBrittleLaw {
 public:
  enum Slot : std::size_t { kLength = 0, kStretch = 1 };
  static constexpr std::size_t state_size = 2;

  void configure(const nlohmann::json& p) {
    k_ = p.at("stiffness").get<double>();
    tensile_ = p.at("tensile_force").get<double>();
    compressive_ = p.at("compressive_force").get<double>();
  }
  /// Both measures are forces, compared with the two force limits.
  std::vector<pelletdem::FailureMode> failure_modes() const {
    return {{"tension", "N"}, {"compression", "N"}};
  }
  void init(const BondEnds& e, pelletdem::KeyedRng&, double* s) const {
    s[kLength] = (e.b.x - e.a.x).norm();
    s[kStretch] = 0.0;
  }
  BondLoads advance(const BondEnds& e, double, double* s) const {
    const Vec3 d = e.b.x - e.a.x;
    const double length = d.norm();
    const Vec3 n = d / length;
    s[kStretch] = length - s[kLength];
    const double force = k_ * s[kStretch];
    return BondLoads{force * n, Vec3::Zero(), Vec3::Zero()};  // fa, ma, mb (the force on β is −fa)
  }
  void measure(const double* s, pelletdem::BondMeasure& m) const {
    const double force = k_ * s[kStretch];
    m.value[0] = std::max(0.0, force);
    m.limit[0] = tensile_;
    m.value[1] = std::max(0.0, -force);
    m.limit[1] = compressive_;
  }
  double energy(const double* s) const { return 0.5 * k_ * s[kStretch] * s[kStretch]; }

 private:
  double k_ = 0.0, tensile_ = 0.0, compressive_ = 0.0;
};

pelletdem::PluginObject* make_linear_brittle() {
  return new pelletdem::BondLoop<LinearBrittleLaw>();
}

}  // namespace

PELLETDEM_PLUGIN_TABLE(pelletdem::PluginEntry{
    pelletdem::PluginKind::bond, "linear_brittle", "0.2.0",
    "Example: linear elastic-brittle central spring", pelletdem_schema_linear_brittle,
    &make_linear_brittle})
