// SPDX-License-Identifier: MIT
// Checkpoint and restart (docs/theory.md §1.4): a run interrupted half-way and resumed from its
// checkpoint ends bit-identical to the uninterrupted run (state hash and every output file), and
// a checkpoint that does not belong to the run is refused with its reason.
#include <algorithm>
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "pelletdem/checkpoint_file.hpp"
#include "pelletdem/error.hpp"
#include "pelletdem/json_file.hpp"
#include "pelletdem/run_driver.hpp"
#include "pelletdem/scenario.hpp"
#include "test_support.hpp"

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using pelletdem::RunOptions;

const fs::path kFixtures = fs::path(PELLETDEM_SOURCE_DIR) / "tests" / "fixtures" / "sweep";

/// The 120-sphere pellet of the sweep fixtures, with VTK frames so every output kind is compared.
Json pellet() {
  Json doc = pelletdem::read_json_file(kFixtures / "small_pellet_uniaxial.json");
  doc["stop"] = {{"max_wall_time", 3600}};  // no wall-time stop: slow (sanitizer) builds too
  doc["output"] = {{"vtk_frames", 5}, {"force_samples", 400}};
  return doc;
}

/// Runs `scenario` into options.out_dir (quiet), as `pelletdem run` does.
Json run_scenario(const pelletdem::Scenario& scenario, RunOptions options) {
  auto run = pelletdem::build_run(scenario, pelletdem::test::builtin_registry());
  options.quiet = true;
  return pelletdem::run_simulation(scenario, run, options);
}

Json run_in(const fs::path& dir, const Json& doc, std::uint64_t interrupt_at = 0) {
  RunOptions options;
  options.out_dir = dir;
  options.overwrite = true;
  options.interrupt_at_step = interrupt_at;
  return run_scenario(pelletdem::load_scenario(doc, kFixtures, pelletdem::test::builtin_registry()),
                      options);
}

/// `pelletdem run --resume DIR`: the scenario the first segment wrote, continued.
Json resume(const fs::path& dir, int threads = 1) {
  RunOptions options;
  options.out_dir = dir;
  options.resume = true;
  options.threads = threads;
  return run_scenario(
      pelletdem::load_scenario_file(dir / "scenario.json", pelletdem::test::builtin_registry()),
      options);
}

std::string bytes_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// What may differ between two runs of one scenario: wall-clock figures and the resume record.
Json comparable(Json summary) {
  for (const char* key : {"wall_time_s", "steps_per_second", "phase_time_s", "resumed_from_step",
                          "threads", "thread_use"})
    summary.erase(key);
  return summary;
}

std::string resume_error(const fs::path& dir) {
  try {
    (void)resume(dir);
  } catch (const pelletdem::InputError& e) {
    CHECK(e.pointer() == "--resume");
    return e.rule();
  }
  return "(resumed)";
}

}  // namespace

TEST_CASE("a run interrupted half-way and resumed equals the uninterrupted run", "[checkpoint]") {
  const fs::path root = pelletdem::test::scratch_dir("pelletdem_checkpoint");
  fs::remove_all(root);
  const Json straight = run_in(root / "straight", pellet());
  REQUIRE(straight["status"] == "failure");
  const auto steps = straight["steps"].get<std::uint64_t>();
  REQUIRE(straight["bonds_broken"].get<std::size_t>() > 0);

  // Interrupted at the middle (after the first bonds broke) and at an early step; resumed with
  // another thread count too (results do not depend on it).
  for (const std::uint64_t at : {steps / 2, std::uint64_t{1000}}) {
    for (const int threads : {1, 2}) {
      INFO("interrupted at step " << at << ", resumed with " << threads << " threads");
      const fs::path dir = root / ("resumed_" + std::to_string(at) + "_" + std::to_string(threads));
      const Json stopped = run_in(dir, pellet(), at);
      CHECK(stopped["status"] == "interrupted");
      CHECK(stopped["steps"] == at);
      CHECK(stopped["interrupted"]["checkpoint"] == "checkpoint.bin");
      REQUIRE(fs::exists(dir / "checkpoint.bin"));
      const Json resumed = resume(dir, threads);
      CHECK(resumed["resumed_from_step"] == at);
      CHECK(resumed["state_hash"] == straight["state_hash"]);
      CHECK(comparable(resumed) == comparable(straight));
      std::size_t compared = 0;
      for (const auto& entry : fs::directory_iterator(root / "straight")) {
        const std::string name = entry.path().filename().string();
        // Figures are drawn from the compared CSVs; the gnuplot script names its directory.
        const std::string ext = entry.path().extension().string();
        if (name == "summary.json" || name == "progress.json" || name == "pelletdem_run.manifest" ||
            ext == ".png" || ext == ".svg" || ext == ".gp")
          continue;
        INFO(name);
        CHECK(bytes_of(dir / name) == bytes_of(entry.path()));
        ++compared;
      }
      CHECK(compared >= 10);  // scenario, forces, breaks, curve, 2 .pvd, ≥ 2 × 2 frames
    }
  }
}

