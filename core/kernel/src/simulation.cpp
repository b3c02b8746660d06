// SPDX-License-Identifier: MIT
#include "pelletdem/simulation.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "pelletdem/bond_creation.hpp"
#include "pelletdem/error.hpp"
#include "pelletdem/format.hpp"
#include "pelletdem/integrator.hpp"
#include "pelletdem/pair_geometry.hpp"
#include "pelletdem/particle_screen.hpp"
#include "pelletdem/plate_detection.hpp"

namespace pelletdem {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string format_vec(const Vec3& v) {
  std::ostringstream s;
  s.precision(6);
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

/// The model's failure modes, refused unless 1 to kMaxFailureModes unique identifiers.
std::vector<FailureMode> checked_failure_modes(const BondModel& model, const std::string& name) {
  std::vector<FailureMode> modes = model.failure_modes();
  const auto refuse = [&](const std::string& why) {
    throw PluginError("bond model '" + name + "' declares " + why);
  };
  if (modes.empty() || modes.size() > kMaxFailureModes)
    refuse(std::to_string(modes.size()) + " failure modes (1 to " +
           std::to_string(kMaxFailureModes) + " expected)");
  for (std::size_t m = 0; m < modes.size(); ++m) {
    const std::string& n = modes[m].name;
    const bool identifier =
        !n.empty() && n.size() <= 32 && std::all_of(n.begin(), n.end(), [](char c) {
          return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
        });
    if (!identifier) refuse("a failure mode named '" + n + "' (a lower-case identifier expected)");
    if (modes[m].unit.empty()) refuse("failure mode '" + n + "' without a unit");
    for (std::size_t k = 0; k < m; ++k)
      if (modes[k].name == n) refuse("failure mode '" + n + "' twice");
  }
  return modes;
}

}  // namespace

ContactContext Simulation::context(double history_dt) const {
  return ContactContext{particles, materials, wall_material_, history_dt, dt};
}

std::size_t Simulation::add_plate(std::string name, Index material, const Plane& plane) {
  // The plate contact candidates' margin (plate_detection.hpp) assumes a unit normal.
  if (!(std::abs(plane.normal.norm() - 1.0) < 1e-9))
    throw std::invalid_argument("plate '" + name + "' needs a unit normal");
  GeometryEntry entry;
  entry.name = std::move(name);
  entry.info = PluginInfo{PluginKind::geometry,
                          "plate",
                          "kernel",
                          "Kernel-owned rigid one-sided plate with prescribed velocity",
                          "",
                          {}};
  entry.material = material;
  entry.plate = plane;
  geometry.push_back(std::move(entry));
  return geometry.size() - 1;
}

void Simulation::initialize() {
  wall_material_.clear();
  for (auto& g : geometry) {
    wall_material_.push_back(g.material);
    g.history_particle.clear();
    g.history_spring.clear();
    g.history_rolling.clear();
  }
  contact_model->prepare(materials);
  if (bond_model) failure_modes_ = checked_failure_modes(*bond_model, bond_info.name);
  if (bond_model && bond_creation.time <= 0.0) create_bonds();
  neighbors.rebuild(particles, excluded_pairs_);
  // Loads of the initial state for the first half kick; no spring increment (dt = 0).
  reset_loads();
  compute_loads(0.0);
  remove_escaped_particles();
  limit_timestep_by_contacts();  // first: a step that fails it is the only cause of its error
  check_health();
  dt_initial_ = dt;
}

void Simulation::step() {
  auto t0 = Clock::now();
  // The drift also resets the loads for compute_loads and runs the neighbour list's
  // displacement test (NeighborList::needs_rebuild) on the drifted positions.
  const bool watched = !neighbors.stale(particles);
  const bool moved =
      kick_drift(particles, dt, gravity,
                 DriftWatch{watched ? neighbors.reference_positions().data() : nullptr,
                            neighbors.rebuild_distance2()});
  for (auto& g : geometry) g.advance(dt);
  phases_.integration += seconds_since(t0);

  if (bond_model && !bonds_created_ && time_ + dt >= bond_creation.time) create_bonds();
  t0 = Clock::now();
  // Stale now (a bond creation invalidates the list) or moved: the test needs_rebuild makes.
  if (moved || neighbors.stale(particles)) neighbors.rebuild(particles, excluded_pairs_);
  phases_.neighbor += seconds_since(t0);

  compute_loads(dt);

  t0 = Clock::now();
  kick(particles, dt);
  phases_.integration += seconds_since(t0);
  time_ += dt;
  ++steps_;
  if (steps_ % 16 == 0) {
    // The serial checks run only where the screen flags something they would find.
    const ParticleScreen screen = screen_particles(
        particles, removed_flag_.data(), removed_flag_.size(), domain_min, domain_max, dt);
    if (screen.outside) remove_escaped_particles();  // debris, when the scenario asks for it
    if (screen.unhealthy) check_health();
    limit_timestep_by_contacts();
  }
}

void Simulation::reset_loads() {
  if (gravity.squaredNorm() > 0.0) {
    // The loads start from gravity (one pass: no zeroing first).
    const auto n = static_cast<std::ptrdiff_t>(particles.size());
#pragma omp parallel for schedule(static) if (n > 2048)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      particles.force[i] = particles.mass[i] * gravity;
      particles.torque[i].setZero();
    }
  } else {
    particles.zero_loads();
  }
}

