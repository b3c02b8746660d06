// SPDX-License-Identifier: MIT
#pragma once
/// The per-step Timoshenko beam update over a contiguous range of bonds, on a
/// structure-of-arrays state (one column per state component), written so the
/// compiler vectorises the bond loop. Equations at the top of timoshenko_beam.cpp.
#include <cstddef>
#include <cstdint>
#include <pelletdem/bond_load_sums.hpp>
#include <pelletdem/kernel_isa.hpp>
#include <pelletdem/types.hpp>

#include "beam_law.hpp"

namespace pelletdem::timoshenko_beam {

/// State columns; component c of bond b lives at state[c * bond_count + b]. The six stiffnesses
/// are not stored: each step recomputes them from r_b and L0 (beam_law.hpp, beam_stiffness),
/// which costs a few divisions per bond and saves 48 bytes of memory and of traffic per bond.
enum Column : std::size_t {
  kE1 = 0,  // bond axis of the previous step (3)
  kE2 = 3,  // second frame vector (3); e3 = e1 × e2
  kF = 6,   // accumulated loads on the particles, local: the stored components of
           // [F_α M_α F_β M_β] (kStoredLoads; beam_law.hpp, expand_loads). f = −K·u, so they
           // also give the stored energy (beam_law.hpp, strain_energy_of_loads)
  kL0 = kF + kStoredLoads,
  kRb,
  kLimitT,
  kLimitC,
  kLimitS,
  kColumns
};

/// Everything one kernel call reads and writes. Particle arrays are xyz-interleaved
/// (the ParticleStore's Vec3 vectors), bond outputs likewise.
struct KernelArgs {
  const Index* first;
  const Index* second;
  const std::uint8_t* intact;  ///< the BondStore's flags: non-zero for an intact bond
  const double* position;
  const double* velocity;
  const double* angular_velocity;
  double* state;           ///< kColumns columns of bond_count entries
  std::size_t bond_count;  ///< column length
  /// The per-bond loads for output, 3 per bond each, or null where the store keeps none
  /// (BondStore::loads_kept); the force on the second particle is the negative of the first's.
  double* kept_force_on_first;
  double* kept_torque_on_first;
  double* kept_torque_on_second;
  /// Where the loads of the intact bonds that do not break go: the particles' sums, in bond
  /// order (set per range of bonds; never null, update_bonds reads it on entry).
  BondLoadWriter* loads;
  std::uint8_t* broke_now;  ///< BreakMode flags of the bonds that break in this step
  BeamMaterial material;    ///< E_b, ν_b, f_s of the stiffnesses
  double dt;                ///< s (0: initial evaluation, no increment)
  double damping_per_dt;    ///< β_R/Δt (0 without stiffness-proportional damping)
  bool axial_total_form;
  bool breakage;
  BendingMoment moment;        ///< the bending moment of the failure check
  double shear_stress_factor;  ///< c_V in τ = c_V V/A + M_t r_b/J
};

/// Updates the intact bonds in [begin, end): frame, accumulated loads, break flags, and adds
/// the loads at the particle centres of the bonds that hold to the particles' sums in bond
/// order. Broken bonds are left untouched.
/// Bit-identical on every instruction set (no contraction, no approximate reciprocals,
/// the same operations in the same order), so results depend neither on the CPU nor on
/// the split into ranges; tests/plugins/timoshenko_beam/test_beam_kernel.cpp checks this.
void update_bonds(KernelIsa isa, const KernelArgs& a, std::size_t begin, std::size_t end);

}  // namespace pelletdem::timoshenko_beam
