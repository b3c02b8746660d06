// SPDX-License-Identifier: MIT
#pragma once
/// Drop / impact test on a rigid plate (docs/theory.md §7.8).
///
/// The pellet is turned to its orientation about its centre of mass, placed `gap` above a fixed
/// plate normal to the impact direction d (along gravity when gravity is on, else −z) and given
/// the speed that makes it touch the plate at the impact speed v (with gravity g along d:
/// v0 = sqrt(v² − 2 g gap); a drop from height h has v = sqrt(2 g h)). Impact energy
/// W = ½ M v², mass-specific W_m = ½ v². The run stops, checked at each sample after the first
/// touch, when
///   - the kinetic energy has stayed below `rest_energy_fraction`·W for `separation_time`
///     ("at_rest"), or
///   - no sphere has touched the plate for `separation_time` and the centre of mass of every
///     fragment moves away from it ("rebound"), or
///   - t ≥ max_time ("max_time").
/// KPIs: the largest plate force, the contact duration (first to last step with a plate
/// contact), the restitution of the largest fragment (its centre-of-mass speed away from the
/// plate over v), and the fragments; the run is "failure" (broken) when the largest fragment
/// holds less than `broken_largest_fraction` of the mass.
///
/// A chain of `impacts` > 1: when an impact ends (rebound or at rest), the largest fragment (or
/// every fragment whose sieve size is at least the fines sieve) is moved back along −d to `gap`
/// from the plate and launched again at v as it is (its bonds keep their state, its spin is
/// zeroed); every other sphere is removed as debris where it lies. Each impact's KPIs are listed
/// in `impacts`; the top-level ones are the first impact's, the fragments the end state's.
#include <fstream>
#include <memory>
#include <utility>
#include <vector>

#include "pelletdem/fragments.hpp"
#include "pelletdem/impact_settings.hpp"
#include "pelletdem/protocol.hpp"
#include "pelletdem/types.hpp"

namespace pelletdem {

/// What one impact of a chain gave.
struct ImpactResult {
  double launched_mass = 0.0;  ///< kg
  double max_force = 0.0, time_of_max_force = 0.0, first_contact = -1.0, last_contact = -1.0;
  double restitution = 0.0;       ///< largest fragment, at the end of the impact
  double largest_fraction = 0.0;  ///< of the launched mass
  std::size_t broken_bonds = 0;   ///< in this impact
  std::string stop_reason;
};

struct ImpactSample {
  double time, force, kinetic_energy, bond_energy, normal_velocity;
  std::size_t contacts, broken;
};

class ImpactProtocol final : public Protocol {
 public:
  /// Turns and places the pellet, sets its velocity and adds the plate to `sim` (before its
  /// bonds are created and before initialize()).
  ImpactProtocol(ImpactSettings settings, double fines_sieve, Simulation& sim);
  void after_step(const Simulation& sim) override;
  void before_step(Simulation& sim) override;
  bool finished() const override { return finished_; }
  RunStatus status() const override;
  std::string stop_reason() const override { return stop_reason_; }
  double planned_steps(const Simulation& sim) const override;
  double progress(const Simulation& sim) const override;
  std::string progress_note(const Simulation& sim) const override;
  std::string progress_bound() const override;
  void open_outputs(OutputDirectory& out, const Simulation& sim) override;
  void save_state(StateWriter& out) const override;
  void restore_state(StateReader& in) override;
  nlohmann::json finish(OutputDirectory& out, const Simulation& sim) override;

  const Vec3& direction() const { return direction_; }
  /// ½ M v² of the current impact (M: the launched mass), J.
  double impact_energy() const { return 0.5 * launched_mass_ * s_.impact_speed * s_.impact_speed; }
  const std::vector<ImpactSample>& samples() const { return samples_; }
  const std::vector<ImpactResult>& impacts() const { return impacts_; }

 private:
  void take_sample(const Simulation& sim);
  bool fragments_separating(const Simulation& sim) const;
  FragmentAnalysis fragments(const Simulation& sim) const;
  /// failure when the largest fragment holds less than broken_largest_fraction of the mass.
  RunStatus breakage_status(const FragmentAnalysis& a) const;
  /// The heaviest fragment of the spheres still in play (not removed debris): index and mass.
  static std::pair<std::size_t, double> largest_live_fragment(const FragmentAnalysis& a,
                                                              const Simulation& sim);
  /// Ends the current impact (its result into impacts_); the run ends too unless the chain goes on.
  void end_impact(const Simulation& sim, const std::string& reason);
  void launch(Simulation& sim, const std::vector<std::uint8_t>& keep);

  ImpactSettings s_;
  double fines_sieve_ = 3.15e-3;
  Vec3 direction_ = -Vec3::UnitZ();  ///< d, the impact direction (the plate normal is −d)
  std::size_t plate_ = 0;            ///< geometry index
  double total_mass_ = 0.0;          ///< the pellet's, kg
  double launched_mass_ = 0.0;       ///< of the current impact, kg
  double plate_offset_ = 0.0;        ///< the plate's position along d, m
  std::size_t breaks_at_launch_ = 0;
  bool relaunch_ = false;  ///< the next before_step() relaunches
  std::vector<ImpactResult> impacts_;
  double next_sample_ = 0.0;
  double force_sum_ = 0.0;
  std::size_t accumulated_ = 0;
  double max_force_ = 0.0, time_of_max_force_ = 0.0;
  double first_contact_ = -1.0, last_contact_ = -1.0;  ///< s; −1: not yet
  double resting_since_ = -1.0;  ///< s, start of the current spell below the rest energy
  bool finished_ = false;
  RunStatus status_ = RunStatus::no_failure;
  std::string stop_reason_;
  std::vector<ImpactSample> samples_;
  const Simulation* last_sim_ = nullptr;  ///< for status() of a run stopped from outside
  std::unique_ptr<std::ofstream> csv_;
  std::string csv_file_;
};

/// Unit quaternion of a rotation uniform over SO(3) from three uniform numbers in [0, 1)
/// (Shoemake 1992).
Eigen::Quaterniond uniform_rotation(double u1, double u2, double u3);

}  // namespace pelletdem
