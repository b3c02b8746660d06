// SPDX-License-Identifier: MIT
// Plugin table of the cylinder packing generator (model "cylinder_packing", kind
// packing): N non-overlapping spheres filling the pellet cylinder at a target
// porosity (docs/theory.md §5), by Algorithm B (growth_relaxation, default) or A
// (radius_expansion).
#include <boost/dll/alias.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <pelletdem/packing_generator.hpp>
#include <pelletdem/random.hpp>
#include <stdexcept>

#include "end_face_settling.hpp"
#include "growth_relaxation.hpp"
#include "packing_check.hpp"
#include "parameters.hpp"
#include "radius_distribution.hpp"
#include "radius_expansion.hpp"

extern const char pelletdem_schema_cylinder_packing[];

namespace pelletdem::cylinder_packing {
namespace {

class CylinderPacking final : public PackingGenerator {
 public:
  void configure(const nlohmann::json& params) override {
    p_ = read_parameters(params);
    configured_ = true;
  }

  std::vector<Sphere> generate(std::uint64_t seed) override {
    if (!configured_)
      throw std::logic_error("cylinder_packing: generate() called before configure()");
    const CylinderDomain domain = p_.domain();
    std::vector<Vec3> x;
    std::vector<double> r;
    if (p_.algorithm == Algorithm::growth_relaxation) {
      Rng rng(seed);
      r = draw_radii(p_.count, p_.min_radius, p_.max_radius, p_.solid_volume(), rng);
      x = grow_and_relax(r, domain, p_.growth, rng);
    } else {
      const auto result = expand_radii(p_.count, p_.min_radius, p_.max_radius, p_.porosity, domain,
                                       p_.expansion, seed);
      for (const auto& s : result.spheres) {
        x.push_back(s.position);
        r.push_back(s.radius);
      }
    }
    if (p_.end_face_settling) settle_end_faces(x, r, domain, p_.settling_depth * p_.max_radius);
    std::vector<Sphere> spheres(x.size());
    for (std::size_t k = 0; k < x.size(); ++k) spheres[k] = Sphere{x[k], r[k]};
    const auto check = check_packing(spheres, domain, p_.min_radius, p_.max_radius, p_.porosity,
                                     p_.porosity_tolerance);
    if (!check.violation.empty()) {
      const char* name =
          p_.algorithm == Algorithm::growth_relaxation ? "growth_relaxation" : "radius_expansion";
      throw std::runtime_error(std::string("cylinder_packing ") + name +
                               ": cannot reach the target: " + check.violation);
    }
    return spheres;
  }

 private:
  Parameters p_;
  bool configured_ = false;
};

PluginObject* make_cylinder_packing() {
  return new CylinderPacking();
}

}  // namespace
}  // namespace pelletdem::cylinder_packing

PELLETDEM_PLUGIN_TABLE(pelletdem::PluginEntry{
    pelletdem::PluginKind::packing, "cylinder_packing", "1.0.0",
    "Non-overlapping spheres filling a cylinder at a target porosity (growth relaxation or radius "
    "expansion)",
    pelletdem_schema_cylinder_packing, &pelletdem::cylinder_packing::make_cylinder_packing})
