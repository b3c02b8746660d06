// SPDX-License-Identifier: MIT
// Cylinder packing generator (plugin "cylinder_packing", docs/theory.md §5): test T17 on the
// Table 3 packings (N exact, radii in range, no overlap, containment, porosity within
// ±1 pp, spheres touching both end plates), determinism, Algorithm A, and rejection
// of infeasible parameters. All five rows run in the hidden "[.long]" case.
#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <pelletdem/error.hpp>
#include <pelletdem/packing_generator.hpp>
#include <pelletdem/schema_validation.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "test_support.hpp"

using namespace pelletdem;

namespace {

/// Rows of Table 3 (data/paper_tables.json, table3_packings), SI units.
struct Table3Row {
  std::size_t count;
  double r_min;     ///< m
  double r_max;     ///< m
  double porosity;  ///< void fraction
  double density;   ///< kg/m³ (Table 3)
};

const Table3Row kTable3[] = {
    {961, 0.33e-3, 0.44e-3, 0.507, 2645},  {2202, 0.23e-3, 0.38e-3, 0.549, 2890},
    {3134, 0.22e-3, 0.35e-3, 0.468, 2450}, {5683, 0.18e-3, 0.30e-3, 0.427, 2580},
    {7965, 0.14e-3, 0.25e-3, 0.582, 3121},
};

constexpr double kCylinderRadius = 3e-3;  // m, schema default diameter / 2
constexpr double kLength = 20e-3;         // m, schema default
constexpr double kPelletMass = 0.737e-3;  // kg (docs/theory.md §5.6)

const nlohmann::json& packing_schema() {
  static const nlohmann::json schema = [] {
    const PluginInfo* info = test::builtin_registry().find(PluginKind::packing, "cylinder_packing");
    if (info == nullptr) throw std::runtime_error("cylinder_packing plugin not loaded");
    return nlohmann::json::parse(info->parameter_schema);
  }();
  return schema;
}

/// Parameters of a row, validated and with every default filled in.
nlohmann::json row_params(const Table3Row& row,
                          const std::string& algorithm = "growth_relaxation") {
  nlohmann::json p = {{"count", row.count},
                      {"min_radius", row.r_min},
                      {"max_radius", row.r_max},
                      {"porosity", row.porosity},
                      {"algorithm", algorithm}};
  validate_against_schema(packing_schema(), p);
  apply_schema_defaults(packing_schema(), p);
  return p;
}

PluginHandle<PackingGenerator> make_generator(const nlohmann::json& params) {
  auto gen = test::builtin_registry().create<PackingGenerator>("cylinder_packing");
  gen->configure(params);
  return gen;
}

std::vector<Sphere> generate(const nlohmann::json& params, std::uint64_t seed,
                             double* seconds = nullptr) {
  auto gen = make_generator(params);
  const auto t0 = std::chrono::steady_clock::now();
  auto spheres = gen->generate(seed);
  if (seconds != nullptr)
    *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return spheres;
}

/// Smallest d_ij / (r_i + r_j) over all pairs closer than 2·r_max (cell grid of edge >= 2·r_max).
double min_distance_ratio(const std::vector<Sphere>& s, double r_max) {
  const double cell = 2.0 * r_max;
  const int nx = static_cast<int>(std::floor(2.0 * kCylinderRadius / cell)) + 1;
  const int nz = static_cast<int>(std::floor(kLength / cell)) + 1;
  auto coord = [&](double v, double lo, int n) {
    return std::min(n - 1, std::max(0, static_cast<int>(std::floor((v - lo) / cell))));
  };
  std::vector<std::vector<std::size_t>> cells(static_cast<std::size_t>(nx) * nx * nz);
  auto index = [&](int x, int y, int z) { return (static_cast<std::size_t>(z) * nx + y) * nx + x; };
  for (std::size_t k = 0; k < s.size(); ++k) {
    const Vec3& p = s[k].position;
    cells[index(coord(p.x(), -kCylinderRadius, nx), coord(p.y(), -kCylinderRadius, nx),
                coord(p.z(), 0.0, nz))]
        .push_back(k);
  }
  double ratio = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec3& p = s[i].position;
    const int cx = coord(p.x(), -kCylinderRadius, nx);
    const int cy = coord(p.y(), -kCylinderRadius, nx);
    const int cz = coord(p.z(), 0.0, nz);
    for (int z = std::max(0, cz - 1); z <= std::min(nz - 1, cz + 1); ++z) {
      for (int y = std::max(0, cy - 1); y <= std::min(nx - 1, cy + 1); ++y) {
        for (int x = std::max(0, cx - 1); x <= std::min(nx - 1, cx + 1); ++x) {
          for (const std::size_t j : cells[index(x, y, z)]) {
            if (j <= i) continue;
            const double d = (s[j].position - p).norm();
            if (d < 2.0 * r_max) ratio = std::min(ratio, d / (s[i].radius + s[j].radius));
          }
        }
      }
    }
  }
  return ratio;
}

