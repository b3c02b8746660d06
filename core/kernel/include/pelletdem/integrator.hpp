// SPDX-License-Identifier: MIT
#pragma once
/// Velocity-Verlet (kick–drift–kick) integration of translation and rotation,
/// docs/theory.md §1.2. Spheres have isotropic inertia, so I·dw/dt = T (no gyroscopic
/// term). Kinematic particles have zero inverse mass and inertia, so kicks
/// leave their prescribed v, w unchanged while the drift still moves them.
#include "pelletdem/particle_store.hpp"

namespace pelletdem {

/// Positions the drift is watched against (the neighbour list's references, one per particle):
/// whether some particle ends farther than sqrt(limit2) from its own. None when null.
struct DriftWatch {
  const Vec3* reference = nullptr;
  double limit2 = 0.0;
};

/// v += dt/(2m)·F, w += dt/(2I)·T, then x += dt·v (and, when the store tracks it, the
/// orientation turned by w·dt). The loads are then spent, so the same pass starts the next
/// evaluation's sums: F = m·g and T = 0 (F = 0 when g is zero, as ParticleStore::zero_loads).
/// Returns whether a watched particle ended farther than the watch's limit from its reference,
/// |x − x_ref|² > limit2 (false with no watch).
bool kick_drift(ParticleStore& particles, double dt, const Vec3& gravity,
                const DriftWatch& watch = {});
/// v += dt/(2m)·F, w += dt/(2I)·T.
void kick(ParticleStore& particles, double dt);

}  // namespace pelletdem