namespace {
constexpr std::size_t kGatherChunk = 4096;           // slots per chunk: fixed, so the thread count
                                                     // cannot change the batch order (slot order)
constexpr std::size_t kParallelWallContacts = 1024;  // gather_walls: more run in parallel
}  // namespace

void Simulation::compute_loads(double history_dt) {
  // The sums start from F = m·g, T = 0, set by kick_drift in a step and by reset_loads before.
  // Then, per particle: the applied load, the bond loads in bond order, the pair contacts in
  // neighbour-slot order, the wall contacts (docs/theory.md §1.5). The contact pipeline writes
  // no particle sum, so where the contacts are few it runs beside the bonds.
  for (std::size_t i = 0; i < applied_force.size(); ++i) particles.force[i] += applied_force[i];
  for (std::size_t i = 0; i < applied_torque.size(); ++i) particles.torque[i] += applied_torque[i];
  ++evaluation_;
  contacts_history_dt_ = history_dt;
  contacts_pending_ = true;
  contacts_seconds_ = 0.0;
  if (bonds_created_) {
    const auto t0 = Clock::now();
    compute_bonds(history_dt, contacts_fit_beside());
    phases_.bonds += seconds_since(t0) - contacts_seconds_;  // less the contacts run beside
  }
  evaluate_contacts_once();  // here if no bond model ran it beside its bonds
  auto t0 = Clock::now();
  scatter();
  phases_.contacts += seconds_since(t0) + contacts_seconds_;
  // Broken bonds' pairs join the neighbour list as contact pairs after the scatter, which
  // writes the contacts' history to the list's slots as they were gathered.
  if (!unbonded_.empty()) {
    t0 = Clock::now();
    neighbors.insert(std::move(unbonded_));
    unbonded_.clear();
    phases_.bonds += seconds_since(t0);
  }
  if (local_damping > 0.0) apply_local_damping();
}

bool Simulation::contacts_fit_beside() const {
  // Few enough (the neighbour list's slots now, the last evaluation's wall contacts) that the
  // gathers run serially anyway (one chunk of slots, no parallel wall pass); the contact
  // model's own loops then run on the first thread only (nested regions are inactive by
  // default; with OMP_MAX_ACTIVE_LEVELS > 1 they would add threads beside the bond ranges).
  return neighbors.size() <= kGatherChunk && walls_.size() <= kParallelWallContacts;
}

void Simulation::evaluate_contacts_once() {
  // Once an evaluation, on whichever thread claims it first (a bond model may call the beside
  // work twice, or from several threads).
  if (!std::atomic_ref<bool>(contacts_pending_).exchange(false)) return;
  const auto t0 = Clock::now();
  gather_pairs();
  gather_walls();
  contact_model->evaluate(context(contacts_history_dt_), pairs_, walls_);
  contacts_seconds_ = seconds_since(t0);
}