struct T17Summary {
  double porosity = 1.0;
  std::size_t bottom_contacts = 0;  ///< spheres with z - r < 0.05·r_min
  std::size_t top_contacts = 0;     ///< spheres with H - z - r < 0.05·r_min
  double density = 0.0;  ///< kg/m³ giving the pellet mass 0.737 g (docs/theory.md §5.6)
};

/// Test T17 (docs/theory.md §8): N exact, r in [r_min, r_max], no overlap, inside the cylinder
/// (1e-12 relative), porosity within ±1 pp, and both end plates touched.
T17Summary check_t17(const std::vector<Sphere>& spheres, std::size_t count, double r_min,
                     double r_max, double target_porosity) {
  T17Summary t;
  REQUIRE(spheres.size() == count);
  double solid = 0.0;
  std::size_t out_of_range = 0;
  std::size_t outside = 0;
  for (const auto& s : spheres) {
    const double r = s.radius;
    if (!(r >= r_min && r <= r_max)) ++out_of_range;
    const double rho = std::hypot(s.position.x(), s.position.y());
    if (!(rho + r <= kCylinderRadius * (1.0 + 1e-12) && s.position.z() - r >= -1e-12 * kLength &&
          s.position.z() + r <= kLength * (1.0 + 1e-12))) {
      ++outside;
    }
    solid += 4.0 / 3.0 * kPi * r * r * r;
    if (s.position.z() - r < 0.05 * r_min) ++t.bottom_contacts;
    if (kLength - s.position.z() - r < 0.05 * r_min) ++t.top_contacts;
  }
  t.porosity = 1.0 - solid / (kPi * kCylinderRadius * kCylinderRadius * kLength);
  t.density = kPelletMass / solid;
  const double ratio = min_distance_ratio(spheres, r_max);
  INFO("N = " << count << ", porosity " << 100.0 * t.porosity << " % (target "
              << 100.0 * target_porosity << " %), min d/(ri+rj) = " << ratio << ", end contacts "
              << t.bottom_contacts << " / " << t.top_contacts << ", density for 0.737 g "
              << t.density << " kg/m3");
  CHECK(out_of_range == 0);
  CHECK(outside == 0);
  CHECK(ratio >= 1.0);
  CHECK(std::abs(t.porosity - target_porosity) <= 0.01);
  CHECK(t.bottom_contacts > 0);
  CHECK(t.top_contacts > 0);
  return t;
}

T17Summary check_row(const Table3Row& row, const std::vector<Sphere>& spheres) {
  const T17Summary t = check_t17(spheres, row.count, row.r_min, row.r_max, row.porosity);
  // Density from the packing (docs/theory.md §5.6) matches Table 3 except the inconsistent 5683 row
  // (A13).
  if (row.count != 5683) {
    INFO("density " << t.density << " kg/m3, Table 3 " << row.density);
    CHECK(std::abs(t.density / row.density - 1.0) < 0.02);
  }
  return t;
}

/// JSON pointer of the InputError that configure() throws, or "" if none.
std::string rejected_pointer(const nlohmann::json& params) {
  auto gen = test::builtin_registry().create<PackingGenerator>("cylinder_packing");
  try {
    gen->configure(params);
  } catch (const InputError& e) {
    return e.pointer();
  }
  return "";
}

}  // namespace

TEST_CASE("cylinder packing: T17 on the two smallest Table 3 rows", "[packing]") {
  for (const auto& row : {kTable3[0], kTable3[1]}) {
    double seconds = 0.0;
    const auto spheres = generate(row_params(row), 1, &seconds);
    INFO("N = " << row.count << " generated in " << seconds << " s");
    check_row(row, spheres);
  }
}

TEST_CASE("cylinder packing: deterministic for a seed", "[packing]") {
  const auto params = row_params(kTable3[0]);
  const auto a = generate(params, 7);
  const auto b = generate(params, 7);
  const auto c = generate(params, 8);
  REQUIRE(a.size() == b.size());
  REQUIRE(a.size() == c.size());
  bool identical = true;
  bool differs = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    identical = identical && a[k].position == b[k].position && a[k].radius == b[k].radius;
    differs = differs || a[k].position != c[k].position || a[k].radius != c[k].radius;
  }
  CHECK(identical);
  CHECK(differs);
}

