// SPDX-License-Identifier: MIT
#pragma once
/// The Hertz–Mindlin normal and tangential law of one contact, scalar (equations at the top of
/// hertz_mindlin.cpp; docs/theory.md §2). The tests hold the vectorised pair and wall kernels
/// (kernel_law.hpp) to it bit for bit; the EPSD rolling path uses its helpers.
#include <algorithm>
#include <cmath>

#include "hertz_mindlin.hpp"

namespace pelletdem::hertz_mindlin {

inline const double kSqrt56 = std::sqrt(5.0 / 6.0);

/// Keeps the spring in the plane normal to n and its length unchanged (docs/theory.md §2.3 step 1).
inline Vec3 reproject(const Vec3& spring, const Vec3& n) {
  const double len2 = spring.squaredNorm();
  if (len2 == 0.0) return spring;
  Vec3 s = spring - spring.dot(n) * n;
  const double s2 = s.squaredNorm();
  if (s2 == 0.0) return Vec3::Zero();
  return s * std::sqrt(len2 / s2);
}

/// Everything the normal and tangential parts share for one contact.
struct Kinematics {
  Vec3 n;        // unit normal from the first body to the second
  double delta;  // overlap
  double r_eff;  // R*
  double m_eff;  // m*
  Vec3 v_c;      // relative velocity of the first body w.r.t. the second at the contact point
};

struct Loads {
  Vec3 force_on_first;  // N
  double f_n;           // scalar normal force (repulsive positive)
  double s_n;           // tangent normal stiffness
};

/// Normal and tangential force on the first body; updates the tangential spring.
inline Loads normal_and_tangential(const Kinematics& k, const PairConstants& c,
                                   bool clip_attractive_normal, double dt, Vec3& spring) {
  const double sqrt_rd = std::sqrt(k.r_eff * k.delta);
  const double s_n = 2.0 * c.e_star * sqrt_rd;
  const double v_n = k.v_c.dot(k.n);
  const double c_n = -2.0 * kSqrt56 * c.beta * std::sqrt(s_n * k.m_eff);
  double f_n = (2.0 / 3.0) * s_n * k.delta + c_n * v_n;
  if (clip_attractive_normal) f_n = std::max(f_n, 0.0);

  const Vec3 v_t = k.v_c - v_n * k.n;
  spring = reproject(spring, k.n) + v_t * dt;
  const double s_t = 8.0 * c.g_star * sqrt_rd;
  Vec3 f_s = -s_t * spring;
  Vec3 f_d = (2.0 * kSqrt56 * c.beta * std::sqrt(s_t * k.m_eff)) * v_t;  // −c_t v_t
  const double cap = c.mu_s * std::max(f_n, 0.0);
  const double f_s_norm = f_s.norm();
  if (f_s_norm > cap || cap == 0.0) {  // no friction (μ_s = 0 or F_n ≤ 0): no tangential load
    spring *= (f_s_norm > 0.0 ? cap / f_s_norm : 0.0);
    f_s = -s_t * spring;
    f_d.setZero();
  }
  return Loads{-f_n * k.n + f_s + f_d, f_n, s_n};
}

/// CDT rolling torque magnitude on one side of a contact, μ_r max(F_n, 0) R (before the limit).
inline double cdt_magnitude(double mu_r, double f_n, double lever) {
  return mu_r * std::max(f_n, 0.0) * lever;
}

/// CDT rolling torque of one contact side, −(m s/|ω|) ω for magnitude m, limit scale s and the
/// particle's spin |ω|; zero while |ω| < 1e-12 or m = 0 (add_cdt_range is its vectorised twin).
inline Vec3 cdt_torque(const Vec3& w, double spin, double magnitude, double scale) {
  if (spin < 1e-12 || magnitude == 0.0) return Vec3::Zero();
  return (-magnitude * scale / spin) * w;
}

}  // namespace pelletdem::hertz_mindlin
