// SPDX-License-Identifier: MIT
// Rigid one-sided plane (plate) with a prescribed velocity (docs/theory.md §2.5):
//   h = (x_i − p_w)·n_w,  δ_n = r_i − h > 0,  contact normal (particle → wall) = −n_w.
#include <boost/dll/alias.hpp>
#include <nlohmann/json.hpp>
#include <pelletdem/error.hpp>
#include <pelletdem/geometry.hpp>

extern const char pelletdem_schema_plane[];

namespace pelletdem {
namespace {

Vec3 to_vec3(const nlohmann::json& a) {
  return Vec3(a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>());
}

class Plane final : public Geometry {
 public:
  void configure(const nlohmann::json& params) override {
    point_ = to_vec3(params.at("point"));
    normal_ = to_vec3(params.at("normal"));
    const double len = normal_.norm();
    if (!(len > 0.0) || !std::isfinite(len))
      throw InputError("/normal", "must be a non-zero vector");
    normal_ /= len;
    velocity_ = to_vec3(params.at("velocity"));
  }
  void detect(const ParticleStore& p, Index wall_index, WallContactBatch& out) const override {
    const Vec3 n = -normal_;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double delta = p.radius[i] - (p.position[i] - point_).dot(normal_);
      if (delta > 0.0) out.push(static_cast<Index>(i), wall_index, n, delta, velocity_);
    }
  }
  void advance(double dt) override { point_ += dt * velocity_; }
  Vec3 anchor() const override { return point_; }
  Vec3 inward_normal() const override { return normal_; }

 private:
  Vec3 point_ = Vec3::Zero();
  Vec3 normal_ = Vec3::UnitZ();
  Vec3 velocity_ = Vec3::Zero();
};

PluginObject* make_plane() {
  return new Plane();
}

}  // namespace
}  // namespace pelletdem

PELLETDEM_PLUGIN_TABLE(pelletdem::PluginEntry{
    pelletdem::PluginKind::geometry, "plane", "1.0.0",
    "Rigid one-sided plane (plate) with prescribed velocity", pelletdem_schema_plane,
    &pelletdem::make_plane})
