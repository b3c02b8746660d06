// SPDX-License-Identifier: MIT
#pragma once
/// How a run ended: the `status` of summary.json, as a type inside and as text in the file.
#include <string>

namespace pelletdem {

enum class RunStatus {
  completed,        ///< a free run reached its stop criterion
  failure,          ///< a compression found the specimen's failure (force drop)
  no_failure,       ///< a compression stopped before the specimen failed
  wall_time_limit,  ///< a free run stopped at max_wall_time
  interrupted,      ///< SIGINT or SIGTERM
  unstable,         ///< a RunError (non-finite state, escape, too fast, non-finite KPI)
  io_error,         ///< an output could not be written
};

/// The summary.json text of a status ("no_failure", …).
const char* to_string(RunStatus status);

}  // namespace pelletdem