void Simulation::evaluate_contacts_beside(void* self) {
  static_cast<Simulation*>(self)->evaluate_contacts_once();
}

void Simulation::create_bonds() {
  if (bonds_created_) return;
  bonds = BondStore{};
  bonds.keep_loads(keep_bond_loads_);
  if (bond_creation.target_coordination_number > 0.0) {
    try {
      bond_creation.contact_radius_multiplier =
          crm_for_coordination_number(particles, bond_creation.target_coordination_number);
    } catch (const std::invalid_argument& e) {
      throw RunError(steps_, e.what());
    }
  }
  std::vector<std::pair<Index, Index>> pairs;
  try {
    pairs = bond_creation.from_pairs
                ? pairs_of_ids(particles, bond_creation.pairs_by_id)
                : find_bond_pairs(particles, bond_creation.contact_radius_multiplier);
  } catch (const std::invalid_argument& e) {
    throw RunError(steps_, e.what());
  }
  if (pairs.size() > kMaxBonds)  // the store is empty here
    throw RunError(steps_, std::to_string(pairs.size()) + " bonds would form; at most " +
                               std::to_string(kMaxBonds) + " fit the per-particle bond lists");
  bonds.reserve(bonds.size() + pairs.size());
  for (const auto& [i, j] : pairs) {
    // α is the particle with the lower stable id.
    if (particles.id[i] < particles.id[j])
      bonds.add(i, j);
    else
      bonds.add(j, i);
  }
  pairs = {};  // freed before the model allocates its per-bond state
  failure_modes_ = checked_failure_modes(*bond_model, bond_info.name);
  bonds.set_failure_modes(failure_modes_.size());
  bond_model->initialize(particles, bonds, seed);
  excluded_pairs_.clear();
  for (std::size_t b = 0; b < bonds.size() && !bond_creation.contact_while_bonded; ++b) {
    excluded_pairs_.push_back(NeighborList::key(std::min(bonds.first[b], bonds.second[b]),
                                                std::max(bonds.first[b], bonds.second[b])));
  }
  std::sort(excluded_pairs_.begin(), excluded_pairs_.end());
  bond_offsets_.assign(particles.size() + 1, 0);
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    ++bond_offsets_[bonds.first[b] + 1];
    ++bond_offsets_[bonds.second[b] + 1];
  }
  for (std::size_t i = 0; i < particles.size(); ++i) bond_offsets_[i + 1] += bond_offsets_[i];
  bond_entries_.assign(bond_offsets_.back(), 0);
  std::vector<std::uint32_t> fill(bond_offsets_.begin(), bond_offsets_.end() - 1);
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    const auto entry = static_cast<std::uint32_t>(2 * b);
    bond_entries_[fill[bonds.first[b]]++] = entry;
    bond_entries_[fill[bonds.second[b]]++] = entry + 1;
  }
  index_lowest_bonds();
  bonds_initial_ = bonds.size();
  bonds_created_ = true;
  neighbors.invalidate();
  dt_bond_limit_ = bonds.size() > 0 ? bond_model->critical_timestep(particles, bonds)
                                    : std::numeric_limits<double>::infinity();
  if (fixed_dt && dt > dt_bond_limit_) {
    throw RunError(steps_, "time step " + format_number(dt) +
                               " s exceeds the bond stability limit " +
                               format_number(dt_bond_limit_) + " s");
  }
  if (!fixed_dt) dt = std::min(dt, bond_fraction * dt_bond_limit_);
}

