// SPDX-License-Identifier: MIT
#include "pelletdem/protocol.hpp"

#include "pelletdem/compression_protocol.hpp"
#include "pelletdem/error.hpp"
#include "pelletdem/impact_protocol.hpp"
#include "pelletdem/simulation.hpp"

namespace pelletdem {

void Protocol::set_experiment(const std::filesystem::path&, const std::string&) {
  throw InputError("--experiment",
                   "draws an experiment on a compression's stress-strain figure; this run has "
                   "no compression protocol");
}

namespace {

/// Runs to the stop criteria; geometry moves with its prescribed velocities.
class FreeProtocol final : public Protocol {
 public:
  void after_step(const Simulation&) override {}
  bool finished() const override { return false; }
  RunStatus status() const override { return RunStatus::completed; }
  std::string stop_reason() const override { return {}; }
  double planned_steps(const Simulation&) const override { return 0.0; }
  double progress(const Simulation&) const override { return 0.0; }
  nlohmann::json finish(OutputDirectory&, const Simulation&) override {
    return nlohmann::json::object();
  }
};

}  // namespace

std::unique_ptr<Protocol> make_protocol(const ProtocolDefinition& protocol, double fines_sieve,
                                        Simulation& sim) {
  if (protocol.impact) return std::make_unique<ImpactProtocol>(*protocol.impact, fines_sieve, sim);
  if (!protocol.compression) return std::make_unique<FreeProtocol>();
  return std::make_unique<CompressionProtocol>(*protocol.compression, sim);
}

}  // namespace pelletdem
