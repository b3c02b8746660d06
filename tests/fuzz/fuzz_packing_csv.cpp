// SPDX-License-Identifier: MIT
// Fuzz target: a packing CSV (x,y,z,r[,id] with any header order) → spheres, with the overlap
// check.
#include <pelletdem/error.hpp>
#include <pelletdem/packing_csv.hpp>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = pelletdem::fuzz::write_scratch(data, size, ".csv");
  try {
    std::vector<std::uint64_t> ids;
    (void)pelletdem::read_packing_csv(file, "/particles/file/path", 0.05, &ids);
  } catch (const pelletdem::InputError&) {
  }
  return 0;
}
