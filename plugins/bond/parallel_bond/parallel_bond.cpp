// SPDX-License-Identifier: MIT
//
// Parallel bond: Potyondy, D.O. & Cundall, P.A. (2004), "A bonded-particle model for
// rock", Int. J. Rock Mech. Min. Sci. 41:1329–1364; pelletdem docs/theory.md §4.1.
//
// Geometry: R̄ = λ̄ min(R_A, R_B), A = πR̄², I = πR̄⁴/4, J = πR̄⁴/2; stiffness per unit area
// k̄_n, k̄_s (Pa/m), given, or beam-equivalent k̄_n = E_b/L0, k̄_s = G_b/L0. Contact point
// x_c = x_A + (R_A + g/2) n in the middle of the gap g = d − R_A − R_B, n from A to B.
//
// Per step, with V the velocity of B relative to A at x_c and Δθ = (ω_B − ω_A)Δt, after
// turning the stored shear force and bending moment with the contact plane (swing of n and
// mean twist, as the beam frame of docs/theory.md §3.3):
//   N ← N + k̄_n A ΔU_n   (tension > 0)     F_s ← F_s − k̄_s A ΔU_s
//   M_t ← M_t − k̄_s J Δθ_n                  M_b ← M_b − k̄_n I Δθ_s
//   loads on B: F_B = −N n + F_s,  M_B = M_t n + M_b + (x_c − x_B) × F_B
//   loads on A: F_A = −F_B,         M_A = −(M_t n + M_b) + (x_c − x_A) × F_A
// Failure: σ = N/A + |M_b| R̄/I ≥ σ̄_c (tension flag), τ = |F_s|/A + |M_t| R̄/J ≥ τ̄_c (shear
// flag); no compressive failure (PC2004). Strengths per bond from Eqs. 17–19 style draws.
#include <boost/dll/alias.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <pelletdem/bond_loop.hpp>
#include <pelletdem/error.hpp>

extern const char pelletdem_schema_parallel_bond[];

