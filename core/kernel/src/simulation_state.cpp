// SPDX-License-Identifier: MIT
// Simulation::save_state / restore_state: the kernel's part of a checkpoint (docs/theory.md §1.4).
// The order of the writes is the format: a change here changes kCheckpointFormat (study).
#include <algorithm>
#include <cmath>
#include <functional>

#include "pelletdem/simulation.hpp"

namespace pelletdem {
namespace {

// One field list serves both directions (the order of the list is the format): a.io() writes
// with a StateWriter and reads with a StateReader; a particle column read back must keep the
// length the rebuilt run has.
template <class T>
void io_column(StateWriter& out, const std::vector<T>& column) {
  out.put(column);
}
template <class T>
void io_column(StateReader& in, std::vector<T>& column) {
  in.get_same_size(column, "particles");
}

template <class Archive, class Store>  // Store: ParticleStore, const when writing
void particle_fields(Archive& a, Store& p) {
  io_column(a, p.position);
  io_column(a, p.velocity);
  io_column(a, p.angular_velocity);
  io_column(a, p.force);
  io_column(a, p.torque);
  io_column(a, p.radius);
  io_column(a, p.mass);
  io_column(a, p.inv_mass);
  io_column(a, p.inertia);
  io_column(a, p.inv_inertia);
  io_column(a, p.material);
  io_column(a, p.kinematic);
  io_column(a, p.id);
  io_column(a, p.orientation);  // empty unless tracked; the rebuilt run tracks it the same way
}

template <class Archive, class Record>  // Record: BreakRecord, const when writing
void break_fields(Archive& a, Record& r) {
  static_assert(sizeof(r.event.bond) == sizeof(std::uint64_t));
  a.io(r.event.bond);
  a.io(r.event.modes);
  a.io(r.event.measure);
  a.io(r.event.limit);
  a.io(r.event.released_energy);
  a.io(r.time);
  a.io(r.step);
  a.io(r.id_first);
  a.io(r.id_second);
  a.io(r.midpoint);
}

/// A restored particle store must be one the kernel could have made: a material it knows, sizes
/// and masses that are positive and finite, a finite state (a nonsense checkpoint is refused here,
/// before any loop indexes by it).
void check_restored_particles(const ParticleStore& p, std::size_t materials) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::string who = "particle " + std::to_string(i);
    if (p.material[i] >= materials) throw StateFormatError(who + " has an unknown material");
    if (!positive(p.radius[i]) || !positive(p.mass[i]) || !positive(p.inertia[i]) ||
        !non_negative(p.inv_mass[i]) || !non_negative(p.inv_inertia[i]) || p.kinematic[i] > 1)
      throw StateFormatError(who + " has a radius, mass or inertia that is not positive");
    if (!p.position[i].allFinite() || !p.velocity[i].allFinite() ||
        !p.angular_velocity[i].allFinite() || !p.force[i].allFinite() || !p.torque[i].allFinite())
      throw StateFormatError(who + " has a non-finite state");
    if (i < p.orientation.size()) {
      const Quaternion& q = p.orientation[i];
      const double norm2 = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
      if (!(std::abs(norm2 - 1.0) < 1e-6))
        throw StateFormatError(who + " has an orientation that is not a unit quaternion");
    }
  }
}

}  // namespace

void Simulation::save_state(StateWriter& out) const {
  out.put(time_);
  out.put(steps_);
  out.put(dt);
  out.put(evaluation_);
  out.put(dt_bond_limit_);
  out.put(dt_contact_limit_);
  out.put(dt_combined_limit_);
  out.put(dt_initial_);
  out.put<std::uint64_t>(removed_);
  out.put(removed_flag_);
  particle_fields(out, particles);

  out.put<std::uint64_t>(geometry.size());
  for (const GeometryEntry& g : geometry) {
    out.put<std::uint8_t>(g.plate ? 1 : 0);
    if (g.plate) {
      out.put(g.plate->point);
      out.put(g.plate->normal);
      out.put(g.plate->velocity);
    } else {
      out.put(g.object->save_state());
    }
    out.put(g.reaction_force);
    out.put(g.max_overlap);
    out.put(g.contacts);
    out.put(g.history_particle);
    out.put(g.history_spring);
    out.put(g.history_rolling);
  }
  neighbors.save_state(out);

  out.put<std::uint8_t>(bond_model ? 1 : 0);
  out.put<std::uint8_t>(bonds_created_ ? 1 : 0);
  if (bond_model && bonds_created_) {
    out.put(bond_creation.contact_radius_multiplier);
    out.put(bonds.first);
    out.put(bonds.second);
    out.put(bonds.state);
    out.put(bonds.force_on_first);
    out.put(bonds.torque_on_first);
    out.put(bonds.torque_on_second);
    out.put(bonds.intact_);
    out.put<std::uint64_t>(bonds.modes_);
    out.put(bond_model->save_state());
    out.put(excluded_pairs_);
    out.put(std::vector<std::uint64_t>(bond_offsets_.begin(), bond_offsets_.end()));
    out.put(std::vector<std::uint64_t>(bond_entries_.begin(), bond_entries_.end()));
    out.put<std::uint64_t>(bonds_initial_);
    out.put<std::uint64_t>(bonds_removed_);
    out.put(bond_debris_);
    out.put<std::uint64_t>(breaks.size());
    for (const BreakRecord& r : breaks) break_fields(out, r);
  }
}

