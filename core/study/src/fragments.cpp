// SPDX-License-Identifier: MIT
// Fragment analysis (docs/theory.md §7.7).
//
//   fragments   connected components of the graph (spheres, intact bonds), by union–find
//   V, m, c     Σ V_k, Σ m_k, Σ m_k x_k / m   (V_k = 4/3 π r_k³)
//   d_v         (6 V / π)^(1/3)
//   C           Σ V_k [ (x_k − c_V)(x_k − c_V)ᵀ + r_k²/5 · I ] / V   (second moment of the solid
//               spheres' volume about the volume centroid c_V; r²/5 per axis is a solid sphere's
//               own)
//   extents     L_i = 2 sqrt(5 λ_i(C)): the axes of the uniform solid ellipsoid with the same
//               second moment (a sphere of radius r: 2r), largest first
//   sieve size  L_2, the intermediate extent: the smallest square or round aperture the fragment
//               passes lying flat (the convention of sieve analysis for non-spherical particles)
#include "pelletdem/fragments.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <numeric>
#include <stdexcept>

#include "pelletdem/error.hpp"
#include "pelletdem/gnuplot_plot.hpp"

namespace pelletdem {
namespace {

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  std::size_t find(std::size_t i) {
    while (parent_[i] != i) {
      parent_[i] = parent_[parent_[i]];  // path halving
      i = parent_[i];
    }
    return i;
  }
  void unite(std::size_t a, std::size_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);  // the root is the lowest index
  }

 private:
  std::vector<std::size_t> parent_;
};

Fragment measure(const FragmentInput& in, const std::vector<std::size_t>& members) {
  Fragment f;
  f.spheres = members.size();
  Vec3 volume_centre = Vec3::Zero();
  for (const std::size_t k : members) {
    const double v = 4.0 / 3.0 * kPi * std::pow(in.radius[k], 3);
    f.volume += v;
    f.mass += in.mass[k];
    f.centre += in.mass[k] * in.position[k];
    volume_centre += v * in.position[k];
  }
  f.centre /= f.mass;
  volume_centre /= f.volume;
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (const std::size_t k : members) {
    const double v = 4.0 / 3.0 * kPi * std::pow(in.radius[k], 3);
    const Vec3 d = in.position[k] - volume_centre;
    c += v * (d * d.transpose() + in.radius[k] * in.radius[k] / 5.0 * Eigen::Matrix3d::Identity());
  }
  c /= f.volume;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(c, Eigen::EigenvaluesOnly);
  for (int a = 0; a < 3; ++a)  // eigenvalues ascending: largest extent first
    f.extents[static_cast<std::size_t>(a)] =
        2.0 * std::sqrt(5.0 * std::max(eig.eigenvalues()[2 - a], 0.0));
  f.sieve_size = f.extents[1];
  f.equivalent_diameter = std::cbrt(6.0 * f.volume / kPi);
  return f;
}

}  // namespace

FragmentAnalysis analyze_fragments(const FragmentInput& in, double sieve) {
  const std::size_t n = in.position.size();
  if (in.radius.size() != n || in.mass.size() != n || in.second.size() != in.first.size() ||
      in.intact.size() != in.first.size())
    throw std::invalid_argument("fragment analysis: the columns differ in length");
  UnionFind sets(n);
  std::size_t broken = 0;
  for (std::size_t b = 0; b < in.first.size(); ++b) {
    if (in.first[b] >= n || in.second[b] >= n)
      throw std::invalid_argument("fragment analysis: a bond end is out of range");
    if (in.intact[b])
      sets.unite(in.first[b], in.second[b]);
    else
      ++broken;
  }
  // Members of each root, in sphere order.
  std::vector<std::vector<std::size_t>> members_of(n);
  for (std::size_t k = 0; k < n; ++k) members_of[sets.find(k)].push_back(k);
  FragmentAnalysis out;
  out.sieve = sieve;
  std::vector<std::pair<Fragment, std::size_t>> found;  // fragment, its lowest sphere index
  for (std::size_t root = 0; root < n; ++root) {
    if (!members_of[root].empty()) found.emplace_back(measure(in, members_of[root]), root);
  }
  std::stable_sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
    return a.first.mass > b.first.mass || (a.first.mass == b.first.mass && a.second < b.second);
  });
  out.fragment_of.assign(n, 0);
  for (std::size_t f = 0; f < found.size(); ++f) {
    for (const std::size_t k : members_of[found[f].second]) out.fragment_of[k] = f;
    out.total_mass += found[f].first.mass;
    out.fragments.push_back(found[f].first);
  }
  if (out.total_mass > 0.0) {
    out.largest_mass_fraction = out.fragments.front().mass / out.total_mass;
    double fines = 0.0;
    for (const Fragment& f : out.fragments)
      if (f.sieve_size < sieve) fines += f.mass;
    out.fines_mass_fraction = fines / out.total_mass;
  }
  const std::size_t initial = std::max(in.bonds_initial, in.first.size());
  out.damage_fraction = initial > 0 ? static_cast<double>(broken + (initial - in.first.size())) /
                                          static_cast<double>(initial)
                                    : 0.0;
  return out;
}

