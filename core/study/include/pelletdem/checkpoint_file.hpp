// SPDX-License-Identifier: MIT
#pragma once
/// The checkpoint file of a run (`checkpoint.bin` in its output directory; docs/theory.md §1.4):
///
///   "PELLETDEM-CHECKPOINT\n"  magic (21 bytes)
///   uint32   format version (kCheckpointFormat)
///   uint64   fingerprint of the run's scenario.json (FNV-1a of its bytes)
///   uint64   payload size n
///   n bytes  payload: the kernel's state, the protocol's, the run driver's (run_driver.cpp)
///   uint64   FNV-1a of the payload
///
/// written through `checkpoint.bin.tmp` and a rename, so a checkpoint on disk is always whole.
/// Reading refuses another magic, another format version, another scenario, a truncated file
/// and a payload whose checksum does not match, each with its reason.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace pelletdem {

/// 2: the kernel state adds the bonds removed with debris (1 is refused).
/// 3: the run driver keeps its output cadences (ThinningCadence) and the VTK frame counter.
/// 4: each sphere's orientation. 5: the Timoshenko bond state drops its 12 deformation columns.
/// 6: the plate contact histories are sparse (the touching particles only).
/// 7: the bond store drops the second end's force (−F of the first) and the per-mode ratios
///    (computed for output only), and the Timoshenko state its six stiffness columns.
/// 8: the Timoshenko state stores 8 of the 12 accumulated load components (the other 4 follow).
inline constexpr std::uint32_t kCheckpointFormat = 8;
inline constexpr const char* kCheckpointName = "checkpoint.bin";

/// FNV-1a, 64 bit.
std::uint64_t fnv1a(const char* data, std::size_t size,
                    std::uint64_t hash = 14695981039346656037ull);
std::uint64_t fingerprint_of_file(const std::filesystem::path& file);

/// Writes `payload` to `file` atomically (via `<file>.tmp`); throws IoError.
void write_checkpoint_file(const std::filesystem::path& file, std::uint64_t fingerprint,
                           const std::vector<char>& payload);

/// The payload of `file`, checked as above; throws InputError("--resume", reason).
std::vector<char> read_checkpoint_file(const std::filesystem::path& file,
                                       std::uint64_t expected_fingerprint);

}  // namespace pelletdem
