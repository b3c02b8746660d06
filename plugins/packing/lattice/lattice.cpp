// SPDX-License-Identifier: MIT
// Simple-cubic lattice packing, optionally jittered from the scenario seed.
// Used for verification cases (bonded blocks, docs/theory.md §8 (T16)/T18) and small demos.
#include <boost/dll/alias.hpp>
#include <nlohmann/json.hpp>
#include <pelletdem/error.hpp>
#include <pelletdem/packing_generator.hpp>
#include <pelletdem/random.hpp>

extern const char pelletdem_schema_lattice[];

namespace pelletdem {
namespace {

class Lattice final : public PackingGenerator {
 public:
  void configure(const nlohmann::json& params) override {
    for (int a = 0; a < 3; ++a) counts_[a] = params.at("counts").at(a).get<int>();
    radius_ = params.at("radius").get<double>();
    spacing_ = params.at("spacing").get<double>();
    jitter_ = params.at("jitter").get<double>();
    const auto& o = params.at("origin");
    origin_ = Vec3(o.at(0).get<double>(), o.at(1).get<double>(), o.at(2).get<double>());
    // Two neighbours may move towards each other by 2·jitter along one axis.
    if (spacing_ < 2.0 * radius_ + 2.0 * jitter_) {
      throw InputError("/spacing",
                       "must be at least 2*radius + 2*jitter so spheres cannot overlap");
    }
  }
  std::vector<Sphere> generate(std::uint64_t seed) override {
    Rng rng(seed);
    std::vector<Sphere> out;
    out.reserve(static_cast<std::size_t>(counts_[0]) * counts_[1] * counts_[2]);
    for (int z = 0; z < counts_[2]; ++z) {
      for (int y = 0; y < counts_[1]; ++y) {
        for (int x = 0; x < counts_[0]; ++x) {
          Vec3 c = origin_ + spacing_ * Vec3(x, y, z);
          if (jitter_ > 0.0) {
            for (int a = 0; a < 3; ++a) c[a] += rng.uniform(-jitter_, jitter_);
          }
          out.push_back(Sphere{c, radius_});
        }
      }
    }
    return out;
  }

 private:
  int counts_[3] = {1, 1, 1};
  double radius_ = 0.0;
  double spacing_ = 0.0;
  double jitter_ = 0.0;
  Vec3 origin_ = Vec3::Zero();
};

PluginObject* make_lattice() {
  return new Lattice();
}

}  // namespace
}  // namespace pelletdem

PELLETDEM_PLUGIN_TABLE(pelletdem::PluginEntry{
    pelletdem::PluginKind::packing, "lattice", "1.0.0",
    "Simple-cubic lattice of equal spheres, optional seeded jitter", pelletdem_schema_lattice,
    &pelletdem::make_lattice})