TEST_CASE("cylinder packing: settling off still gives a valid packing", "[packing]") {
  auto params = row_params(kTable3[0]);
  params["end_face_settling"] = false;
  params["growth_end_layer_fraction"] = 0.0;
  check_t17(generate(params, 3), kTable3[0].count, kTable3[0].r_min, kTable3[0].r_max,
            kTable3[0].porosity);
}

TEST_CASE("cylinder packing: Algorithm A (radius expansion)", "[packing]") {
  const Table3Row& row = kTable3[0];
  SECTION("the Table 3 porosity is out of its reach and it says so") {
    auto gen = make_generator(row_params(row, "radius_expansion"));
    try {
      (void)gen->generate(1);
      FAIL(
          "radius_expansion reached the 961 row's porosity; update the test and the documentation");
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      INFO(what);
      CHECK(what.find("reached porosity") != std::string::npos);
    }
  }
  SECTION("a packing at the porosity it does reach is valid") {
    Table3Row loose = row;
    loose.porosity = 0.67;  // Algorithm A on Poisson-disk nodes reaches about 67 % for 961 spheres
    const auto spheres = generate(row_params(loose, "radius_expansion"), 1);
    check_t17(spheres, loose.count, loose.r_min, loose.r_max, loose.porosity);
  }
}

TEST_CASE("cylinder packing: infeasible parameters are rejected with their pointer", "[packing]") {
  const auto base = row_params(kTable3[0]);
  auto with = [&](const char* key, const nlohmann::json& value) {
    auto p = base;
    p[key] = value;
    return p;
  };
  CHECK(rejected_pointer(base).empty());
  CHECK(rejected_pointer(with("max_radius", 0.3e-3)) == "/max_radius");  // below min_radius
  CHECK(rejected_pointer(with("max_radius", 3.1e-3)) == "/max_radius");  // 2·r_max > diameter
  CHECK(rejected_pointer(with("porosity", 0.76)) ==
        "/porosity");  // less solid than N spheres of r_min
  CHECK(rejected_pointer(with("porosity", 0.3)) ==
        "/porosity");  // more solid than N spheres of r_max
  CHECK(rejected_pointer(with("count", 0)) == "/count");
  CHECK(rejected_pointer(with("algorithm", "lubachevsky")) == "/algorithm");
  auto missing = base;
  missing.erase("min_radius");
  CHECK(rejected_pointer(missing) == "/min_radius");
}

TEST_CASE("cylinder packing: all five Table 3 rows (T17, timing)", "[.long][packing]") {
  for (const auto& row : kTable3) {
    double seconds = 0.0;
    const auto spheres = generate(row_params(row), 1, &seconds);
    INFO("Algorithm B, N = " << row.count << ": " << seconds << " s");
    check_row(row, spheres);
#ifdef NDEBUG
    CHECK(seconds < 60.0);
#endif
  }
}

TEST_CASE("cylinder packing: Algorithm A on all five Table 3 rows", "[.long][packing]") {
  for (const auto& row : kTable3) {
    auto gen = make_generator(row_params(row, "radius_expansion"));
    INFO("Algorithm A, N = " << row.count);
    try {
      check_row(row, gen->generate(1));
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      INFO(what);
      CHECK(what.find("reached porosity") != std::string::npos);
    }
  }
}

TEST_CASE("Target coordination number on a generated Table 3 packing (961 spheres)",
          "[packing][cn]") {
  auto doc = pelletdem::test::bonded_scenario(nlohmann::json::array(), 1.2);
  doc["particles"].erase("inline");
  doc["particles"]["generator"] = {
      {"model", "cylinder_packing"},
      {"params",
       {{"count", 961}, {"min_radius", 0.33e-3}, {"max_radius", 0.44e-3}, {"porosity", 0.507}}}};
  doc["bond"].erase("contact_radius_multiplier");
  for (double cn : {3.49, 4.19, 4.72}) {
    doc["bond"]["target_coordination_number"] = cn;
    auto sim = pelletdem::test::build(doc);
    const double reached = static_cast<double>(sim->bonds.size()) / 961.0;
    INFO("CN requested " << cn << ", reached " << reached << " at CRM "
                         << sim->bond_creation.contact_radius_multiplier);
    CHECK(std::abs(reached - cn) <= 1.0 / 961.0);
    CHECK(sim->bond_creation.contact_radius_multiplier > 1.0);
  }
}
