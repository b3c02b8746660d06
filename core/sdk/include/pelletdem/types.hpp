// SPDX-License-Identifier: MIT
#pragma once
/// Basic numeric types shared by the kernel and the plugins. SI units throughout.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace pelletdem {

using Vec3 = Eigen::Vector3d;
using Index = std::uint32_t;

/// A unit quaternion (w, x, y, z): the rotation from a sphere's frame at the start of the run to
/// its current frame (docs/theory.md §1.2). Plain doubles, so a column of them is stored as bytes.
struct Quaternion {
  double w = 1.0;
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace pelletdem