void Simulation::compute_bonds(double history_dt, bool contacts_beside) {
  new_breaks_.clear();
  // The model adds the loads of the bonds that hold straight into the particles' sums, each
  // particle's in bond order (pelletdem/bond_load_sums.hpp): the bits of the serial loop. It
  // may run the contact pipeline on its first thread meanwhile.
  const BondLoadTarget loads{particles.force.data(), particles.torque.data(), lowest_bond_.data(),
                             contacts_beside ? &Simulation::evaluate_contacts_beside : nullptr,
                             this};
  bond_model->evaluate(BondContext{particles, history_dt, time_ + history_dt, &materials, loads},
                       bonds, new_breaks_);
  // Only the kernel marks breaks: each reported bond must be intact, once, with a declared mode.
  const std::uint8_t declared = static_cast<std::uint8_t>((1u << failure_modes_.size()) - 1u);
  for (const BreakEvent& e : new_breaks_) {
    if (e.bond >= bonds.size() || e.modes == 0 || (e.modes & ~declared) != 0 ||
        !bonds.mark_broken(e.bond)) {
      throw RunError(steps_ + (history_dt > 0.0 ? 1 : 0),
                     "bond model '" + bond_info.name + "' reported an invalid break (bond " +
                         std::to_string(e.bond) + ", modes " + std::to_string(e.modes) + ")");
    }
  }
  // unbonded_: the pairs that become ordinary contact pairs (compute_loads inserts them).
  for (const BreakEvent& e : new_breaks_) {
    const Index i = bonds.first[e.bond], j = bonds.second[e.bond];
    breaks.push_back(BreakRecord{e, time_ + history_dt, steps_ + (history_dt > 0.0 ? 1 : 0),
                                 particles.id[i], particles.id[j],
                                 0.5 * (particles.position[i] + particles.position[j])});
    // From the next step the pair is an ordinary contact pair with fresh history.
    const auto key = NeighborList::key(std::min(i, j), std::max(i, j));
    const auto it = std::lower_bound(excluded_pairs_.begin(), excluded_pairs_.end(), key);
    if (it != excluded_pairs_.end() && *it == key) excluded_pairs_.erase(it);
    unbonded_.push_back(key);
  }
  // The neighbour list lacks them (it excluded bonded pairs): compute_loads adds them, without
  // a rebuild, once the contacts are scattered.
}

void Simulation::index_lowest_bonds() {
  constexpr auto kNone = std::numeric_limits<std::uint32_t>::max();
  lowest_bond_.assign(particles.size(), kNone);
  for (std::size_t b = bonds.size(); b-- > 0;) {
    lowest_bond_[bonds.first[b]] = static_cast<std::uint32_t>(b);
    lowest_bond_[bonds.second[b]] = static_cast<std::uint32_t>(b);
  }
}

void Simulation::keep_bond_loads(bool keep) {
  keep_bond_loads_ = keep;
  bonds.keep_loads(keep);
}

void Simulation::apply_local_damping() {
  // Cundall local non-viscous damping: F ← F − α|F|sign(v) per component (same for T with w).
  for (std::size_t i = 0; i < particles.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      const double v = particles.velocity[i][a];
      const double w = particles.angular_velocity[i][a];
      if (v != 0.0)
        particles.force[i][a] -=
            local_damping * std::abs(particles.force[i][a]) * (v > 0 ? 1.0 : -1.0);
      if (w != 0.0)
        particles.torque[i][a] -=
            local_damping * std::abs(particles.torque[i][a]) * (w > 0 ? 1.0 : -1.0);
    }
  }
}

std::size_t Simulation::particles_without_bonds() const {
  std::vector<std::uint8_t> bonded(particles.size(), 0);
  for (std::size_t b = 0; b < bonds.size(); ++b) {
    if (bonds.intact()[b]) bonded[bonds.first[b]] = bonded[bonds.second[b]] = 1;
  }
  return static_cast<std::size_t>(std::count(bonded.begin(), bonded.end(), std::uint8_t{0}));
}

std::vector<std::size_t> Simulation::breaks_by_mode() const {
  std::vector<std::size_t> n(failure_modes_.size(), 0);
  for (const auto& r : breaks) {
    for (std::size_t m = 0; m < n.size(); ++m)
      if (r.event.modes & mode_flag(m)) ++n[m];
  }
  return n;
}

