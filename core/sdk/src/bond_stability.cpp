// SPDX-License-Identifier: MIT
#include "pelletdem/bond_stability.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

namespace pelletdem {

std::vector<double> bonds_per_particle(const ParticleStore& p, const BondStore& bonds) {
  std::vector<double> z(p.size(), 0.0);
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    z[bonds.first[b]] += 1.0;
    z[bonds.second[b]] += 1.0;
  }
  return z;
}

double bond_eigenvalue_bound(const Eigen::Matrix<double, 12, 12>& k, const ParticleStore& p,
                             Index a, Index b, const std::vector<double>& z) {
  Eigen::Matrix<double, 12, 1> w;
  w << Vec3::Constant(std::sqrt(z[a] / p.mass[a])), Vec3::Constant(std::sqrt(z[a] / p.inertia[a])),
      Vec3::Constant(std::sqrt(z[b] / p.mass[b])), Vec3::Constant(std::sqrt(z[b] / p.inertia[b]));
  const Eigen::Matrix<double, 12, 12> symmetric = 0.5 * (k + k.transpose());
  const Eigen::Matrix<double, 12, 12> scaled = w.asDiagonal() * symmetric * w.asDiagonal();
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 12, 12>>(scaled,
                                                                      Eigen::EigenvaluesOnly)
      .eigenvalues()
      .maxCoeff();
}

}  // namespace pelletdem
