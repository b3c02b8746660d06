// SPDX-License-Identifier: MIT
#include "pelletdem/thread_governor.hpp"

#include <omp.h>

#include <algorithm>

namespace pelletdem {

ThreadGovernor::ThreadGovernor(int max_threads, bool adaptive, Settings settings)
    : requested_(max_threads < 1 ? 1 : max_threads),
      // More threads than the cores this process may run on only queue behind each other.
      max_(std::min(requested_, std::max(1, omp_get_num_procs()))),
      adaptive_(adaptive && max_ > 1),
      settings_(settings),
      current_(max_) {
  omp_set_num_threads(current_);
}

void ThreadGovernor::use(int threads) {
  if (threads == current_) return;
  current_ = threads;
  ++switches_;
  omp_set_num_threads(threads);
}

void ThreadGovernor::begin(Phase phase) {
  phase_ = phase;
  phase_seconds_ = 0.0;
  phase_steps_ = 0;
}

void ThreadGovernor::after_step(std::uint64_t steps, double step_seconds) {
  if (!started_) {  // a resumed run starts at a large step count: count from here
    started_ = true;
    last_steps_ = steps > 0 ? steps - 1 : 0;
  }
  const std::uint64_t done = steps > last_steps_ ? steps - last_steps_ : 0;
  last_steps_ = steps;
  all_steps_ += done;
  if (current_ == 1) single_steps_ += done;
  if (!adaptive_) return;
  phase_seconds_ += step_seconds;
  phase_steps_ += done;
  const double limit = phase_ == Phase::settled ? settings_.period_s : settings_.window_s;
  if (phase_seconds_ < limit || phase_steps_ < 16) return;
  const double rate = static_cast<double>(phase_steps_) / phase_seconds_;
  switch (phase_) {
    case Phase::timing_max:  // then time one thread
      rate_max_ = rate;
      use(1);
      begin(Phase::timing_one);
      break;
    case Phase::timing_one:  // keep the faster until the next probe
      ++probes_;
      use(rate > settings_.margin * rate_max_ ? 1 : max_);
      begin(Phase::settled);
      break;
    case Phase::settled:  // probe again: the machine's load and the run's cost per step change
      use(max_);
      begin(Phase::timing_max);
      break;
  }
}

nlohmann::json ThreadGovernor::report() const {
  return {{"policy", adaptive_ ? "adaptive" : "fixed"},
          {"requested", requested_},
          {"max", max_},
          {"cores", omp_get_num_procs()},
          {"current", current_},
          {"probes", probes_},
          {"switches", switches_},
          {"single_thread_step_share",
           all_steps_ > 0 ? static_cast<double>(single_steps_) / static_cast<double>(all_steps_)
                          : 0.0}};
}

}  // namespace pelletdem
