// SPDX-License-Identifier: MIT
#pragma once
#include <filesystem>
/// JSON Schema validation (valijson, draft 7) with one-line errors that name
/// the JSON pointer and the rule, and default filling from the schema.
#include <nlohmann/json.hpp>
#include <string>

namespace pelletdem {

/// Throws InputError("<prefix><pointer>", "<rule>") for the most specific violation.
void validate_against_schema(const nlohmann::json& schema, const nlohmann::json& instance,
                             const std::string& pointer_prefix = "");

/// Inserts every missing property that has a "default" in the schema, recursively
/// (objects, arrays with "items", and "#/definitions/..." references).
void apply_schema_defaults(const nlohmann::json& schema, nlohmann::json& instance);

/// Parses embedded schema text; a malformed schema is a programming error (std::logic_error).
nlohmann::json parse_schema_text(const char* text, const std::string& name);

/// Reads a JSON input file (read_json_file: duplicate keys refused), validates it against
/// `schema` and fills the schema's defaults.
nlohmann::json load_validated_file(const std::filesystem::path& file, const nlohmann::json& schema);

}  // namespace pelletdem
