// SPDX-License-Identifier: MIT
#pragma once
/// The thread count of a run, chosen while it runs (docs/performance.md, "A busy machine").
/// On a machine busy with other work a team of threads waits at every parallel region for a
/// member the operating system has descheduled, and a 2-thread run can fall far below the
/// 1-thread one. The governor times a short window of steps with `max_threads` and one with a
/// single thread, keeps the faster for a period, and probes again, so a run is never much slower
/// than its best thread count, on a quiet machine or a busy one. The results do not depend on it:
/// every step's arithmetic is the same for any thread count (no floating-point reductions).
/// It counts only the steps' own time, which the caller measures: set-up, output writes and
/// checkpoints run on one thread whatever the count, and a VTK frame written inside a window
/// (tenths of a second for a 8 000-sphere pellet) would otherwise make that count look slow.
#include <cstdint>
#include <nlohmann/json.hpp>

namespace pelletdem {

class ThreadGovernor {
 public:
  struct Settings {
    double window_s = 0.15;  ///< seconds of steps each count is timed for in a probe
    double period_s = 20.0;  ///< seconds of steps between probes
    /// The single thread is kept only when it is faster by this factor: a probe's noise must not
    /// take a quiet machine's second core away (a busy machine's team is 3-5x slower, not 1.2x).
    double margin = 1.2;
  };
  /// At most `max_threads`, and at most the cores the process may run on (omp_get_num_procs:
  /// the CPU affinity mask); `adaptive` false: always that many (`--thread-policy fixed`).
  ThreadGovernor(int max_threads, bool adaptive, Settings settings);
  ThreadGovernor(int max_threads, bool adaptive) : ThreadGovernor(max_threads, adaptive, {}) {}
  /// Call after each step with the run's step count and the wall seconds that step took (the
  /// step alone, not the protocol's sampling or the outputs written after it); changes the
  /// OpenMP thread count when a window or a period ends.
  void after_step(std::uint64_t steps, double step_seconds);
  int threads() const { return current_; }
  /// False with the fixed policy or one core: after_step's step_seconds is then unused.
  bool adaptive() const { return adaptive_; }
  /// The most threads it uses: the request, capped at the cores.
  int max_threads() const { return max_; }
  /// {"policy", "requested", "max", "cores", "current", "probes", "switches",
  ///  "single_thread_step_share"}.
  nlohmann::json report() const;

 private:
  enum class Phase { timing_max, timing_one, settled };
  void use(int threads);
  void begin(Phase phase);

  int requested_;
  int max_;
  bool adaptive_;
  Settings settings_;
  int current_;
  Phase phase_ = Phase::timing_max;
  double phase_seconds_ = 0.0;     ///< the steps' seconds since the phase began
  std::uint64_t phase_steps_ = 0;  ///< the steps since the phase began
  bool started_ = false;
  std::uint64_t last_steps_ = 0;
  double rate_max_ = 0.0;
  std::uint64_t probes_ = 0, switches_ = 0, single_steps_ = 0, all_steps_ = 0;
};

}  // namespace pelletdem
