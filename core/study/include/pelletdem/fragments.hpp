// SPDX-License-Identifier: MIT
#pragma once
/// Fragments and fines of a broken agglomerate (docs/theory.md §7.7): the connected components of
/// the intact-bond graph (union–find; a sphere without intact bonds is a fragment of one), each
/// with its mass, centre of mass, equivalent-volume diameter, principal extents and sieve size,
/// and the run-level figures: fragment count, largest fragment's mass fraction, fines fraction
/// below a sieve, damage (broken-bond) fraction.
#include <array>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "pelletdem/types.hpp"

namespace pelletdem {

/// The spheres and bonds of one state, as the analysis needs them (SI units).
struct FragmentInput {
  std::vector<Vec3> position;        ///< m
  std::vector<double> radius;        ///< m
  std::vector<double> mass;          ///< kg
  std::vector<Index> first, second;  ///< bond ends (indices into the spheres)
  std::vector<std::uint8_t> intact;  ///< 1 intact, 0 broken, per bond
  std::size_t bonds_initial = 0;     ///< for the damage fraction (0: the bond count)
};

struct Fragment {
  std::size_t spheres = 0;
  double mass = 0.0;                 ///< kg
  Vec3 centre = Vec3::Zero();        ///< centre of mass, m
  double volume = 0.0;               ///< solid volume of its spheres, m³
  double equivalent_diameter = 0.0;  ///< (6V/π)^(1/3), m
  std::array<double, 3> extents{};   ///< principal extents, largest first, m
  double sieve_size = 0.0;           ///< the intermediate extent, m
};

struct FragmentAnalysis {
  std::vector<Fragment> fragments;       ///< largest mass first (ties: lowest sphere index)
  std::vector<std::size_t> fragment_of;  ///< fragment index of each sphere
  double total_mass = 0.0;               ///< kg
  double largest_mass_fraction = 0.0;
  double sieve = 0.0;                ///< m, the fines sieve used
  double fines_mass_fraction = 0.0;  ///< mass in fragments with sieve_size < sieve
  double damage_fraction = 0.0;      ///< broken / initial bonds
};

class Simulation;

/// The simulation's spheres and bonds now: a bond counts as intact if it is, or if it was
/// intact when its particles were removed as debris (removed debris stays whole, in place).
FragmentInput fragment_input(const Simulation& sim);

/// Fragments of `input`; `sieve` (m) sets the fines fraction. Throws std::invalid_argument on
/// inconsistent input (column lengths, a bond end out of range).
FragmentAnalysis analyze_fragments(const FragmentInput& input, double sieve);

/// The run-level figures for summary.json (`fragments` object; units in the keys).
nlohmann::json fragment_summary(const FragmentAnalysis& analysis);

/// fragments.csv: one row per fragment (largest first) with the cumulative mass fraction
/// passing, i.e. the mass-weighted size distribution by sieve size.
void write_fragments_csv(const std::filesystem::path& file, const FragmentAnalysis& analysis);

/// fragments.png from a fragments.csv: the cumulative mass fraction passing against sieve size
/// (log scale, as the paper's Fig. 5), the fines sieve marked, and the same as `svg` (when not
/// empty); false without gnuplot.
bool plot_fragment_distribution(const std::filesystem::path& csv, const std::filesystem::path& png,
                                double sieve, const std::string& title,
                                const std::filesystem::path& svg = {});

}  // namespace pelletdem
