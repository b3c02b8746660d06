// SPDX-License-Identifier: MIT
#include "pelletdem/schema_validation.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>
#include <sstream>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validator.hpp>
#include <vector>

#include "pelletdem/error.hpp"
#include "pelletdem/json_file.hpp"

namespace pelletdem {
namespace {

using Json = nlohmann::json;

/// valijson context entries look like "<root>", "[name]" or "[3]".
std::vector<std::string> context_tokens(const std::vector<std::string>& context) {
  std::vector<std::string> out;
  for (const auto& c : context) {
    if (c.size() >= 2 && c.front() == '[' && c.back() == ']') {
      std::string t = c.substr(1, c.size() - 2);
      if (t.size() >= 2 && t.front() == '"' && t.back() == '"') t = t.substr(1, t.size() - 2);
      out.push_back(t);
    }
  }
  return out;
}

/// RFC 6901: '~' is written "~0" and '/' is written "~1" inside a token.
std::string to_pointer(const std::vector<std::string>& tokens) {
  std::string p;
  for (const auto& t : tokens) {
    p += '/';
    for (char c : t) {
      if (c == '~')
        p += "~0";
      else if (c == '/')
        p += "~1";
      else
        p += c;
    }
  }
  return p;
}

const Json* resolve(const Json& root, const Json* node) {
  for (int guard = 0; node && node->is_object() && node->contains("$ref") && guard < 16; ++guard) {
    const std::string ref = (*node)["$ref"].get<std::string>();
    if (ref.rfind("#/", 0) != 0) return node;
    node = &root.at(Json::json_pointer(ref.substr(1)));
  }
  return node;
}

/// The schema that governs the instance at `tokens` (following properties, additionalProperties,
/// items).
const Json* schema_at(const Json& root, const std::vector<std::string>& tokens) {
  const Json* node = resolve(root, &root);
  for (const auto& t : tokens) {
    if (!node || !node->is_object()) return nullptr;
    if (node->contains("properties") && (*node)["properties"].contains(t)) {
      node = &(*node)["properties"][t];
    } else if (node->contains("items") && (*node)["items"].is_object()) {
      node = &(*node)["items"];
    } else if (node->contains("additionalProperties") &&
               (*node)["additionalProperties"].is_object()) {
      node = &(*node)["additionalProperties"];
    } else {
      return nullptr;
    }
    node = resolve(root, node);
  }
  return node;
}

std::string number_text(const Json& v) {
  std::ostringstream s;
  s << v.get<double>();
  return s.str();
}

std::string range_rule(const Json& node) {
  const bool has_lo = node.contains("minimum") || node.contains("exclusiveMinimum");
  const bool has_hi = node.contains("maximum") || node.contains("exclusiveMaximum");
  const bool lo_open = node.contains("exclusiveMinimum");
  const bool hi_open = node.contains("exclusiveMaximum");
  const std::string lo =
      has_lo ? number_text(node.at(lo_open ? "exclusiveMinimum" : "minimum")) : "";
  const std::string hi =
      has_hi ? number_text(node.at(hi_open ? "exclusiveMaximum" : "maximum")) : "";
  if (has_lo && has_hi)
    return "must be in " + std::string(lo_open ? "(" : "[") + lo + ", " + hi +
           (hi_open ? ")" : "]");
  if (has_lo) return std::string("must be ") + (lo_open ? "> " : ">= ") + lo;
  if (has_hi) return std::string("must be ") + (hi_open ? "< " : "<= ") + hi;
  return "is out of range";
}

/// The property name valijson quotes after `marker` ("property '" or "constraints: '"); the name
/// runs to the last quote, so a name containing a quote survives.
std::string quoted_name(const std::string& description, const std::string& marker) {
  const auto begin = description.find(marker);
  const auto end = description.rfind('\'');
  if (begin == std::string::npos || end == std::string::npos || end < begin + marker.size())
    return {};
  return description.substr(begin + marker.size(), end - begin - marker.size());
}

bool is_wrapper(const std::string& d) {
  return d.rfind("Failed to validate", 0) == 0 || d.find("child schema") != std::string::npos;
}

/// Turns one valijson error into (pointer, rule).
std::pair<std::string, std::string> describe(const Json& schema, std::vector<std::string> tokens,
                                             const std::string& d) {
  if (d.find("Missing required property") != std::string::npos) {
    tokens.push_back(quoted_name(d, "property '"));
    return {to_pointer(tokens), "is required"};
  }
  if (d.find("could not be validated using 'properties'") != std::string::npos) {
    tokens.push_back(quoted_name(d, "constraints: '"));
    return {to_pointer(tokens), "unknown key"};
  }
  const Json* node = schema_at(schema, tokens);
  if (node && node->is_object()) {
    if (d.find("'type' constraint") != std::string::npos && node->contains("type")) {
      const Json& t = (*node)["type"];
      return {to_pointer(tokens),
              "must be of type " + (t.is_string() ? t.get<std::string>() : t.dump())};
    }
    if (d.find("enum") != std::string::npos && node->contains("enum")) {
      return {to_pointer(tokens), "must be one of " + (*node)["enum"].dump()};
    }
    if (d.find("Expected number") != std::string::npos)
      return {to_pointer(tokens), range_rule(*node)};
    if (d.find("Array should contain") != std::string::npos) {
      const auto lo = node->value("minItems", 0);
      const auto hi = node->value("maxItems", -1);
      if (lo == hi)
        return {to_pointer(tokens), "must have exactly " + std::to_string(lo) + " items"};
      return {to_pointer(tokens), "must have " + std::to_string(lo) +
                                      (hi >= 0 ? " to " + std::to_string(hi) : " or more") +
                                      " items"};
    }
    if (d.find("String should be no fewer") != std::string::npos)
      return {to_pointer(tokens), "must not be empty"};
    if (d.find("Object should have no fewer") != std::string::npos)
      return {to_pointer(tokens), "must not be empty"};
  }
  return {to_pointer(tokens), d};
}

/// A combinator's own failure (oneOf, if-then-else, not, a property dependency), as opposed to
/// a failure of a value under it.
bool is_combinator_failure(const std::string& d) {
  return d.find("oneOf constraint") != std::string::npos ||
         d.find("exactly one child schema") != std::string::npos ||
         d.find("if-then-else") != std::string::npos ||
         d.find("'not' constraint") != std::string::npos ||
         d.find("Missing dependency") != std::string::npos;
}

struct SchemaError {
  std::vector<std::string> tokens;
  std::string description;
};

/// The presence rule that failed, if one did: a schema object with a `$comment` "presence: …"
/// (the schema's way of stating what `validate` enforces, so editors flag it too) whose
/// combinator failed. Its pointer names the key the rule is about where one is clear: the one
/// missing key, the missing dependency, or the key a `not` forbids; else the object itself.
struct PresenceFailure {
  std::vector<std::string> object, pointer;  ///< the rule's object; the key it is about
  std::string rule;
};

/// The value at `tokens` (object keys, array indices) in the document; null if there is none.
const Json* instance_at(const Json& doc, const std::vector<std::string>& tokens) {
  const Json* at = &doc;
  for (const std::string& t : tokens) {
    if (at->is_object() && at->contains(t)) {
      at = &(*at)[t];
    } else if (at->is_array() && !t.empty() &&
               t.find_first_not_of("0123456789") == std::string::npos &&
               std::stoull(t) < at->size()) {
      at = &(*at)[std::stoull(t)];
    } else {
      return nullptr;
    }
  }
  return at;
}

std::optional<PresenceFailure> failed_presence_rule(const Json& schema,
                                                    const std::vector<SchemaError>& errors,
                                                    const Json& instance) {
  static const std::string marker = "presence: ";
  for (const SchemaError& e : errors) {
    if (!is_combinator_failure(e.description)) continue;
    const Json* node = resolve(schema, schema_at(schema, e.tokens));
    if (!node || !node->is_object() || !node->contains("$comment") ||
        !(*node)["$comment"].is_string())
      continue;
    const std::string comment = (*node)["$comment"].get<std::string>();
    if (comment.rfind(marker, 0) != 0) continue;
    std::vector<std::string> tokens = e.tokens;
    std::string prefix;             // what is wrong with the key named, before the rule
    std::set<std::string> missing;  // keys a branch required, beyond the object's own
    const Json own = node->value("required", Json::array());
    for (const SchemaError& other : errors) {
      if (other.tokens != e.tokens) continue;
      std::string key;
      if (other.description.find("Missing required property") != std::string::npos)
        key = quoted_name(other.description, "property '");
      else if (other.description.find("Missing dependency") != std::string::npos)
        key = quoted_name(other.description, "dependency '");
      if (!key.empty() && std::find(own.begin(), own.end(), key) == own.end()) missing.insert(key);
    }
    if (missing.size() == 1) {
      tokens.push_back(*missing.begin());
      prefix = "is required here: ";
    } else if (e.description.find("'not' constraint") != std::string::npos ||
               e.description.find("if-then-else") != std::string::npos) {
      // The key a `not` forbids (directly or in `else`): the last of its required list that the
      // document has here.
      const Json* here = instance_at(instance, e.tokens);
      for (const char* where : {"not", "else"}) {
        const Json* n = node->contains(where) ? &(*node)[where] : nullptr;
        if (n && std::string(where) == "else" && n->contains("not")) n = &(*n)["not"];
        if (!n || !n->is_object() || !n->contains("required") || !missing.empty()) continue;
        std::string key;
        for (const Json& k : (*n)["required"])
          if (k.is_string() && here && here->is_object() && here->contains(k.get<std::string>()))
            key = k.get<std::string>();
        if (!key.empty()) {
          tokens.push_back(key);
          prefix = "is not allowed here: ";
          break;
        }
      }
    }
    std::string rule = prefix;
    rule.append(comment, marker.size(), std::string::npos);
    return PresenceFailure{e.tokens, tokens, rule};
  }
  return std::nullopt;
}

/// JSON Schema counts a number with a zero fractional part as an integer (2.0 is valid where an
/// integer is asked); valijson does not. The validator sees a copy with such numbers made
/// integers (a number-typed key accepts them too); the document itself is left as written.
Json integral_numbers_as_integers(const Json& v) {
  if (v.is_number_float()) {
    const double x = v.get<double>();
    if (std::isfinite(x) && std::floor(x) == x && std::abs(x) < 9.0e15)
      return Json(static_cast<std::int64_t>(x));
    return v;
  }
  if (v.is_object()) {
    Json out = Json::object();
    for (const auto& [key, value] : v.items()) out[key] = integral_numbers_as_integers(value);
    return out;
  }
  if (v.is_array()) {
    Json out = Json::array();
    for (const auto& value : v) out.push_back(integral_numbers_as_integers(value));
    return out;
  }
  return v;
}

}  // namespace

void validate_against_schema(const Json& schema, const Json& instance_as_written,
                             const std::string& pointer_prefix) {
  const Json instance = integral_numbers_as_integers(instance_as_written);
  valijson::Schema compiled;
  valijson::SchemaParser parser;
  valijson::adapters::NlohmannJsonAdapter schema_adapter(schema);
  // The scenario schema links each built-in plugin's parameter schema (schemas/plugins/) for
  // editors. Here params are validated against the loaded plugin's own embedded schema instead,
  // with the plugin's pointers, so such a link resolves to the empty schema.
  const auto fetch = [](const std::string& uri) -> const Json* {
    return uri.rfind("plugins/", 0) == 0 ? new Json(Json::object()) : nullptr;
  };
  const auto free_document = [](const Json* document) { delete document; };
  parser.populateSchema(schema_adapter, compiled, fetch, free_document);
  valijson::Validator validator;
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter target(instance);
  if (validator.validate(compiled, target, &results)) return;

  std::vector<SchemaError> errors;
  valijson::ValidationResults::Error error;
  while (results.popError(error))
    errors.push_back({context_tokens(error.context), error.description});
  const auto presence = failed_presence_rule(schema, errors, instance);
  // Report the most specific error: the deepest context that is not a wrapper message.
  std::vector<std::string> best_tokens;
  std::string best_description;
  bool found = false;
  bool found_specific = false;
  for (const SchemaError& e : errors) {
    const auto& tokens = e.tokens;
    // A branch's missing key or a combinator's failure is the presence rule's, reported below.
    const bool specific =
        !is_wrapper(e.description) && !is_combinator_failure(e.description) &&
        !(presence && e.description.find("Missing required") != std::string::npos);
    if (found_specific && !specific) continue;
    if (!found || (specific && !found_specific) || tokens.size() > best_tokens.size()) {
      found_specific = found_specific || specific;
      best_tokens = tokens;
      best_description = e.description;
      found = true;
    }
  }
  // A presence rule is reported unless a value deeper inside its object is wrong.
  if (presence) {
    const auto& object = presence->object;
    const bool deeper = found_specific && best_tokens.size() > object.size() &&
                        std::equal(object.begin(), object.end(), best_tokens.begin());
    if (!deeper) {
      const std::string full = pointer_prefix + to_pointer(presence->pointer);
      throw InputError(full.empty() ? "/" : full, presence->rule);
    }
  }
  if (!found)
    throw InputError(pointer_prefix.empty() ? "/" : pointer_prefix, "does not match the schema");
  auto [pointer, rule] = describe(schema, best_tokens, best_description);
  const std::string full = pointer_prefix + pointer;
  throw InputError(full.empty() ? "/" : full, rule);
}

void apply_schema_defaults(const Json& schema, Json& instance) {
  struct Filler {
    const Json& root;
    void fill(const Json* node, Json& value) const {
      node = resolve(root, node);
      if (!node || !node->is_object()) return;
      if (value.is_object() && node->contains("properties")) {
        for (const auto& [key, sub] : (*node)["properties"].items()) {
          const Json* s = resolve(root, &sub);
          // A "default" may sit beside a "$ref" (draft 7 ignores siblings for validation, not for
          // us).
          const Json* with_default = sub.is_object() && sub.contains("default") ? &sub : s;
          if (!value.contains(key) && with_default->is_object() &&
              with_default->contains("default")) {
            value[key] = (*with_default)["default"];
          }
          if (value.contains(key)) fill(s, value[key]);
        }
      }
      if (value.is_object() && node->contains("additionalProperties") &&
          (*node)["additionalProperties"].is_object()) {
        for (auto& [key, sub] : value.items()) {
          if (!(node->contains("properties") && (*node)["properties"].contains(key)))
            fill(&(*node)["additionalProperties"], sub);
        }
      }
      if (value.is_array() && node->contains("items") && (*node)["items"].is_object()) {
        for (auto& item : value) fill(&(*node)["items"], item);
      }
    }
  };
  Filler{schema}.fill(&schema, instance);
}

Json parse_schema_text(const char* text, const std::string& name) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw std::logic_error("embedded schema '" + name + "' is not valid JSON: " + e.what());
  }
}

Json load_validated_file(const std::filesystem::path& file, const Json& schema) {
  Json doc = read_json_file(file);
  validate_against_schema(schema, doc);
  apply_schema_defaults(schema, doc);
  return doc;
}

}  // namespace pelletdem
