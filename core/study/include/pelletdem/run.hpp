// SPDX-License-Identifier: MIT
#pragma once
/// A run at the study level: the kernel's simulation and the protocol that drives it. The
/// simulation knows nothing of protocols; the run driver calls the protocol after each step.
#include <memory>

#include "pelletdem/protocol.hpp"
#include "pelletdem/simulation.hpp"

namespace pelletdem {

struct Run {
  std::unique_ptr<Simulation> simulation;
  std::unique_ptr<Protocol> protocol;  ///< never null after build_run
};

}  // namespace pelletdem
