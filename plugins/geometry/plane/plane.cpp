// SPDX-License-Identifier: MIT
// Rigid one-sided plane (plate) with a prescribed velocity (docs/theory.md §2.5), for walls a
// scenario declares: the SDK's Plane value type behind the Geometry interface.
//   h = (x_i − p_w)·n_w,  δ_n = r_i − h > 0,  contact normal (particle → wall) = −n_w.
#include <boost/dll/alias.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <pelletdem/error.hpp>
#include <pelletdem/geometry.hpp>
#include <stdexcept>

extern const char pelletdem_schema_plane[];

namespace pelletdem {
namespace {

Vec3 to_vec3(const nlohmann::json& a) {
  return Vec3(a.at(0).get<double>(), a.at(1).get<double>(), a.at(2).get<double>());
}

class PlanePlugin final : public Geometry {
 public:
  void configure(const nlohmann::json& params) override {
    plane_.point = to_vec3(params.at("point"));
    Vec3 normal = to_vec3(params.at("normal"));
    const double len = normal.norm();
    if (!(len > 0.0) || !std::isfinite(len))
      throw InputError("/normal", "must be a non-zero vector");
    plane_.normal = normal / len;
    plane_.velocity = to_vec3(params.at("velocity"));
  }
  void detect(const ParticleStore& p, Index wall_index, WallContactBatch& out) const override {
    plane_.detect(p, wall_index, out);
  }
  const Plane* as_plane() const override { return &plane_; }
  void advance(double dt) override { plane_.advance(dt); }
  Vec3 anchor() const override { return plane_.point; }
  std::vector<double> save_state() const override {
    return {plane_.point.x(), plane_.point.y(), plane_.point.z()};  // normal, velocity: constant
  }
  void restore_state(const std::vector<double>& state) override {
    if (state.size() != 3) throw std::invalid_argument("a plane's state is its point (3 values)");
    plane_.point = Vec3(state[0], state[1], state[2]);
  }

 private:
  Plane plane_;
};

PluginObject* make_plane() {
  return new PlanePlugin();
}

}  // namespace
}  // namespace pelletdem

PELLETDEM_PLUGIN_TABLE(pelletdem::PluginEntry{
    pelletdem::PluginKind::geometry, "plane", "1.0.0",
    "Rigid one-sided plane (plate) with prescribed velocity", pelletdem_schema_plane,
    &pelletdem::make_plane})