TEST_CASE("a checkpoint that does not belong to the run is refused with its reason",
          "[checkpoint]") {
  const fs::path root = pelletdem::test::scratch_dir("pelletdem_checkpoint_refused");
  fs::remove_all(root);
  const fs::path dir = root / "run";
  (void)run_in(dir, pellet(), 2000);
  const std::string good = bytes_of(dir / "checkpoint.bin");
  const auto write = [&](const fs::path& file, const std::string& text) {
    std::ofstream(file, std::ios::binary | std::ios::trunc) << text;
  };

  write(dir / "checkpoint.bin", good.substr(0, good.size() / 2));
  CHECK_THAT(resume_error(dir), Catch::Contains("truncated"));
  std::string corrupt = good;
  corrupt[corrupt.size() / 2] ^= 0x5a;
  write(dir / "checkpoint.bin", corrupt);
  CHECK_THAT(resume_error(dir), Catch::Contains("corrupted"));
  std::string version = good;
  version[21] = static_cast<char>(pelletdem::kCheckpointFormat + 1);  // after the magic
  write(dir / "checkpoint.bin", version);
  CHECK_THAT(resume_error(dir), Catch::Contains("format version"));
  write(dir / "checkpoint.bin", "not a checkpoint");
  CHECK_THAT(resume_error(dir), Catch::Contains("is not a pelletdem checkpoint"));

  write(dir / "checkpoint.bin", good);
  const std::string scenario = bytes_of(dir / "scenario.json");
  Json edited = Json::parse(scenario);
  edited["protocol"]["closing_speed"] = 0.03;
  write(dir / "scenario.json", edited.dump(2) + "\n");
  CHECK_THAT(resume_error(dir), Catch::Contains("another scenario.json"));
  write(dir / "scenario.json", scenario);

  fs::remove(dir / "checkpoint.bin");
  CHECK_THAT(resume_error(dir), Catch::Contains("does not exist"));

  // A run that ended on its own has nothing to resume.
  write(dir / "checkpoint.bin", good);
  (void)resume(dir);
  CHECK_THAT(resume_error(dir), Catch::Contains("only an interrupted run can be resumed"));
}

TEST_CASE("periodic checkpoints are whole files and resume like the last one", "[checkpoint]") {
  const fs::path root = pelletdem::test::scratch_dir("pelletdem_checkpoint_periodic");
  fs::remove_all(root);
  auto& registry = pelletdem::test::builtin_registry();
  const auto scenario = pelletdem::load_scenario(pellet(), kFixtures, registry);
  auto run = pelletdem::build_run(scenario, registry);
  RunOptions options;
  options.out_dir = root / "run";
  options.quiet = true;
  options.checkpoint_every_steps = 5000;
  const Json straight = pelletdem::run_simulation(scenario, run, options);
  REQUIRE(fs::exists(options.out_dir / "checkpoint.bin"));
  CHECK_FALSE(fs::exists(options.out_dir / "checkpoint.bin.tmp"));
  // The run finished after its last checkpoint: it is refused, not run twice.
  CHECK_THAT(resume_error(options.out_dir), Catch::Contains("ended with status 'failure'"));
  // Killed outright after that checkpoint (no summary): the resume ends as the run did.
  fs::remove(options.out_dir / "summary.json");
  const Json resumed = resume(options.out_dir);
  CHECK(resumed["resumed_from_step"].get<std::uint64_t>() % 5000 == 0);
  CHECK(resumed["state_hash"] == straight["state_hash"]);
  CHECK(comparable(resumed) == comparable(straight));
}

TEST_CASE("Thinned outputs resume exactly: bonds formed late and a geometry name with a line break",
          "[checkpoint][output]") {
  // Bonds that form after the first frames start their series late; it must thin in step with
  // the particles'. A geometry named across two lines makes a two-line forces.csv header.
  const fs::path root = pelletdem::test::scratch_dir("pelletdem_checkpoint_thinned");
  fs::remove_all(root);
  Json doc = pellet();
  doc["output"] = {{"vtk_frames", 6}, {"force_samples", 30}};
  doc["bond"]["creation_time"] = 3.2e-4;  // s: about the 10th of the first, fine frames
  doc["geometry"] = Json::array({{{"name", "side\nwall"},
                                  {"model", "plane"},
                                  {"material", doc["protocol"]["plate_material"]},
                                  {"params", {{"point", {0.02, 0, 0}}, {"normal", {-1, 0, 0}}}}}});
  const Json straight = run_in(root / "straight", doc);
  REQUIRE(straight["status"] == "failure");
  const auto times_of = [](const fs::path& pvd) {
    std::vector<std::string> times;
    std::ifstream in(pvd);
    for (std::string line; std::getline(in, line);) {
      const auto at = line.find("timestep=\"");
      if (at != std::string::npos)
        times.push_back(line.substr(at + 10, line.find('"', at + 10) - at - 10));
    }
    return times;
  };
  const auto particle_times = times_of(root / "straight" / "particles.pvd");
  const auto bond_times = times_of(root / "straight" / "bonds.pvd");
  REQUIRE(!bond_times.empty());
  REQUIRE(bond_times.size() < particle_times.size());  // the bond series began later
  // Every bond frame is at a particle frame's time, and from the first on, every particle frame
  // has its bond frame.
  const auto first = std::find(particle_times.begin(), particle_times.end(), bond_times.front());
  REQUIRE(first != particle_times.end());
  CHECK(std::vector<std::string>(first, particle_times.end()) == bond_times);
  // Interrupted half-way and resumed: the same files, the two-line header and all.
  const auto steps = straight["steps"].get<std::uint64_t>();
  const Json stopped = run_in(root / "resumed", doc, steps / 2);
  REQUIRE(stopped["status"] == "interrupted");
  const Json resumed = resume(root / "resumed");
  CHECK(resumed["state_hash"] == straight["state_hash"]);
  for (const char* name : {"forces.csv", "particles.pvd", "bonds.pvd", "run.pvd", "curve.csv"}) {
    INFO(name);
    CHECK(bytes_of(root / "resumed" / name) == bytes_of(root / "straight" / name));
  }
}
