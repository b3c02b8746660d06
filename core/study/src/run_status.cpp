// SPDX-License-Identifier: MIT
#include "pelletdem/run_status.hpp"

namespace pelletdem {

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::completed:
      return "completed";
    case RunStatus::failure:
      return "failure";
    case RunStatus::no_failure:
      return "no_failure";
    case RunStatus::wall_time_limit:
      return "wall_time_limit";
    case RunStatus::interrupted:
      return "interrupted";
    case RunStatus::unstable:
      return "unstable";
    case RunStatus::io_error:
      return "io_error";
  }
  return "unknown";
}

}  // namespace pelletdem