namespace {
constexpr std::uint32_t kNoContact = std::numeric_limits<std::uint32_t>::max();

/// Orders a geometry's contact histories by particle (a plate detects in particle order, so this
/// is a check; a plugin geometry may not). Where a particle touched it twice in the evaluation,
/// the later contact's history is kept.
void sort_wall_history(GeometryEntry& g) {
  const auto& p = g.history_particle;
  if (std::adjacent_find(p.begin(), p.end(), std::greater_equal<>()) == p.end()) return;
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return p[a] < p[b]; });
  std::vector<Index> particle;
  std::vector<Vec3> spring, rolling;
  for (std::size_t n = 0; n < order.size(); ++n) {
    const std::size_t k = order[n];
    if (n + 1 < order.size() && p[order[n + 1]] == p[k]) continue;  // a later contact follows
    particle.push_back(p[k]);
    spring.push_back(g.history_spring[k]);
    rolling.push_back(g.history_rolling[k]);
  }
  g.history_particle = std::move(particle);
  g.history_spring = std::move(spring);
  g.history_rolling = std::move(rolling);
}
}  // namespace

void Simulation::gather_pairs() {
  // Two parallel passes over fixed chunks of neighbour slots: count the touching pairs (and
  // forget the history of the others), then fill the batch in slot order at each chunk's offset.
  const auto& x = particles.position;
  const auto& r = particles.radius;
  const std::size_t slots = neighbors.size();
  const std::size_t chunks = (slots + kGatherChunk - 1) / kGatherChunk;
  contact_of_slot_.resize(slots);
  chunk_contacts_.assign(chunks + 1, 0);
  const auto touching = [&](std::size_t k) {
    const Index i = neighbors.first[k], j = neighbors.second[k];
    const double reach = r[i] + r[j];
    // Written as the negation of "apart", so a NaN distance counts as touching (and the health
    // check names it).
    return !((x[j] - x[i]).squaredNorm() >= reach * reach ||
             (removed_ > 0 && (is_removed(i) || is_removed(j))));
  };
  const auto n_chunks = static_cast<std::ptrdiff_t>(chunks);
#pragma omp parallel for schedule(static) if (n_chunks > 1)
  for (std::ptrdiff_t c = 0; c < n_chunks; ++c) {
    const std::size_t k0 = static_cast<std::size_t>(c) * kGatherChunk;
    const std::size_t k1 = std::min(k0 + kGatherChunk, slots);
    std::size_t count = 0;
    for (std::size_t k = k0; k < k1; ++k) {
      if (touching(k)) {
        contact_of_slot_[k] = 0;  // numbered below
        ++count;
      } else {
        // Contact ended (or never began): history starts afresh at the next touch.
        contact_of_slot_[k] = kNoContact;
        neighbors.tangential_spring[k].setZero();
        neighbors.rolling_spring[k].setZero();
      }
    }
    chunk_contacts_[static_cast<std::size_t>(c) + 1] = count;
  }
  for (std::size_t c = 0; c < chunks; ++c) chunk_contacts_[c + 1] += chunk_contacts_[c];
  const bool rolling = pairs_rolling_ = contact_model->uses_rolling_history();
  pairs_.resize(chunk_contacts_[chunks], rolling);
  pair_source_.resize(chunk_contacts_[chunks]);
  if (pairs_.size() == 0) return;  // (no arrays to point into)
  const PairGeometryArgs geometry_args{
      pairs_.first.data(),          pairs_.second.data(),   x.data()->data(),     r.data(),
      pairs_.normal.data()->data(), pairs_.distance.data(), pairs_.overlap.data()};
#pragma omp parallel for schedule(static) if (n_chunks > 1)
  for (std::ptrdiff_t c = 0; c < n_chunks; ++c) {
    const std::size_t k0 = static_cast<std::size_t>(c) * kGatherChunk;
    const std::size_t k1 = std::min(k0 + kGatherChunk, slots);
    const std::size_t begin = chunk_contacts_[static_cast<std::size_t>(c)];
    std::size_t at = begin;
    for (std::size_t k = k0; k < k1; ++k) {
      if (contact_of_slot_[k] == kNoContact) continue;
      pairs_.first[at] = neighbors.first[k];
      pairs_.second[at] = neighbors.second[k];
      pairs_.tangential_spring[at] = neighbors.tangential_spring[k];
      if (rolling) pairs_.rolling_spring[at] = neighbors.rolling_spring[k];
      pair_source_[at] = static_cast<std::uint32_t>(k);
      contact_of_slot_[k] = static_cast<std::uint32_t>(at);
      ++at;
    }
    // Normal, distance and overlap of the chunk's contacts, over whole vectors.
    pair_geometry_range(geometry_args, begin, at);
  }
}

