// SPDX-License-Identifier: MIT
#pragma once
/// Basic numeric types shared by the kernel and the plugins. SI units throughout.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

namespace pelletdem {

using Vec3 = Eigen::Vector3d;
using Index = std::uint32_t;

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace pelletdem
