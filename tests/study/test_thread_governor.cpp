// SPDX-License-Identifier: MIT
// The thread governor (docs/performance.md, "A busy machine"): it keeps the thread count whose
// steps are faster, probes again each period, and with the fixed policy never changes the count.
// The steps are stand-ins whose duration (passed to the governor, as the run driver passes each
// step's measured time) depends on the thread count the governor has set: a busy machine, where
// the team is slower, or a quiet one. The decisions are therefore exact, not timing-dependent.
#include <omp.h>

#include <catch2/catch.hpp>
#include <pelletdem/thread_governor.hpp>

using pelletdem::ThreadGovernor;

namespace {

/// Steps until `seconds` of step time have passed; each step takes `with_max` or `with_one`
/// microseconds according to the thread count the governor has set. Returns the last step.
std::uint64_t step_for(ThreadGovernor& g, double seconds, int with_max, int with_one,
                       std::uint64_t first_step = 0) {
  std::uint64_t steps = first_step;
  for (double t = 0.0; t < seconds;) {
    const double dt = 1e-6 * (omp_get_max_threads() > 1 ? with_max : with_one);
    g.after_step(++steps, dt);
    t += dt;
  }
  return steps;
}

const ThreadGovernor::Settings kFast{0.02, 0.1, 1.2};  // windows of 20 ms, probes every 100 ms

/// On one core there is nothing to choose between (the governor caps the team at the cores).
bool one_core() {
  return omp_get_num_procs() < 2;
}

}  // namespace

TEST_CASE("the governor keeps one thread when it steps faster", "[thread_governor]") {
  if (one_core()) return;
  ThreadGovernor g(2, true, kFast);
  CHECK(g.threads() == 2);
  // A busy machine: the team is 4x slower. After the first probe (two windows of 20 ms) the
  // governor is settled, on one thread, for 100 ms.
  step_for(g, 0.05, 400, 100);
  CHECK(g.threads() == 1);
  step_for(g, 0.3, 400, 100);
  const auto r = g.report();
  CHECK(r["probes"].get<int>() >= 2);
  // Only the probes' team windows ran on two threads: 50 of each cycle's about 1 250 steps.
  CHECK(r["single_thread_step_share"].get<double>() > 0.9);
  CHECK(r["policy"] == "adaptive");
  omp_set_num_threads(1);
}

TEST_CASE("the governor keeps the team when it steps faster", "[thread_governor]") {
  if (one_core()) return;
  ThreadGovernor g(2, true, kFast);
  step_for(g, 0.05, 100, 400);  // a quiet machine: the team is faster; settled after the probe
  CHECK(g.threads() == 2);
  step_for(g, 0.3, 100, 400);
  const auto r = g.report();
  CHECK(r["probes"].get<int>() >= 2);
  // Only the probes' one-thread windows: 50 of each cycle's about 1 250 steps.
  CHECK(r["single_thread_step_share"].get<double>() > 0.0);
  CHECK(r["single_thread_step_share"].get<double>() < 0.06);
  omp_set_num_threads(1);
}

TEST_CASE("the governor keeps the team when one thread is faster by less than the margin",
          "[thread_governor]") {
  if (one_core()) return;
  // One thread 1.15x faster is inside the 1.2 margin: a noisy probe must not take the core away.
  ThreadGovernor g(2, true, kFast);
  step_for(g, 0.3, 115, 100);
  CHECK(g.threads() == 2);
  CHECK(g.report()["single_thread_step_share"].get<double>() < 0.2);
  omp_set_num_threads(1);
}

TEST_CASE("the fixed policy never changes the thread count", "[thread_governor]") {
  if (one_core()) return;
  ThreadGovernor g(2, false, kFast);
  step_for(g, 0.2, 400, 100);
  CHECK(g.threads() == 2);
  CHECK(omp_get_max_threads() == 2);
  CHECK(g.report()["switches"].get<int>() == 0);
  CHECK(g.report()["policy"] == "fixed");
  omp_set_num_threads(1);
}

TEST_CASE("the governor uses at most the cores the process may run on", "[thread_governor]") {
  ThreadGovernor g(1024, true, kFast);
  CHECK(g.max_threads() == omp_get_num_procs());
  CHECK(g.report()["requested"].get<int>() == 1024);
  CHECK(omp_get_max_threads() == omp_get_num_procs());
  omp_set_num_threads(1);
}

TEST_CASE("a resumed run's governor counts from the step it resumes at", "[thread_governor]") {
  if (one_core()) return;
  ThreadGovernor g(2, true, kFast);
  step_for(g, 0.05, 400, 100, 1000000);  // busy; resumed at step 10^6
  CHECK(g.threads() == 1);
  CHECK(g.report()["single_thread_step_share"].get<double>() > 0.5);
  omp_set_num_threads(1);
}