void Simulation::gather_walls() {
  walls_.clear();
  for (std::size_t w = 0; w < geometry.size(); ++w) {
    GeometryEntry& g = geometry[w];
    if (const Plane* plane = g.plane()) {
      // From the particles near it (pelletdem/plate_detection.hpp): the contacts detect() gives.
      g.candidates.detect(particles, *plane, static_cast<Index>(w), neighbors.skin(),
                          neighbors.rebuild_count(), walls_);
    } else {
      g.detect(particles, static_cast<Index>(w), walls_);
    }
  }
  // Removed debris meets nothing again, not even an infinite plane sweeping past it.
  if (removed_ > 0) walls_.drop_particles(removed_flag_);
  const auto contacts = static_cast<std::ptrdiff_t>(walls_.size());
  walls_.tangential_spring.resize(walls_.size());
  walls_.rolling_spring.resize(walls_.size());
  // A contact that was there at the last evaluation continues with its history; a new one
  // starts from zero. (A geometry reports each touching particle once; should a plugin report
  // one twice, both entries continue from its history, and the later one's is kept.)
#pragma omp parallel for schedule(static) if (contacts > \
                                              static_cast <std::ptrdiff_t>(kParallelWallContacts))
  for (std::ptrdiff_t kk = 0; kk < contacts; ++kk) {
    const auto k = static_cast<std::size_t>(kk);
    const GeometryEntry& g = geometry[walls_.wall[k]];
    const Index p = walls_.particle[k];
    const auto& touched = g.history_particle;
    const auto at = std::lower_bound(touched.begin(), touched.end(), p);
    const bool continuing = at != touched.end() && *at == p;
    const auto h = static_cast<std::size_t>(at - touched.begin());
    walls_.tangential_spring[k] = continuing ? g.history_spring[h] : Vec3::Zero();
    walls_.rolling_spring[k] = continuing ? g.history_rolling[h] : Vec3::Zero();
  }
}

