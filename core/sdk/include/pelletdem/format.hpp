// SPDX-License-Identifier: MIT
#pragma once
/// Number formatting for one-line error messages (std::to_string prints 1e-7 as 0.000000).
#include <sstream>
#include <string>

namespace pelletdem {

inline std::string format_number(double value, int digits = 4) {
  std::ostringstream s;
  s.precision(digits);
  s << value;
  return s.str();
}

}  // namespace pelletdem
