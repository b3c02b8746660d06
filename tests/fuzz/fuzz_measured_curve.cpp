// SPDX-License-Identifier: MIT
// Fuzz target: a measured force–displacement CSV → curve points → KPIs (as `analyze` does).
#include <pelletdem/compression_analysis.hpp>
#include <pelletdem/error.hpp>
#include <pelletdem/measured_curve.hpp>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = pelletdem::fuzz::write_scratch(data, size, "_curve.csv");
  try {
    const auto points = pelletdem::read_measured_curve(file, pelletdem::SpecimenGeometry{});
    (void)pelletdem::analyze_curve(points);
  } catch (const pelletdem::InputError&) {
  }
  return 0;
}