void Simulation::scatter() {
  auto& f = particles.force;
  auto& t = particles.torque;
  // Each particle adds its contacts' loads in neighbour-slot order, the order of a serial loop
  // over the batch (which is in slot order), so every way below gives the same sums bit for bit.
  const auto indexed = static_cast<std::ptrdiff_t>(
      neighbors.first_offset.empty()
          ? 0
          : std::min(particles.size(), neighbors.first_offset.size() - 1));
  const auto& fo = neighbors.first_offset;
  const auto& so = neighbors.second_offset;
  const auto& as_second = neighbors.as_second;
  const bool few = 8 * static_cast<std::ptrdiff_t>(pairs_.size()) < indexed;
  if (few) {
    // Few contacts a particle (a bonded pellet): the serial loop over the batch.
    for (std::size_t c = 0; c < pairs_.size(); ++c) {
      const Index i = pairs_.first[c], j = pairs_.second[c];
      f[i] += pairs_.force_on_first[c];
      t[i] += pairs_.torque_on_first[c];
      f[j] -= pairs_.force_on_first[c];
      t[j] += pairs_.torque_on_second[c];
    }
  }
  // In parallel over particles, with no atomics: the slots where p is second have a lower first
  // particle, so in the list (sorted by key, i < j) they all come before those where p is first.
  const std::ptrdiff_t merged = few ? 0 : indexed;  // the particles the merge visits
#pragma omp parallel for schedule(static) if (merged > 2048)
  for (std::ptrdiff_t pi = 0; pi < merged; ++pi) {
    const auto p = static_cast<std::size_t>(pi);
    if (fo[p] == fo[p + 1] && so[p] == so[p + 1]) continue;
    Vec3 fp = f[p], tp = t[p];
    for (std::size_t b = so[p]; b < so[p + 1]; ++b) {
      const std::uint32_t c = contact_of_slot_[as_second[b]];
      if (c == kNoContact) continue;
      fp -= pairs_.force_on_first[c];
      tp += pairs_.torque_on_second[c];
    }
    for (std::size_t a = fo[p]; a < fo[p + 1]; ++a) {
      const std::uint32_t c = contact_of_slot_[a];
      if (c == kNoContact) continue;
      fp += pairs_.force_on_first[c];
      tp += pairs_.torque_on_first[c];
    }
    f[p] = fp;
    t[p] = tp;
  }
  const auto contacts = static_cast<std::ptrdiff_t>(pairs_.size());
  const bool rolling = pairs_rolling_;  // as the gather decided
#pragma omp parallel for schedule(static) if (contacts > 4096)
  for (std::ptrdiff_t ci = 0; ci < contacts; ++ci) {
    const auto c = static_cast<std::size_t>(ci);
    const std::uint32_t slot = pair_source_[c];
    neighbors.tangential_spring[slot] = pairs_.tangential_spring[c];
    if (rolling) neighbors.rolling_spring[slot] = pairs_.rolling_spring[c];
  }
  for (auto& g : geometry) {
    g.reaction_force.setZero();
    g.max_overlap = 0.0;
    g.contacts = 0;
    g.history_particle.clear();
    g.history_spring.clear();
    g.history_rolling.clear();
  }
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    const Index p = walls_.particle[k];
    GeometryEntry& g = geometry[walls_.wall[k]];
    f[p] += walls_.force_on_particle[k];
    t[p] += walls_.torque_on_particle[k];
    g.reaction_force -= walls_.force_on_particle[k];
    g.max_overlap = std::max(g.max_overlap, walls_.overlap[k]);
    ++g.contacts;
    g.history_particle.push_back(p);
    g.history_spring.push_back(walls_.tangential_spring[k]);
    g.history_rolling.push_back(walls_.rolling_spring[k]);
  }
  for (auto& g : geometry) sort_wall_history(g);
}

std::size_t Simulation::remove_escaped_particles() {
  if (!remove_escaped) return 0;
  std::vector<Index> outside;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (!is_removed(static_cast<Index>(i)) && outside_domain(i))
      outside.push_back(static_cast<Index>(i));
  }
  // Outside the domain debris meets nothing again.
  return outside.empty() ? 0 : remove_particles(outside);
}

std::size_t Simulation::remove_particles(const std::vector<Index>& which) {
  auto& p = particles;
  removed_flag_.resize(p.size(), 0);
  std::size_t now = 0;
  for (const Index i : which) {
    if (i >= p.size())
      throw std::out_of_range("remove_particles: no particle " + std::to_string(i));
    if (removed_flag_[i]) continue;
    removed_flag_[i] = 1;
    ++removed_;
    ++now;
    // Its remaining bonds go with it, counted apart from the bonds that broke.
    const bool has_bonds = i + 1 < bond_offsets_.size();  // the list exists once bonds do
    for (std::size_t k = has_bonds ? bond_offsets_[i] : 0; has_bonds && k < bond_offsets_[i + 1];
         ++k) {
      const std::size_t b = bond_entries_[k] >> 1;
      if (bonds.mark_broken(b)) {
        ++bonds_removed_;
        bond_debris_.resize(bonds.size(), 0);
        bond_debris_[b] = 1;
      }
    }
    p.inv_mass[i] = p.inv_inertia[i] = 0.0;
    p.kinematic[i] = 1;
    p.velocity[i].setZero();
    p.angular_velocity[i].setZero();
  }
  return now;
}

bool Simulation::outside_domain(std::size_t i) const {
  const Vec3& x = particles.position[i];
  return (x.array() < domain_min.array()).any() || (x.array() > domain_max.array()).any();
}