void Simulation::restore_state(StateReader& in) {
  in.get(time_);
  in.get(steps_);
  in.get(dt);
  in.get(evaluation_);
  in.get(dt_bond_limit_);
  in.get(dt_contact_limit_);
  in.get(dt_combined_limit_);
  in.get(dt_initial_);
  if (!std::isfinite(time_) || !(std::isfinite(dt) && dt > 0.0))
    throw StateFormatError("the time or the time step is not a finite, positive number");
  removed_ = in.get<std::uint64_t>();
  in.get(removed_flag_);
  particle_fields(in, particles);
  check_restored_particles(particles, materials.size());

  if (in.get<std::uint64_t>() != geometry.size())
    throw StateFormatError("the checkpoint has another number of geometries");
  for (GeometryEntry& g : geometry) {
    g.candidates.reset();  // found again from the restored positions
    const bool plate = in.get<std::uint8_t>() != 0;
    if (plate != g.plate.has_value())
      throw StateFormatError("geometry '" + g.name + "' is a plate in one and not the other");
    if (g.plate) {
      in.get(g.plate->point);
      in.get(g.plate->normal);
      in.get(g.plate->velocity);
      if (!g.plate->point.allFinite() || !g.plate->velocity.allFinite() ||
          !(std::abs(g.plate->normal.norm() - 1.0) < 1e-9))
        throw StateFormatError("plate '" + g.name +
                               "' has a non-finite position or velocity, or "
                               "a normal that is not a unit vector");
    } else {
      std::vector<double> state;
      in.get(state);
      try {
        g.object->restore_state(state);
      } catch (const std::exception& e) {
        throw StateFormatError("geometry '" + g.name + "' refused its state: " + e.what());
      }
    }
    in.get(g.reaction_force);
    in.get(g.max_overlap);
    in.get(g.contacts);
    in.get(g.history_particle);
    in.get(g.history_spring);
    in.get(g.history_rolling);
    const auto& touched = g.history_particle;
    if (g.history_spring.size() != touched.size() || g.history_rolling.size() != touched.size() ||
        std::adjacent_find(touched.begin(), touched.end(), std::greater_equal<>()) !=
            touched.end() ||
        (!touched.empty() && touched.back() >= particles.size()))
      throw StateFormatError("geometry '" + g.name +
                             "' has contact histories of unknown, unordered or repeated "
                             "particles, or of unequal lengths");
  }
  neighbors.restore_state(in);
  const auto in_range = [&](const std::vector<Index>& v) {
    return std::all_of(v.begin(), v.end(), [&](Index i) { return i < particles.size(); });
  };
  if (removed_flag_.size() > particles.size())
    throw StateFormatError("a particle index is out of range");
  neighbors.index_particles(particles.size());  // refuses pairs of unknown particles

  const bool bonded = in.get<std::uint8_t>() != 0;
  if (bonded != static_cast<bool>(bond_model))
    throw StateFormatError("the checkpoint and the scenario differ in having a bond model");
  bonds_created_ = in.get<std::uint8_t>() != 0;
  if (!bonded && bonds_created_)
    throw StateFormatError("the checkpoint has bonds but the scenario no bond model");
  if (!bonded || !bonds_created_) return;
  in.get(bond_creation.contact_radius_multiplier);
  in.get(bonds.first);
  in.get(bonds.second);
  in.get(bonds.state);
  in.get(bonds.force_on_first);
  in.get(bonds.torque_on_first);
  in.get(bonds.torque_on_second);
  in.get(bonds.intact_);
  bonds.modes_ = in.get<std::uint64_t>();
  const std::size_t n = bonds.first.size();
  // The per-bond loads are there (n each) where the saving run kept them, else empty.
  const std::size_t kept = bonds.force_on_first.size();
  if (bonds.second.size() != n || bonds.intact_.size() != n || (kept != n && kept != 0) ||
      bonds.modes_ != failure_modes_.size())
    throw StateFormatError("the bond columns differ in length or in failure modes");
  if (!in_range(bonds.first) || !in_range(bonds.second) ||
      bonds.state.size() % std::max<std::size_t>(n, 1) != 0 ||
      bonds.torque_on_first.size() != kept || bonds.torque_on_second.size() != kept)
    throw StateFormatError("a bond column is out of range");
  // This run's choice: restored loads stay; loads the checkpoint lacks are zero until a step.
  bonds.keep_loads(keep_bond_loads_);
  index_lowest_bonds();
  std::vector<double> model_state;
  in.get(model_state);
  try {
    bond_model->restore_state(model_state, bonds);
  } catch (const std::exception& e) {
    throw StateFormatError(std::string("the bond model refused its state: ") + e.what());
  }
  in.get(excluded_pairs_);
  std::vector<std::uint64_t> offsets, entries;  // 64-bit words on disk, 32 bits in memory
  in.get(offsets);
  in.get(entries);
  // Two entries a bond (create_bonds writes both ends; nothing removes one), so with n at most
  // kMaxBonds every offset and entry is below 2^32.
  const bool lists_valid =
      n <= kMaxBonds && entries.size() == 2 * n && offsets.size() == particles.size() + 1 &&
      offsets.front() == 0 && std::is_sorted(offsets.begin(), offsets.end()) &&
      offsets.back() == entries.size() &&
      std::all_of(entries.begin(), entries.end(), [&](std::uint64_t e) { return (e >> 1) < n; });
  if (!lists_valid) throw StateFormatError("the per-particle bond lists are inconsistent");
  bond_offsets_.assign(offsets.begin(), offsets.end());
  bond_entries_.assign(entries.begin(), entries.end());
  bonds_initial_ = in.get<std::uint64_t>();
  bonds_removed_ = in.get<std::uint64_t>();
  in.get(bond_debris_);
  if (bond_debris_.size() > n) throw StateFormatError("more debris bond flags than bonds");
  const auto n_breaks = in.get<std::uint64_t>();
  if (n_breaks > n) throw StateFormatError("more breaks than bonds");
  breaks.clear();
  breaks.resize(n_breaks);
  for (BreakRecord& r : breaks) break_fields(in, r);
}

}  // namespace pelletdem
