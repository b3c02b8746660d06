// SPDX-License-Identifier: MIT
#pragma once
/// Packing files: CSV with a header naming x, y, z, r (metres) and an
/// optional id column, one sphere per line. Errors name the line.
#include <filesystem>
#include <optional>
#include <vector>

#include "pelletdem/packing_generator.hpp"

namespace pelletdem {

/// Reads a packing; throws InputError(pointer, "<file> line N: <what>") on bad content.
/// With `overlap_tolerance`, a pair overlapping by more than that fraction of the smaller radius is
/// an error. An optional `id` column must hold unique non-negative integers; they are returned in
/// `ids` (one per sphere, in row order; left empty without the column) and become the particle
/// ids of every output.
std::vector<Sphere> read_packing_csv(const std::filesystem::path& file, const std::string& pointer,
                                     std::optional<double> overlap_tolerance = std::nullopt,
                                     std::vector<std::uint64_t>* ids = nullptr);
/// Writes `x,y,z,r,id` with 17 significant digits (exact round trip).
void write_packing_csv(const std::filesystem::path& file, const std::vector<Sphere>& spheres);

}  // namespace pelletdem
