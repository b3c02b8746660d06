// SPDX-License-Identifier: MIT
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>

#include "pelletdem/design.hpp"
#include "pelletdem/error.hpp"
#include "pelletdem/safe_text.hpp"
#include "pelletdem/scenario.hpp"
#include "pelletdem/schema_validation.hpp"
#include "pelletdem/sweep.hpp"

extern const char pelletdem_schema_sweep[];

namespace pelletdem {
namespace {

using Json = nlohmann::json;
namespace fs = std::filesystem;

std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

Json::json_pointer parse_pointer(const std::string& text, const std::string& where) {
  try {
    return Json::json_pointer(text);
  } catch (const Json::exception& e) {
    throw InputError(where, "'" + text + "' is not a JSON pointer");
  }
}

void multiply_value(Json& doc, const std::string& pointer, double factor,
                    const std::string& where) {
  const auto p = parse_pointer(pointer, where);
  if (!doc.contains(p) || !doc[p].is_number())
    throw InputError(where, "the base scenario has no number at " + pointer + " to multiply");
  doc[p] = doc[p].get<double>() * factor;
}

}  // namespace

void set_scenario_value(Json& doc, const std::string& pointer, const Json& value,
                        const std::string& where) {
  const auto p = parse_pointer(pointer, where);
  if (!doc.contains(p) &&
      (!doc.contains(p.parent_pointer()) || !doc[p.parent_pointer()].is_object()))
    throw InputError(
        where, "the scenario has no " + p.parent_pointer().to_string() + " to hold " + pointer);
  doc[p] = value;
}

std::string SweepParameter::display(double value, int digits) const {
  if (!choices.empty()) {
    const auto k = static_cast<std::size_t>(std::llround(value));
    if (k < choices.size())
      return choices[k].is_string() ? choices[k].get<std::string>() : choices[k].dump();
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", digits, value);
  return buf;
}

double SweepParameter::from_unit(double u) const {
  const double lo = *min, hi = *max;
  const double v0 =
      log_scale ? std::exp(std::log(lo) + u * (std::log(hi) - std::log(lo))) : lo + u * (hi - lo);
  if (!integer) return v0;
  // The nearest integer inside the bounds.
  double v = std::round(v0);
  if (v < lo) v = std::ceil(lo);
  if (v > hi) v = std::floor(hi);
  return v;
}

double SweepParameter::to_unit(double value) const {
  const double lo = *min, hi = *max;
  return log_scale ? (std::log(value) - std::log(lo)) / (std::log(hi) - std::log(lo))
                   : (value - lo) / (hi - lo);
}

BaseScenario load_base_scenario(const fs::path& file, PluginRegistry& registry,
                                const std::string& pointer) {
  if (!fs::is_regular_file(file)) throw InputError(pointer, "file not found: " + file.string());
  BaseScenario base;
  base.file = file;
  Scenario s;
  try {
    s = load_scenario_file(file, registry);
  } catch (const InputError& e) {
    throw InputError(pointer, file.filename().string() + ": " + e.what());
  }
  base.base_dir = s.base_dir;
  base.document = s.document;
  return base;
}

void apply_overrides(BaseScenario& base, const Json& overrides, PluginRegistry& registry,
                     const std::string& at) {
  if (overrides.empty()) return;
  Json doc = base.document;
  for (const auto& [pointer, value] : overrides.items())
    set_scenario_value(doc, pointer, value, (Json::json_pointer(at) / pointer).to_string());
  try {
    base.document = load_scenario(doc, base.base_dir, registry).document;
  } catch (const InputError& e) {
    throw InputError(at, "make an invalid scenario: " + std::string(e.what()));
  }
}

std::vector<SweepParameter> parse_sweep_parameters(const Json& array, const std::string& at) {
  std::vector<SweepParameter> out;
  for (std::size_t k = 0; k < array.size(); ++k) {
    const Json& j = array[k];
    const std::string ptr = at + "/" + std::to_string(k);
    SweepParameter p;
    p.pointer = j.value("pointer", "");
    if (j.contains("multiply")) p.multiply = j["multiply"].get<std::vector<std::string>>();
    for (const auto& m : p.multiply) parse_pointer(m, ptr + "/multiply");
    if (!p.pointer.empty()) parse_pointer(p.pointer, ptr + "/pointer");
    p.name = j.value("name", p.pointer.empty() ? "x" + p.multiply.front() : p.pointer);
    if (j.contains("min")) p.min = j["min"].get<double>();
    if (j.contains("max")) p.max = j["max"].get<double>();
    p.log_scale = j.value("scale", "linear") == "log";
    p.integer = j.value("integer", false);
    if (j.contains("values")) p.values = j["values"].get<std::vector<double>>();
    if (j.contains("choices")) {
      if (p.pointer.empty()) throw InputError(ptr + "/choices", "needs a pointer to set");
      if (j.contains("min") || j.contains("max") || j.contains("multiply"))
        throw InputError(ptr + "/choices", "goes without min, max and multiply");
      p.choices = j["choices"].get<std::vector<Json>>();
      p.integer = true;  // the value is an index
      p.min = 0.0;
      p.max = static_cast<double>(p.choices.size() - 1);
      if (p.values.empty()) {
        for (std::size_t c = 0; c < p.choices.size(); ++c)
          p.values.push_back(static_cast<double>(c));
      }
      for (std::size_t v = 0; v < p.values.size(); ++v) {
        const double x = p.values[v];
        if (x != std::floor(x) || x < 0.0 || x > *p.max)
          throw InputError(
              ptr + "/values/" + std::to_string(v),
              "must be an index into choices, 0 to " + std::to_string(p.choices.size() - 1));
      }
    }
    if (p.min.has_value() != p.max.has_value()) throw InputError(ptr, "min and max go together");
    if (p.min && p.choices.empty() && !(*p.min < *p.max))
      throw InputError(ptr + "/max", "must be greater than min");
    if (p.min && p.log_scale && !(*p.min > 0.0))
      throw InputError(ptr + "/min", "must be > 0 for a log scale");
    for (const auto& q : out) {
      if (q.name == p.name)
        throw InputError(ptr + "/name", "duplicate parameter name '" + p.name + "'");
    }
    out.push_back(std::move(p));
  }
  return out;
}

SweepRun make_sweep_run(const BaseScenario& base, const std::vector<SweepParameter>& parameters,
                        const std::vector<double>& values, std::uint64_t seed,
                        std::optional<std::uint64_t> packing_seed, PluginRegistry& registry,
                        const std::string& where) {
  Json doc = base.document;
  for (std::size_t k = 0; k < parameters.size(); ++k) {
    const SweepParameter& p = parameters[k];
    if (!std::isfinite(values[k]))
      throw InputError(where + "/" + std::to_string(k), "is not a finite number");
    if (!p.choices.empty()) {
      const double x = values[k];
      if (x != std::floor(x) || x < 0.0 || x >= static_cast<double>(p.choices.size()))
        throw InputError(where + "/" + std::to_string(k), "must be an index into the choices of " +
                                                              p.name + ", 0 to " +
                                                              std::to_string(p.choices.size() - 1));
      set_scenario_value(doc, p.pointer, p.choices[static_cast<std::size_t>(x)],
                         where + " (" + p.pointer + ")");
    } else if (!p.pointer.empty()) {
      const Json v =
          p.integer ? Json(static_cast<std::int64_t>(std::llround(values[k]))) : Json(values[k]);
      set_scenario_value(doc, p.pointer, v, where + " (" + p.pointer + ")");
    }
    for (const auto& m : p.multiply) multiply_value(doc, m, values[k], where + " (" + m + ")");
  }
  doc["seed"] = seed;
  const bool generated = doc["particles"].contains("generator");
  if (packing_seed) {
    if (!generated)
      throw InputError("/realisations/packing_seeds",
                       "needs a base scenario whose particles come from a generator");
    doc["particles"]["packing_seed"] = *packing_seed;
  } else if (generated && !doc["particles"].contains("packing_seed")) {
    // The strength seed varies alone: the packing stays the base scenario's.
    doc["particles"]["packing_seed"] = base.document["seed"];
  }
  SweepRun run;
  run.values = values;
  for (std::size_t k = 0; k < parameters.size(); ++k)  // the values as the scenario got them
    if (parameters[k].integer) run.values[k] = static_cast<double>(std::llround(values[k]));
  run.seed = seed;
  run.packing_seed = packing_seed;
  run.base_dir = base.base_dir;
  try {
    run.document = load_scenario(doc, base.base_dir, registry).document;
  } catch (const InputError& e) {
    throw InputError(where, "the scenario it makes is invalid: " + std::string(e.what()));
  }
  // The hash covers the packing file's content too: a regenerated packing is a new run.
  std::string identity = run.document.dump();
  if (run.document["particles"].contains("file")) {
    std::ifstream packing(
        base.base_dir / run.document["particles"]["file"]["path"].get<std::string>(),
        std::ios::binary);
    identity += "\npacking:" + fnv1a_hex(std::string(std::istreambuf_iterator<char>(packing), {}));
  }
  run.hash = fnv1a_hex(identity);
  return run;
}

SweepSpec load_sweep_file(const fs::path& file, PluginRegistry& registry) {
  static const Json schema = parse_schema_text(pelletdem_schema_sweep, "sweep");
  const Json doc = load_validated_file(file, schema);
  SweepSpec spec;
  spec.document = doc;
  spec.name = doc["name"].get<std::string>();
  require_safe_name(spec.name, "/name");
  const fs::path dir = fs::absolute(file).parent_path();
  spec.base = load_base_scenario(dir / doc["base"].get<std::string>(), registry, "/base");
  if (doc.contains("overrides"))
    apply_overrides(spec.base, doc["overrides"], registry, "/overrides");
  spec.parameters = parse_sweep_parameters(doc["parameters"], "/parameters");
  const Json& design = doc["design"];
  const std::string type = design["type"].get<std::string>();
  const std::size_t dims = spec.parameters.size();
  if (type == "list") {
    if (!design.contains("values")) throw InputError("/design/values", "is required for a list");
    for (std::size_t i = 0; i < design["values"].size(); ++i) {
      const auto point = design["values"][i].get<std::vector<double>>();
      if (point.size() != dims)
        throw InputError("/design/values/" + std::to_string(i),
                         "has " + std::to_string(point.size()) + " values for " +
                             std::to_string(dims) + " parameters");
      spec.points.push_back(point);
    }
  } else if (type == "grid") {
    std::vector<std::size_t> levels;
    for (std::size_t k = 0; k < dims; ++k) {
      const SweepParameter& p = spec.parameters[k];
      if (!p.values.empty()) {
        levels.push_back(p.values.size());
      } else if (p.min && design.contains("levels")) {
        levels.push_back(design["levels"].get<std::size_t>());
      } else {
        throw InputError("/parameters/" + std::to_string(k),
                         "a grid needs values, or min and max with /design/levels");
      }
    }
    for (const auto& u : full_grid_design(levels)) {
      std::vector<double> point(dims);
      for (std::size_t k = 0; k < dims; ++k) {
        const SweepParameter& p = spec.parameters[k];
        point[k] = p.values.empty() ? p.from_unit(u[k])
                                    : p.values[static_cast<std::size_t>(std::lround(
                                          u[k] * static_cast<double>(p.values.size() - 1)))];
      }
      spec.points.push_back(point);
    }
  } else {
    if (!design.contains("points"))
      throw InputError("/design/points", "is required for a " + type + " design");
    for (std::size_t k = 0; k < dims; ++k) {
      if (!spec.parameters[k].min)
        throw InputError("/parameters/" + std::to_string(k),
                         "a " + type + " design needs min and max");
    }
    const auto n = design["points"].get<std::size_t>();
    const auto seed = design["seed"].get<std::uint64_t>();
    const DesignPoints u = type == "sobol"
                               ? sobol_design(n, static_cast<int>(dims), seed)
                               : latin_hypercube_design(n, static_cast<int>(dims), seed);
    for (const auto& row : u) {
      std::vector<double> point(dims);
      for (std::size_t k = 0; k < dims; ++k) point[k] = spec.parameters[k].from_unit(row[k]);
      spec.points.push_back(point);
    }
  }
  const Json& r = doc.contains("realisations") ? doc["realisations"] : Json::object();
  spec.seeds = r.contains("seeds") ? r["seeds"].get<std::vector<std::uint64_t>>()
                                   : std::vector<std::uint64_t>{spec.base.document["seed"]};
  if (r.contains("packing_seeds"))
    spec.packing_seeds = r["packing_seeds"].get<std::vector<std::uint64_t>>();
  return spec;
}

std::vector<SweepRun> expand_sweep(const SweepSpec& spec, PluginRegistry& registry) {
  std::vector<SweepRun> runs;
  std::vector<std::optional<std::uint64_t>> packings;
  for (auto s : spec.packing_seeds) packings.emplace_back(s);
  if (packings.empty()) packings.emplace_back(std::nullopt);
  for (std::size_t i = 0; i < spec.points.size(); ++i) {
    for (const auto& ps : packings) {
      for (std::uint64_t seed : spec.seeds) {
        const std::string where = spec.document["design"]["type"] == "list"
                                      ? "/design/values/" + std::to_string(i)
                                      : "/design (point " + std::to_string(i) + ")";
        SweepRun run =
            make_sweep_run(spec.base, spec.parameters, spec.points[i], seed, ps, registry, where);
        run.point = i;
        runs.push_back(std::move(run));
      }
    }
  }
  return runs;
}

}  // namespace pelletdem
