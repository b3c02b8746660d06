// SPDX-License-Identifier: MIT
#pragma once
// Shared by the fuzz targets: a per-process scratch file for the parsers that read files, and
// the expected-error rule. A target returns normally for input it accepts or refuses with one
// of the project's errors; anything else (a crash, a sanitizer report, another exception) is a
// finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace pelletdem::fuzz {

inline std::filesystem::path scratch_file(const char* suffix) {
  return std::filesystem::temp_directory_path() /
         ("pelletdem_fuzz_" + std::to_string(::getpid()) + suffix);
}

inline std::filesystem::path write_scratch(const std::uint8_t* data, std::size_t size,
                                           const char* suffix) {
  const auto file = scratch_file(suffix);
  std::ofstream(file, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return file;
}

}  // namespace pelletdem::fuzz