namespace pelletdem::parallel_bond {
namespace {

enum Slot : std::size_t {
  kNormal = 0,  // contact normal of the previous step (3)
  kN = 3,       // normal force, tension > 0
  kFs = 4,      // shear force on B (3, global)
  kMt = 7,      // twisting moment on B about n
  kMb = 8,      // bending moment on B (3, global)
  kRadius = 11,
  kKn = 12,  // normal stiffness per area, Pa/m
  kKs = 13,  // shear stiffness per area, Pa/m
  kLimitT = 14,
  kLimitS = 15,
  kStride = 16
};

struct Parameters {
  bool beam_equivalent = false;
  double kn = 0.0, ks = 0.0;  // Pa/m
  double youngs = 0.0, poisson = 0.0;
  double radius_multiplier = 1.0;
  double tensile = 35e6, shear = 15e6, tensile_cov = 0.8, shear_cov = 0.8;
  StrengthTruncation truncation = StrengthTruncation::reject;
  bool breakage = true;
};

Vec3 swing(const Vec3& v, const Vec3& from, const Vec3& to) {
  const Vec3 a = from.cross(to);
  return from.dot(to) * v + a.cross(v) + a * (a.dot(v) / (1.0 + from.dot(to)));
}

Vec3 twist(const Vec3& v, const Vec3& k, double angle) {
  if (angle == 0.0) return v;
  const double c = std::cos(angle), s = std::sin(angle);
  return v * c + k.cross(v) * s + k * (k.dot(v) * (1.0 - c));
}

struct Section {
  double area, inertia, polar;
};

Section section(double r) {
  return {kPi * r * r, 0.25 * kPi * r * r * r * r, 0.5 * kPi * r * r * r * r};
}

/// Loads on A and B (force, moment) of one bond; updates its state from the step's kinematics.
BondLoads advance(double* s, const Vec3& xa, double ra, const Vec3& va, const Vec3& wa,
                  const Vec3& xb, double rb, const Vec3& vb, const Vec3& wb, double dt) {
  const Vec3 d = xb - xa;
  const double length = d.norm();
  const Vec3 n = d / length;
  const Vec3 n_prev(s[kNormal], s[kNormal + 1], s[kNormal + 2]);
  const double psi = 0.5 * (wa + wb).dot(n) * dt;
  const auto carry = [&](std::size_t at) {
    Vec3 v = twist(swing(Vec3(s[at], s[at + 1], s[at + 2]), n_prev, n), n, psi);
    v -= v.dot(n) * n;
    return v;
  };
  Vec3 fs = carry(kFs), mb = carry(kMb);
  const Section sec = section(s[kRadius]);
  // Relative motion at the contact point, with lever arms at mid-step positions (x − ½Δt v½):
  // the increment dt·v½ spans the step, so end-of-step arms would make a rigid rotation
  // look like shear at second order.
  const Vec3 xa_mid = xa - 0.5 * dt * va, xb_mid = xb - 0.5 * dt * vb;
  const Vec3 n_mid = (xb_mid - xa_mid).normalized();
  const double gap_mid = (xb_mid - xa_mid).norm() - ra - rb;
  const Vec3 xc_mid = xa_mid + (ra + 0.5 * gap_mid) * n_mid;
  const Vec3 dU = ((vb + wb.cross(xc_mid - xb_mid)) - (va + wa.cross(xc_mid - xa_mid))) * dt;
  const double gap = length - ra - rb;
  const Vec3 xc = xa + (ra + 0.5 * gap) * n;
  const double dUn = dU.dot(n);
  const Vec3 dUs = dU - dUn * n;
  const Vec3 dth = (wb - wa) * dt;
  const double dthn = dth.dot(n);
  const Vec3 dths = dth - dthn * n;
  s[kN] += s[kKn] * sec.area * dUn;
  fs -= s[kKs] * sec.area * dUs;
  s[kMt] -= s[kKs] * sec.polar * dthn;
  mb -= s[kKn] * sec.inertia * dths;
  for (int a = 0; a < 3; ++a) {
    s[kNormal + a] = n[a];
    s[kFs + a] = fs[a];
    s[kMb + a] = mb[a];
  }
  BondLoads l;
  const Vec3 fb = -s[kN] * n + fs;  // on β; the store keeps fa = −fb
  l.fa = -fb;
  const Vec3 moment = s[kMt] * n + mb;
  l.mb = moment + (xc - xb).cross(fb);
  l.ma = -moment + (xc - xa).cross(l.fa);
  return l;
}

struct Stress {
  double sigma, tau;
};

Stress stresses(const double* s) {
  const Section sec = section(s[kRadius]);
  const double r = s[kRadius];
  const double mb = std::sqrt(s[kMb] * s[kMb] + s[kMb + 1] * s[kMb + 1] + s[kMb + 2] * s[kMb + 2]);
  const double fs = std::sqrt(s[kFs] * s[kFs] + s[kFs + 1] * s[kFs + 1] + s[kFs + 2] * s[kFs + 2]);
  return {s[kN] / sec.area + mb * r / sec.inertia,
          fs / sec.area + std::abs(s[kMt]) * r / sec.polar};
}

double stored_energy(const double* s) {
  const Section sec = section(s[kRadius]);
  const Vec3 fs(s[kFs], s[kFs + 1], s[kFs + 2]), mb(s[kMb], s[kMb + 1], s[kMb + 2]);
  return 0.5 * (s[kN] * s[kN] / (s[kKn] * sec.area) + fs.squaredNorm() / (s[kKs] * sec.area) +
                s[kMt] * s[kMt] / (s[kKs] * sec.polar) + mb.squaredNorm() / (s[kKn] * sec.inertia));
}

/// The parallel-bond law of one bond (the loop is pelletdem/bond_loop.hpp).
class ParallelBondLaw {
 public:
  static constexpr std::size_t state_size = kStride;

