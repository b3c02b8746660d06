// SPDX-License-Identifier: MIT
#include "analyze_fragments_command.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "pelletdem/error.hpp"
#include "pelletdem/format.hpp"
#include "pelletdem/fragments.hpp"
#include "pelletdem/vtk_reader.hpp"

namespace pelletdem::cli {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

/// The time of the first curve.csv sample whose strain reaches `strain`.
double time_at_strain(const fs::path& curve, double strain) {
  std::ifstream in(curve);
  if (!in) throw InputError("--strain", "needs the run's curve.csv (a compression run)");
  std::string line;
  std::getline(in, line);
  int time_col = -1, strain_col = -1, col = 0;
  std::stringstream header(line);
  for (std::string name; std::getline(header, name, ','); ++col) {
    if (name == "time_s") time_col = col;
    if (name == "strain") strain_col = col;
  }
  if (time_col < 0 || strain_col < 0)
    throw InputError(curve.string(), "has no time_s and strain columns");
  while (std::getline(in, line)) {
    std::stringstream row(line);
    double t = 0.0, e = 0.0;
    col = 0;
    for (std::string cell; std::getline(row, cell, ','); ++col) {
      if (col != time_col && col != strain_col) continue;
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      if (end == cell.c_str() || *end != '\0' || !std::isfinite(v))
        throw InputError(curve.string(),
                         "has a time or strain that is not a number: '" + cell + "'");
      (col == time_col ? t : e) = v;
    }
    if (e >= strain) return t;
  }
  throw InputError("--strain", "the run never reached strain " + format_number(strain));
}

std::size_t nearest_frame(const std::vector<VtkSeriesEntry>& frames, double t) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < frames.size(); ++k)
    if (std::abs(frames[k].time - t) < std::abs(frames[best].time - t)) best = k;
  return best;
}

double run_sieve(const fs::path& dir) {
  std::ifstream in(dir / "scenario.json");
  if (!in) return 3.15e-3;
  try {
    const Json s = Json::parse(in);
    const Json::json_pointer p("/analysis/fines_sieve");
    return s.contains(p) ? s[p].get<double>() : 3.15e-3;
  } catch (const Json::exception&) {
    throw InputError((dir / "scenario.json").string(), "is not a readable scenario");
  }
}

}  // namespace

int analyze_fragments_command(const AnalyzeFragmentsOptions& o) {
  const fs::path dir = o.run_dir;
  if (!fs::is_directory(dir)) throw InputError("RUN_DIR", "'" + o.run_dir + "' is not a directory");
  if (!fs::is_regular_file(dir / "particles.pvd"))
    throw InputError("RUN_DIR", "'" + o.run_dir +
                                    "' has no particles.pvd: the run wrote no VTK frames (set "
                                    "/output/vtk_frames to 1 or more)");
  if (o.time && o.strain) throw InputError("--strain", "give --time or --strain, not both");
  const auto frames = read_pvd(dir / "particles.pvd");
  std::size_t k = frames.size() - 1;
  if (o.time) k = nearest_frame(frames, *o.time);
  if (o.strain) k = nearest_frame(frames, time_at_strain(dir / "curve.csv", *o.strain));
  // The bonds and broken-bonds frames of the particle frame's time (each series, if written).
  const auto frame_of = [&](const char* series) {
    if (!fs::is_regular_file(dir / series)) return fs::path();
    const auto list = read_pvd(dir / series);
    const std::size_t b = nearest_frame(list, frames[k].time);
    if (list[b].time != frames[k].time)
      throw InputError((dir / series).string(),
                       "has no frame at t = " + format_number(frames[k].time) + " s");
    return list[b].file;
  };
  const fs::path bonds_file = frame_of("bonds.pvd");
  const fs::path broken_file = bonds_file.empty() ? fs::path() : frame_of("broken_bonds.pvd");
  const double sieve = o.sieve ? *o.sieve : run_sieve(dir);
  if (!(sieve > 0.0) || !std::isfinite(sieve)) throw InputError("--sieve", "must be > 0 m");
  const FragmentAnalysis a =
      analyze_fragments(read_fragment_frame(frames[k].file, bonds_file, broken_file), sieve);
  Json result = fragment_summary(a);
  result.erase("file");
  result["frame"] = frames[k].file.filename().string();
  result["time_s"] = frames[k].time;
  if (!o.csv.empty()) {
    const fs::path csv = o.csv, png = fs::path(o.csv).replace_extension(".png");
    for (const fs::path& f : {csv, png}) {
      if (fs::exists(fs::symlink_status(f)) && !o.overwrite)
        throw InputError("--overwrite",
                         "'" + f.string() + "' exists; pass --overwrite to replace it");
    }
    write_fragments_csv(csv, a);
    result["file"] = csv.string();
    result["plot"] =
        plot_fragment_distribution(csv, png, sieve,
                                   "fragments at t = " + format_number(frames[k].time) + " s, " +
                                       std::to_string(a.fragments.size()) + " pieces")
            ? Json(png.string())
            : Json(nullptr);
  }
  std::cout << result.dump(2) << '\n';
  return 0;
}

}  // namespace pelletdem::cli
