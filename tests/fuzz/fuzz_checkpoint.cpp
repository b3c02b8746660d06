// SPDX-License-Identifier: MIT
// Fuzz target: a checkpoint. The input is tried twice: as a whole checkpoint file (magic,
// version, fingerprint, checksum) and, bypassing the checksum, as the payload restored into a
// bonded two-plate run, which then takes steps: a restored state is either refused or runs (a
// RunError is a valid outcome of a nonsense state; a crash is not).
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <pelletdem/checkpoint_file.hpp>
#include <pelletdem/error.hpp>
#include <pelletdem/plugin_registry.hpp>
#include <pelletdem/scenario.hpp>

#include "fuzz_support.hpp"

namespace {
/// PELLETDEM_FUZZ_TRACE=1 prints each input's outcome (for keeping the corpus: a seed meant to
/// restore must say "restored", one meant to be refused must name its reason).
void trace(const char* what) {
  static const bool on = std::getenv("PELLETDEM_FUZZ_TRACE") != nullptr;
  if (on) std::cerr << what << '\n';
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static pelletdem::PluginRegistry& registry = *[] {
    auto* r = new pelletdem::PluginRegistry();  // kept to the end of the process
    r->load_default_locations();
    return r;
  }();
  static const pelletdem::Scenario scenario = pelletdem::load_scenario_file(
      std::filesystem::path(PELLETDEM_FUZZ_DIR) / "checkpoint_scenario.json", registry);
  // As a file, checked against the fingerprint it carries (so the checksum path is reached).
  constexpr std::size_t kHeader = 21 + 4 + 8 + 8;  // magic, version, fingerprint, size
  std::uint64_t fingerprint = 0;
  if (size >= kHeader) std::memcpy(&fingerprint, data + 25, sizeof fingerprint);
  const auto file = pelletdem::fuzz::write_scratch(data, size, ".ckpt");
  try {
    (void)pelletdem::read_checkpoint_file(file, fingerprint);
    trace("file: accepted");
  } catch (const pelletdem::InputError& e) {
    trace((std::string("file: refused: ") + e.what()).c_str());
  }
  // As a payload (a whole checkpoint file's header and checksum skipped), restored and stepped.
  std::size_t offset = 0, length = size;
  if (size >= kHeader + 8 && std::memcmp(data, "PELLETDEM-CHECKPOINT\n", 21) == 0) {
    offset = kHeader;
    length = size - kHeader - 8;
  }
  auto run = pelletdem::build_run(scenario, registry);
  pelletdem::StateReader in(reinterpret_cast<const char*>(data) + offset, length);
  try {
    run.simulation->restore_state(in);
    run.protocol->restore_state(in);
    for (int k = 0; k < 3; ++k) {
      run.simulation->step();
      run.protocol->after_step(*run.simulation);
    }
    trace("payload: restored, 3 steps taken");
  } catch (const pelletdem::StateFormatError& e) {
    trace((std::string("payload: refused: ") + e.what()).c_str());
  } catch (const pelletdem::RunError& e) {
    trace((std::string("payload: run error: ") + e.what()).c_str());
  }
  return 0;
}