void Simulation::check_health() const {
  const auto& p = particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (is_removed(static_cast<Index>(i))) continue;
    const bool finite =
        p.position[i].allFinite() && p.velocity[i].allFinite() && p.angular_velocity[i].allFinite();
    // The message is formed only for a particle that fails (this runs every 16 steps).
    const auto who = [&] { return "particle " + std::to_string(p.id[i]); };
    if (!finite)
      throw RunError(steps_,
                     who() + " has a non-finite position or velocity (numerical instability)");
    if (outside_domain(i))
      throw RunError(steps_, who() + " left the domain " + format_vec(domain_min) + "-" +
                                 format_vec(domain_max) + " at " + format_vec(p.position[i]));
    if (dt > 0.0 && p.velocity[i].norm() * dt > 0.5 * p.radius[i]) {
      throw RunError(steps_, who() + " moves more than half its radius per step (speed " +
                                 format_number(p.velocity[i].norm()) +
                                 " m/s): unstable, reduce the time step");
    }
  }
}

double Simulation::contact_timestep_limit() const {
  return contact_model->critical_timestep(context(dt), pairs_, walls_);
}

double Simulation::combined_timestep_limit() const {
  const double bond = bonds_created_ && bonds_intact() > 0
                          ? dt_bond_limit_
                          : std::numeric_limits<double>::infinity();
  // The element-eigenvalue partition of each particle's mass among its contacts (at least one
  // share) bounds the whole contact network; Weyl's inequality adds the bond network's bound
  // (ω² ≤ ω_b² + ω_c² on the same mass matrix).
  mass_shares_.assign(particles.size(), 0.0);
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    mass_shares_[pairs_.first[k]] += 1.0;
    mass_shares_[pairs_.second[k]] += 1.0;
  }
  for (std::size_t k = 0; k < walls_.size(); ++k) mass_shares_[walls_.particle[k]] += 1.0;
  for (double& n : mass_shares_) n = std::max(n, 1.0);
  ContactContext ctx = context(dt);
  ctx.mass_shares = &mass_shares_;
  const double contacts = contact_model->critical_timestep(ctx, pairs_, walls_);
  if (!std::isfinite(contacts)) return bond;
  if (!std::isfinite(bond)) return contacts;
  return 1.0 / std::sqrt(1.0 / (contacts * contacts) + 1.0 / (bond * bond));
}

// Contacts stiffen as they load (S ∝ sqrt(δ)), so their bound falls during a run: an automatic
// step follows it down (never up, so a run does not oscillate between steps); a fixed step that
// exceeds it would diverge, so the run stops (docs/theory.md §1.3).
void Simulation::limit_timestep_by_contacts() {
  const double limit = contact_timestep_limit();
  const double combined = combined_timestep_limit();
  dt_contact_limit_ = std::min(dt_contact_limit_, limit);
  dt_combined_limit_ = std::min(dt_combined_limit_, combined);
  if (fixed_dt) {
    if (dt > limit) {
      throw RunError(steps_, "time step " + format_number(dt) +
                                 " s exceeds the contact stability limit " + format_number(limit) +
                                 " s (contacts stiffen under load): lower /time_step/value or use "
                                 "mode auto");
    }
    if (dt > combined) {
      throw RunError(steps_, "time step " + format_number(dt) +
                                 " s exceeds the combined stability limit " +
                                 format_number(combined) +
                                 " s of the bonds and contacts acting on the same particles (bond "
                                 "network " +
                                 format_number(dt_bond_limit_) +
                                 " s): lower /time_step/value or use mode auto");
    }
  } else {
    dt = std::min({dt, contact_fraction * limit, combined});
  }
}

double Simulation::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    e += 0.5 * particles.mass[i] * particles.velocity[i].squaredNorm() +
         0.5 * particles.inertia[i] * particles.angular_velocity[i].squaredNorm();
  }
  return e;
}

Vec3 Simulation::linear_momentum() const {
  Vec3 m = Vec3::Zero();
  for (std::size_t i = 0; i < particles.size(); ++i) m += particles.mass[i] * particles.velocity[i];
  return m;
}

Vec3 Simulation::angular_momentum() const {
  Vec3 l = Vec3::Zero();
  for (std::size_t i = 0; i < particles.size(); ++i) {
    l += particles.mass[i] * particles.position[i].cross(particles.velocity[i]) +
         particles.inertia[i] * particles.angular_velocity[i];
  }
  return l;
}

}  // namespace pelletdem
