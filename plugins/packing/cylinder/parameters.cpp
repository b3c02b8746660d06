// SPDX-License-Identifier: MIT
// Reading and feasibility checks of the cylinder packing parameters (docs/theory.md §5.1, §5.3
// step 1: the target solid volume must lie between N·(4/3)π r_min³ and N·(4/3)π r_max³).
#include "parameters.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <pelletdem/error.hpp>
#include <sstream>
#include <string>

namespace pelletdem::cylinder_packing {
namespace {

const nlohmann::json& field(const nlohmann::json& params, const char* key) {
  if (!params.is_object()) throw InputError("", "must be an object");
  const auto it = params.find(key);
  if (it == params.end()) throw InputError(std::string("/") + key, "is required");
  return *it;
}

double number(const nlohmann::json& params, const char* key) {
  const auto& v = field(params, key);
  if (!v.is_number()) throw InputError(std::string("/") + key, "must be a number");
  return v.get<double>();
}

long long integer(const nlohmann::json& params, const char* key) {
  const auto& v = field(params, key);
  if (!v.is_number_integer()) throw InputError(std::string("/") + key, "must be an integer");
  return v.get<long long>();
}

bool boolean(const nlohmann::json& params, const char* key) {
  const auto& v = field(params, key);
  if (!v.is_boolean()) throw InputError(std::string("/") + key, "must be a boolean");
  return v.get<bool>();
}

std::string text(const nlohmann::json& params, const char* key) {
  const auto& v = field(params, key);
  if (!v.is_string()) throw InputError(std::string("/") + key, "must be a string");
  return v.get<std::string>();
}

void require(bool ok, const char* key, const std::string& rule) {
  if (!ok) throw InputError(std::string("/") + key, rule);
}

int bounded_int(const nlohmann::json& params, const char* key, long long lo, long long hi) {
  const long long v = integer(params, key);
  require(v >= lo && v <= hi, key,
          "must be between " + std::to_string(lo) + " and " + std::to_string(hi));
  return static_cast<int>(v);
}

std::string format(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

}  // namespace

Parameters read_parameters(const nlohmann::json& params) {
  Parameters p;
  const long long count = integer(params, "count");
  require(count >= 1 && count <= 100000000, "count", "must be between 1 and 1e8");
  p.count = static_cast<std::size_t>(count);
  p.diameter = number(params, "diameter");
  require(p.diameter > 0.0, "diameter", "must be positive");
  p.length = number(params, "length");
  require(p.length > 0.0, "length", "must be positive");
  p.min_radius = number(params, "min_radius");
  require(p.min_radius > 0.0, "min_radius", "must be positive");
  p.max_radius = number(params, "max_radius");
  require(p.max_radius >= p.min_radius, "max_radius", "must be at least min_radius");
  require(2.0 * p.max_radius < p.diameter, "max_radius", "must be less than diameter/2");
  require(2.0 * p.max_radius <= p.length, "max_radius", "must be at most length/2");
  p.porosity = number(params, "porosity");
  require(p.porosity > 0.0 && p.porosity < 1.0, "porosity", "must lie in (0, 1)");
  p.porosity_tolerance = number(params, "porosity_tolerance");
  require(p.porosity_tolerance > 0.0 && p.porosity_tolerance < 1.0, "porosity_tolerance",
          "must lie in (0, 1)");

  const std::string algorithm = text(params, "algorithm");
  if (algorithm == "growth_relaxation") {
    p.algorithm = Algorithm::growth_relaxation;
  } else if (algorithm == "radius_expansion") {
    p.algorithm = Algorithm::radius_expansion;
  } else {
    throw InputError("/algorithm", "must be 'growth_relaxation' or 'radius_expansion'");
  }
  p.end_face_settling = boolean(params, "end_face_settling");
  p.settling_depth = number(params, "settling_depth");
  require(p.settling_depth >= 0.0, "settling_depth", "must be non-negative");

  GrowthSettings& g = p.growth;
  g.initial_scale = number(params, "growth_initial_scale");
  require(g.initial_scale > 0.0 && g.initial_scale <= 1.0, "growth_initial_scale",
          "must lie in (0, 1]");
  g.scale_step = number(params, "growth_scale_step");
  require(g.scale_step > 0.0 && g.scale_step <= 1.0, "growth_scale_step", "must lie in (0, 1]");
  g.min_scale_step = number(params, "growth_min_scale_step");
  require(g.min_scale_step > 0.0 && g.min_scale_step <= g.scale_step, "growth_min_scale_step",
          "must lie in (0, growth_scale_step]");
  g.relaxation_factor = number(params, "growth_relaxation_factor");
  require(g.relaxation_factor > 0.0 && g.relaxation_factor < 2.0, "growth_relaxation_factor",
          "must lie in (0, 2)");
  g.tolerance = number(params, "growth_tolerance");
  require(g.tolerance > 0.0 && g.tolerance <= 0.1, "growth_tolerance", "must lie in (0, 0.1]");
  g.max_sweeps = bounded_int(params, "growth_max_sweeps", 1, 100000000);
  g.end_layer_fraction = number(params, "growth_end_layer_fraction");
  require(g.end_layer_fraction >= 0.0 && g.end_layer_fraction <= 0.9, "growth_end_layer_fraction",
          "must lie in [0, 0.9]");

  ExpansionSettings& e = p.expansion;
  e.delta_radius_factor = number(params, "expansion_delta_radius_factor");
  require(e.delta_radius_factor > 0.0, "expansion_delta_radius_factor", "must be positive");
  e.min_radius_factor = number(params, "expansion_min_radius_factor");
  require(e.min_radius_factor > 0.0, "expansion_min_radius_factor", "must be positive");
  e.max_radius_factor = number(params, "expansion_max_radius_factor");
  require(e.max_radius_factor > e.min_radius_factor, "expansion_max_radius_factor",
          "must exceed expansion_min_radius_factor");
  e.max_iterations = bounded_int(params, "expansion_max_iterations", 1, 1000000);
  e.poisson_candidates = bounded_int(params, "expansion_poisson_candidates", 1, 10000);
  e.nominal_radius_iterations = bounded_int(params, "expansion_nominal_radius_iterations", 0, 100);

  // Feasibility of the target solid volume with N radii in [r_min, r_max] (docs/theory.md §5.3 step
  // 1).
  const double n = static_cast<double>(p.count);
  const double v_target = p.solid_volume();
  const double v_lo = n * sphere_volume(p.min_radius);
  const double v_hi = n * sphere_volume(p.max_radius);
  const double v_cyl = p.domain().volume();
  if (p.max_radius == p.min_radius) {
    require(std::abs(v_lo - v_target) <= p.porosity_tolerance * v_cyl, "porosity",
            "equal radii give porosity " + format(1.0 - v_lo / v_cyl) +
                ", outside porosity_tolerance of the target");
  } else {
    require(v_target > v_lo && v_target < v_hi, "porosity",
            "target solid volume (1 - porosity)*pi*R^2*H = " + format(v_target) +
                " m^3 must lie strictly between N*(4/3)*pi*min_radius^3 = " + format(v_lo) +
                " m^3 and N*(4/3)*pi*max_radius^3 = " + format(v_hi) + " m^3");
  }
  // No packing of equal or unequal spheres this dense is attainable here.
  require(1.0 - p.porosity <= kPi / std::sqrt(18.0), "porosity",
          "solid fraction 1 - porosity exceeds the densest sphere packing pi/sqrt(18) = 0.7405");
  return p;
}

}  // namespace pelletdem::cylinder_packing
