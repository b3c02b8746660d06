// SPDX-License-Identifier: MIT
#pragma once
/// Reading the JSON input files (scenarios, packing specs, sweeps, calibrations,
/// targets): a file that cannot be opened or parsed, or that repeats a key in
/// one object (where the last one would otherwise win silently), is an
/// InputError naming the pointer.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace pelletdem {

/// Parses `file`; errors name `pointer` (for a missing file or bad JSON) or the pointer of the
/// repeated key.
nlohmann::json read_json_file(const std::filesystem::path& file, const std::string& pointer = "/");

/// Parses `text` with the same duplicate-key check; `source` names it in errors.
nlohmann::json parse_json_strict(const std::string& text, const std::string& source);

}  // namespace pelletdem
