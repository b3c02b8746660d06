// SPDX-License-Identifier: MIT
// The thread governor (docs/performance.md, "A busy machine"): it keeps the thread count whose
// steps are faster, probes again each period, and with the fixed policy never changes the count.
// A stand-in step whose duration depends on the thread count plays the busy and the quiet machine.
#include <omp.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <pelletdem/thread_governor.hpp>
#include <thread>

using pelletdem::ThreadGovernor;

namespace {

/// Steps for `seconds` of wall time; each step sleeps `with_max` or `with_one` microseconds
/// according to the thread count the governor has set.
void step_for(ThreadGovernor& g, double seconds, int with_max, int with_one,
              std::uint64_t first_step = 0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  std::uint64_t steps = first_step;
  while (std::chrono::steady_clock::now() < end) {
    const int us = omp_get_max_threads() > 1 ? with_max : with_one;
    std::this_thread::sleep_for(std::chrono::microseconds(us));
    g.after_step(++steps);
  }
}

const ThreadGovernor::Settings kFast{0.02, 0.1, 1.05};  // windows of 20 ms, probes every 100 ms

/// On one core there is nothing to choose between (the governor caps the team at the cores).
bool one_core() {
  return omp_get_num_procs() < 2;
}

}  // namespace

/// The stand-in steps' timing is the machine's: on a test machine busy with other tests one
/// 20 ms window can be descheduled long enough to reverse a 4x difference. So each scenario gets
/// up to three fresh governors and must come out right in one of them; a governor that chooses
/// wrongly fails all three.
template <class Scenario>
bool in_one_of_three(Scenario scenario) {
  for (int attempt = 0; attempt < 3; ++attempt) {
    const bool right = scenario();
    omp_set_num_threads(1);
    if (right) return true;
    WARN("thread governor scenario: attempt " << attempt + 1 << " disturbed, trying again");
  }
  return false;
}

TEST_CASE("the governor keeps one thread when it steps faster", "[thread_governor]") {
  if (one_core()) return;
  CHECK(in_one_of_three([] {
    ThreadGovernor g(2, true, kFast);
    const bool starts_with_team = g.threads() == 2;
    // A busy machine: the team is 4x slower. After the first probe (two windows of 20 ms) the
    // governor is settled, on one thread, for 100 ms.
    step_for(g, 0.07, 400, 100);
    const bool chose_one = g.threads() == 1;
    step_for(g, 0.3, 400, 100);
    const auto r = g.report();
    return starts_with_team && chose_one && r["probes"].get<int>() >= 2 &&
           r["single_thread_step_share"].get<double>() > 0.5 && r["policy"] == "adaptive";
  }));
}

TEST_CASE("the governor keeps the team when it steps faster", "[thread_governor]") {
  if (one_core()) return;
  CHECK(in_one_of_three([] {
    ThreadGovernor g(2, true, kFast);
    step_for(g, 0.07, 100, 400);  // a quiet machine: the team is faster; settled after the probe
    const bool kept_team = g.threads() == 2;
    step_for(g, 0.3, 100, 400);
    const auto r = g.report();
    // Only the probes' windows ran on one thread: 20 ms of each 140 ms cycle.
    return kept_team && r["probes"].get<int>() >= 2 &&
           r["single_thread_step_share"].get<double>() < 0.25;
  }));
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
  step_for(g, 0.07, 400, 100, 1000000);  // busy; resumed at step 10^6
  CHECK(g.threads() == 1);
  CHECK(g.report()["single_thread_step_share"].get<double>() > 0.5);
  omp_set_num_threads(1);
}