  void configure(const nlohmann::json& j) {
    const bool given = j.contains("normal_stiffness") || j.contains("shear_stiffness");
    const bool beam = j.contains("youngs_modulus") || j.contains("poisson_ratio");
    if (given == beam) {
      throw InputError(
          "/normal_stiffness",
          "give normal_stiffness and shear_stiffness, or youngs_modulus and poisson_ratio");
    }
    if (given && !(j.contains("normal_stiffness") && j.contains("shear_stiffness"))) {
      throw InputError(j.contains("normal_stiffness") ? "/shear_stiffness" : "/normal_stiffness",
                       "is required");
    }
    if (beam && !(j.contains("youngs_modulus") && j.contains("poisson_ratio"))) {
      throw InputError(j.contains("youngs_modulus") ? "/poisson_ratio" : "/youngs_modulus",
                       "is required");
    }
    p_.beam_equivalent = beam;
    if (given) {
      p_.kn = j["normal_stiffness"].get<double>();
      p_.ks = j["shear_stiffness"].get<double>();
    } else {
      p_.youngs = j["youngs_modulus"].get<double>();
      p_.poisson = j["poisson_ratio"].get<double>();
    }
    p_.radius_multiplier = j.at("radius_multiplier").get<double>();
    p_.tensile = j.at("tensile_strength").get<double>();
    p_.shear = j.at("shear_strength").get<double>();
    p_.tensile_cov = j.at("tensile_cov").get<double>();
    p_.shear_cov = j.at("shear_cov").get<double>();
    p_.truncation = j.at("strength_truncation") == "clamp" ? StrengthTruncation::clamp
                                                           : StrengthTruncation::reject;
    p_.breakage = j.at("breakage").get<bool>();
  }

  /// Tension: σ = N/A + |M_b| R̄/I; shear: τ = |F_s|/A + |M_t| R̄/J (no compressive failure).
  std::vector<FailureMode> failure_modes() const { return {{"tension", "Pa"}, {"shear", "Pa"}}; }
  bool breakage() const { return p_.breakage; }

  void init(const BondEnds& e, KeyedRng& rng, double* s) const {
    const Vec3 d = e.b.x - e.a.x;
    const double length = d.norm();
    for (int a = 0; a < 3; ++a) s[kNormal + a] = d[a] / length;
    s[kRadius] = p_.radius_multiplier * std::min(e.a.radius, e.b.radius);
    s[kKn] = p_.beam_equivalent ? p_.youngs / length : p_.kn;
    s[kKs] = p_.beam_equivalent ? p_.youngs / (2.0 * (1.0 + p_.poisson)) / length : p_.ks;
    s[kLimitT] = draw_strength(rng, p_.tensile, p_.tensile_cov, p_.truncation);
    s[kLimitS] = draw_strength(rng, p_.shear, p_.shear_cov, p_.truncation);
  }

  BondLoads advance(const BondEnds& e, double dt, double* s) const {
    return pelletdem::parallel_bond::advance(s, e.a.x, e.a.radius, e.a.v, e.a.w, e.b.x, e.b.radius,
                                             e.b.v, e.b.w, dt);
  }

  void measure(const double* s, BondMeasure& m) const {
    const Stress st = stresses(s);
    m.value[0] = st.sigma;
    m.limit[0] = s[kLimitT];
    m.value[1] = st.tau;
    m.limit[1] = s[kLimitS];
  }

  double energy(const double* s) const { return stored_energy(s); }

 private:
  Parameters p_;
};

PluginObject* make_parallel_bond() {
  return new BondLoop<ParallelBondLaw>();
}

}  // namespace
}  // namespace pelletdem::parallel_bond

PELLETDEM_PLUGIN_TABLE(pelletdem::PluginEntry{
    pelletdem::PluginKind::bond, "parallel_bond", "1.0.0",
    "Potyondy-Cundall (2004) parallel bond: stiffness per area, tensile and shear strength",
    pelletdem_schema_parallel_bond, &pelletdem::parallel_bond::make_parallel_bond})
