// SPDX-License-Identifier: MIT
// Algorithm A — constructive "radius expansion", docs/theory.md §5.2 (an interpretation of the
// GiD sphere-cluster tool used by the paper: delta radius factor 0.2, radius factors
// 0.7/1.3, 900 iterations):
//  1. r_nom sets the radius scale: start radius r_0 = f_min·r_nom, cap f_max·r_nom with
//     f_min = max(0.7, r_min/r_nom), f_max = min(1.3, r_max/r_nom).
//  2. Nodes: Poisson-disk set (Bridson) of spacing h >= 2·r_0 in the cylinder shrunk by
//     r_0, end planes z = r_0 and z = H - r_0 first. h is bisected (fixed seed) to the
//     largest spacing giving at least N nodes; surplus interior nodes are deleted at random.
//  3. Expansion sweeps in random order: r_i <- min(r_i + Δf·r_nom, f_max·r_nom,
//     min_j(d_ij - r_j), R_c - rho_i, z_i, H - z_i) while that grows r_i; stop when no
//     radius grows by more than 1e-6·r_nom in a sweep or after K_max sweeps.
//  4. Porosity is an output; an outer bisection on r_nom approaches the target.
#include "radius_expansion.hpp"

#include <algorithm>
#include <cmath>
#include <pelletdem/random.hpp>
#include <sstream>
#include <stdexcept>

#include "pair_list.hpp"
#include "poisson_disk.hpp"

namespace pelletdem::cylinder_packing {
namespace {

struct NodeSet {
  std::vector<Vec3> nodes;
  double spacing = 0.0;
};

std::vector<Vec3> nodes_for(double r0, double h, const CylinderDomain& domain,
                            const ExpansionSettings& settings, std::uint64_t seed) {
  Rng rng(
      hash_combine(seed, 0x5a17ULL));  // the same stream for every h: count(h) is then reproducible
  return poisson_disk_nodes(domain.max_rho(r0), domain.min_z(r0), domain.max_z(r0), h,
                            settings.poisson_candidates, rng);
}

/// Largest spacing h >= 2·r0 with at least `count` nodes (bisection); empty if 2·r0 gives too few.
NodeSet node_set(std::size_t count, double r0, const CylinderDomain& domain,
                 const ExpansionSettings& settings, std::uint64_t seed) {
  NodeSet best;
  double lo = 2.0 * r0 * (1.0 + 4.0 * kPairMargin);
  auto at_lo = nodes_for(r0, lo, domain, settings, seed);
  if (at_lo.size() < count) return best;
  best = NodeSet{std::move(at_lo), lo};
  double hi = 2.0 * lo;
  while (nodes_for(r0, hi, domain, settings, seed).size() >= count) hi *= 2.0;
  for (int it = 0; it < 30 && hi - lo > 1e-6 * lo; ++it) {
    const double mid = 0.5 * (lo + hi);
    auto nodes = nodes_for(r0, mid, domain, settings, seed);
    if (nodes.size() >= count) {
      lo = mid;
      best = NodeSet{std::move(nodes), mid};
    } else {
      hi = mid;
    }
  }
  return best;
}

/// Deletes random nodes off the end planes until `count` remain (order of the rest kept).
std::vector<Vec3> thin_nodes(std::vector<Vec3> nodes, std::size_t count, double z_lo, double z_hi,
                             Rng& rng) {
  std::vector<std::size_t> interior;
  for (std::size_t k = 0; k < nodes.size(); ++k) {
    if (nodes[k].z() != z_lo && nodes[k].z() != z_hi) interior.push_back(k);
  }
  std::vector<char> keep(nodes.size(), 1);
  std::size_t surplus = nodes.size() - count;
  // Partial Fisher–Yates: the first `surplus` entries of `interior` are deleted.
  for (std::size_t k = 0; k < surplus && k < interior.size(); ++k) {
    const std::size_t pick =
        k + std::min(
                interior.size() - k - 1,
                static_cast<std::size_t>(rng.uniform() * static_cast<double>(interior.size() - k)));
    std::swap(interior[k], interior[pick]);
    keep[interior[k]] = 0;
  }
  std::vector<Vec3> out;
  out.reserve(count);
  for (std::size_t k = 0; k < nodes.size() && out.size() < count; ++k) {
    if (keep[k]) out.push_back(nodes[k]);
  }
  return out;
}

/// Step 3: greedy expansion sweeps on fixed centres. Returns the radii.
std::vector<double> expand(const std::vector<Vec3>& x, double r0, double r_cap, double step,
                           const CylinderDomain& domain, int max_iterations, double r_nom,
                           Rng& rng) {
  const std::size_t n = x.size();
  std::vector<double> r(n, r0);
  // Every pair that can ever touch: d < 2·r_cap.
  PairList list;
  list.build(x, std::vector<double>(n, r_cap), 1.0, 0.0, domain);
  std::vector<std::uint32_t> start(n + 1, 0);
  for (const auto& p : list.pairs()) {
    ++start[p.i + 1];
    ++start[p.j + 1];
  }
  for (std::size_t k = 0; k < n; ++k) start[k + 1] += start[k];
  std::vector<std::uint32_t> adj(start[n]);
  std::vector<double> dist(start[n]);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (const auto& p : list.pairs()) {
      const double d = (x[p.j] - x[p.i]).norm() / (1.0 + 2.0 * kPairMargin);
      adj[fill[p.i]] = p.j;
      dist[fill[p.i]++] = d;
      adj[fill[p.j]] = p.i;
      dist[fill[p.j]++] = d;
    }
  }
  // Largest radius the walls allow at each centre.
  std::vector<double> wall(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double rho = std::hypot(x[k].x(), x[k].y());
    wall[k] =
        std::min({domain.radius * (1.0 - kWallMargin) - rho, x[k].z() - kWallMargin * domain.length,
                  domain.length * (1.0 - kWallMargin) - x[k].z()});
  }
  std::vector<std::uint32_t> order(n);
  for (std::size_t k = 0; k < n; ++k) order[k] = static_cast<std::uint32_t>(k);
  for (int sweep = 0; sweep < max_iterations; ++sweep) {
    for (std::size_t k = n; k > 1; --k) {
      const std::size_t j =
          std::min(k - 1, static_cast<std::size_t>(rng.uniform() * static_cast<double>(k)));
      std::swap(order[k - 1], order[j]);
    }
    double largest_growth = 0.0;
    for (const std::uint32_t i : order) {
      double rf = std::min({r[i] + step, r_cap, wall[i]});
      for (std::uint32_t e = start[i]; e < start[i + 1]; ++e)
        rf = std::min(rf, dist[e] - r[adj[e]]);
      if (rf > r[i]) {
        largest_growth = std::max(largest_growth, rf - r[i]);
        r[i] = rf;
      }
    }
    if (largest_growth <= 1e-6 * r_nom) break;
  }
  return r;
}

}  // namespace

