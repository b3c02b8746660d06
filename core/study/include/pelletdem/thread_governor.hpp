// SPDX-License-Identifier: MIT
#pragma once
/// The thread count of a run, chosen while it runs (docs/performance.md, "A busy machine").
/// On a machine busy with other work a team of threads waits at every parallel region for a
/// member the operating system has descheduled, and a 2-thread run can fall far below the
/// 1-thread one. The governor times a short window of steps with `max_threads` and one with a
/// single thread, keeps the faster for a period, and probes again, so a run is never much slower
/// than its best thread count, on a quiet machine or a busy one. The results do not depend on it:
/// every step's arithmetic is the same for any thread count (no parallel reductions).
#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>

namespace pelletdem {

class ThreadGovernor {
 public:
  struct Settings {
    double window_s = 0.15;  ///< wall seconds each count is timed for in a probe
    double period_s = 20.0;  ///< wall seconds between probes
    /// The single thread is kept only when it is faster by this factor: a probe's noise must not
    /// take a quiet machine's second core away (a busy machine's team is 3-5x slower, not 1.2x).
    double margin = 1.2;
  };
  /// At most `max_threads`, and at most the cores the process may run on (omp_get_num_procs:
  /// the CPU affinity mask); `adaptive` false: always that many (`--thread-policy fixed`).
  ThreadGovernor(int max_threads, bool adaptive, Settings settings);
  ThreadGovernor(int max_threads, bool adaptive) : ThreadGovernor(max_threads, adaptive, {}) {}
  /// Call after each step with the run's step count; changes the OpenMP thread count when a
  /// window or a period ends (cheap otherwise: a clock is read every 16 steps).
  void after_step(std::uint64_t steps);
  int threads() const { return current_; }
  /// The most threads it uses: the request, capped at the cores.
  int max_threads() const { return max_; }
  /// {"policy", "requested", "max", "cores", "current", "probes", "switches",
  ///  "single_thread_step_share"}.
  nlohmann::json report() const;

 private:
  using Clock = std::chrono::steady_clock;
  enum class Phase { timing_max, timing_one, settled };
  void use(int threads);
  void begin(Phase phase, std::uint64_t steps, Clock::time_point now);

  int requested_;
  int max_;
  bool adaptive_;
  Settings settings_;
  int current_;
  Phase phase_ = Phase::timing_max;
  Clock::time_point since_;
  bool started_ = false;
  std::uint64_t steps_since_ = 0;
  std::uint64_t last_steps_ = 0;
  double rate_max_ = 0.0;
  std::uint64_t probes_ = 0, switches_ = 0, single_steps_ = 0, all_steps_ = 0;
};

}  // namespace pelletdem
