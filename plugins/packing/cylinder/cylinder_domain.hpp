// SPDX-License-Identifier: MIT
#pragma once
/// The packing domain: a solid cylinder with axis z through x = y = 0, radius R_c,
/// 0 <= z <= H (docs/theory.md §0 pellet frame). Admissible centre region of a sphere of
/// radius r: rho <= R_c - r, r <= z <= H - r. SI units.
#include <cmath>
#include <limits>
#include <pelletdem/types.hpp>

namespace pelletdem::cylinder_packing {

/// Relative inward margin of the projections, a few ulps, so the floating-point
/// containment test rho + r <= R_c holds without tolerance.
inline constexpr double kWallMargin = 8.0 * std::numeric_limits<double>::epsilon();
/// Relative gap kept between spheres: d_ij >= (r_i + r_j)(1 + kPairMargin) (docs/theory.md §5.3
/// step 4).
inline constexpr double kPairMargin = 1e-9;

struct CylinderDomain {
  double radius = 3e-3;   ///< R_c, m
  double length = 20e-3;  ///< H, m

  double volume() const { return kPi * radius * radius * length; }

  /// Largest admissible axial distance of the centre of a sphere of radius r.
  double max_rho(double r) const { return radius - r - kWallMargin * radius; }
  double min_z(double r) const { return r + kWallMargin * length; }
  double max_z(double r) const { return length - r - kWallMargin * length; }

  /// Moves a centre to the nearest point of the admissible region of a sphere of radius r.
  void project(Vec3& x, double r) const {
    const double rho_max = max_rho(r);
    const double rho2 = x.x() * x.x() + x.y() * x.y();
    if (rho2 > rho_max * rho_max) {
      const double f = rho_max / std::sqrt(rho2);
      x.x() *= f;
      x.y() *= f;
    }
    x.z() = std::fmin(std::fmax(x.z(), min_z(r)), max_z(r));
  }

  /// Exact containment test (no tolerance).
  bool contains(const Vec3& x, double r) const {
    return std::sqrt(x.x() * x.x() + x.y() * x.y()) + r <= radius && x.z() - r >= 0.0 &&
           x.z() + r <= length;
  }
};

/// Sphere volume (4/3)·pi·r^3.
inline double sphere_volume(double r) {
  return 4.0 / 3.0 * kPi * r * r * r;
}

}  // namespace pelletdem::cylinder_packing