ExpansionResult expand_radii(std::size_t count, double r_min, double r_max, double target_porosity,
                             const CylinderDomain& domain, const ExpansionSettings& settings,
                             std::uint64_t seed) {
  ExpansionResult best;
  bool have_best = false;
  bool any_nodes = false;
  // Cache of the node set per start radius r_0 (most r_nom share r_0 = r_min).
  double cached_r0 = -1.0;
  NodeSet cached;
  auto attempt = [&](double r_nom) -> double {
    const double f_min = std::max(settings.min_radius_factor, r_min / r_nom);
    const double f_max = std::min(settings.max_radius_factor, r_max / r_nom);
    const double r0 = f_min * r_nom;
    const double r_cap = std::min(r_max, f_max * r_nom);
    if (r0 != cached_r0) {
      cached = node_set(count, r0, domain, settings, seed);
      cached_r0 = r0;
    }
    if (cached.nodes.size() < count) return -1.0;  // too few nodes: r_nom too large
    any_nodes = true;
    Rng rng(hash_combine(seed, 0xe7a9ULL));
    auto x = thin_nodes(cached.nodes, count, domain.min_z(r0), domain.max_z(r0), rng);
    auto r = expand(x, r0, r_cap, settings.delta_radius_factor * r_nom, domain,
                    settings.max_iterations, r_nom, rng);
    double solid = 0.0;
    for (const double v : r) solid += sphere_volume(v);
    const double porosity = 1.0 - solid / domain.volume();
    if (!have_best ||
        std::abs(porosity - target_porosity) < std::abs(best.porosity - target_porosity)) {
      have_best = true;
      best.spheres.clear();
      for (std::size_t k = 0; k < count; ++k)
        best.spheres.push_back(Sphere{x[k], std::max(r_min, r[k])});
      best.porosity = porosity;
      best.nominal_radius = r_nom;
      best.node_spacing = cached.spacing;
    }
    return porosity;
  };
  // Outer loop (step 4): porosity falls as r_nom grows (larger radii, larger steps).
  // Bisect r_nom between r_min/f_max and r_max/f_min; keep the attempt closest to the target.
  // A failed attempt (too few nodes) also means r_nom is too large.
  double lo = r_min / settings.max_radius_factor;
  double hi = r_max / settings.min_radius_factor;
  const double start =
      r_max / settings.max_radius_factor;  // the GiD nominal radius (docs/theory.md §5.2 step 1)
  const double p_start = attempt(start);
  if (p_start >= 0.0 && p_start > target_porosity) {
    lo = start;  // too porous at the GiD nominal radius: search larger r_nom
  } else {
    hi = start;
  }
  for (int it = 0; it < settings.nominal_radius_iterations; ++it) {
    const double mid = 0.5 * (lo + hi);
    const double p = attempt(mid);
    if (p < 0.0 || p < target_porosity) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  if (!any_nodes) {
    std::ostringstream msg;
    msg << "cylinder_packing radius_expansion: no nominal radius gives " << count
        << " Poisson-disk nodes of spacing 2*r_min in the cylinder";
    throw std::runtime_error(msg.str());
  }
  return best;
}

}  // namespace pelletdem::cylinder_packing