nlohmann::json fragment_summary(const FragmentAnalysis& a) {
  const Fragment* largest = a.fragments.empty() ? nullptr : &a.fragments.front();
  return nlohmann::json{
      {"count", a.fragments.size()},
      {"single_spheres", std::count_if(a.fragments.begin(), a.fragments.end(),
                                       [](const Fragment& f) { return f.spheres == 1; })},
      {"largest_spheres", largest ? largest->spheres : 0},
      {"largest_mass_fraction", a.largest_mass_fraction},
      {"largest_sieve_size_m", largest ? largest->sieve_size : 0.0},
      {"fines_sieve_m", a.sieve},
      {"fines_mass_fraction", a.fines_mass_fraction},
      {"damage_fraction", a.damage_fraction},
      {"file", "fragments.csv"}};
}

void write_fragments_csv(const std::filesystem::path& file, const FragmentAnalysis& a) {
  std::ofstream out(file);
  out.precision(12);
  out << "fragment,spheres,mass_kg,centre_x_m,centre_y_m,centre_z_m,equivalent_diameter_m,"
         "extent_1_m,extent_2_m,extent_3_m,sieve_size_m,mass_fraction,"
         "mass_fraction_passing\n";
  // Passing fraction at each fragment's sieve size: the mass of every fragment not larger.
  std::vector<std::pair<double, double>> by_size;  // (sieve size, cumulative mass), ascending
  for (const Fragment& f : a.fragments) by_size.emplace_back(f.sieve_size, f.mass);
  std::sort(by_size.begin(), by_size.end());
  for (std::size_t k = 1; k < by_size.size(); ++k) by_size[k].second += by_size[k - 1].second;
  for (std::size_t k = 0; k < a.fragments.size(); ++k) {
    const Fragment& f = a.fragments[k];
    const auto last = std::upper_bound(
        by_size.begin(), by_size.end(), f.sieve_size,
        [](double size, const std::pair<double, double>& e) { return size < e.first; });
    const double passing = std::prev(last)->second;
    out << k << ',' << f.spheres << ',' << f.mass << ',' << f.centre.x() << ',' << f.centre.y()
        << ',' << f.centre.z() << ',' << f.equivalent_diameter << ',' << f.extents[0] << ','
        << f.extents[1] << ',' << f.extents[2] << ',' << f.sieve_size << ','
        << (a.total_mass > 0 ? f.mass / a.total_mass : 0.0) << ','
        << (a.total_mass > 0 ? passing / a.total_mass : 0.0) << '\n';
  }
  out.flush();
  if (!out) throw IoError(file.string());
}

bool plot_fragment_distribution(const std::filesystem::path& csv, const std::filesystem::path& png,
                                double sieve, const std::string& title,
                                const std::filesystem::path& svg) {
  GnuplotPlot plot(png, title, csv, svg);
  if (!plot.ok()) return false;
  // Column 11: sieve size, 12: mass fraction; "smooth cumulative" sorts by size and sums.
  std::fprintf(plot.script(),
               "set xlabel 'sieve size (mm)'\nset ylabel 'cumulative mass fraction passing'\n"
               "set logscale x\nset yrange [0:1.05]\nset grid\nset key top left\n"
               "set arrow 1 from %.10g, graph 0 to %.10g, graph 1 nohead dt 2\n"
               "set label 1 sprintf('fines sieve %%.2f mm', %.10g) at %.10g, graph 0.95 "
               "offset 0.5, 0\n"
               "plot %s every ::1 using ($11*1e3):12 smooth cumulative with steps lw 2 "
               "title 'fragments'\n",
               sieve * 1e3, sieve * 1e3, sieve * 1e3, sieve * 1e3, plot.data().c_str());
  return plot.finish();
}

}  // namespace pelletdem
