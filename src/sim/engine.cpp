#include "rendezvous/sim/engine.hpp"

#include <algorithm>

#include "rendezvous/error.hpp"
#include "rendezvous/fast/fast_simulator.hpp"

namespace rendezvous {

const char* to_string(EngineKind kind) {
  switch (kind) {
    case EngineKind::kAuto: return "auto";
    case EngineKind::kOptimised: return "optimised";
    case EngineKind::kReference: return "reference";
  }
  return "?";
}

EngineKind engine_kind_from_string(std::string_view name) {
  for (EngineKind k : {EngineKind::kAuto, EngineKind::kOptimised, EngineKind::kReference})
    if (name == to_string(k)) return k;
  throw InvalidArgument("engine: expected auto, optimised or reference, got '" +
                        std::string(name.substr(0, 40)) + "'");
}

namespace {

/// Why the optimised engine cannot run `setup` (empty when it can).
std::string optimised_refusal(const SimulationSetup& setup) {
  if (setup.output.record)
    return "the optimised engine does not record time series yet";
  const fast::Support s = fast::FastSimulator::supports(setup);
  return s.supported ? std::string() : s.reason;
}

RunResult run_reference(const SimulationSetup& setup, const Simulator::Progress& progress,
                        std::string note) {
  RunResult r = Simulator(setup).run(progress);
  r.engine = to_string(EngineKind::kReference);
  r.engine_note = std::move(note);
  return r;
}

}  // namespace

RunResult run_simulation(const SimulationSetup& setup, const EngineOptions& options,
                         const Simulator::Progress& progress) {
  require(options.threads >= 1, "engine: threads must be >= 1, got ", options.threads);
  setup.validate();
  if (options.kind == EngineKind::kReference) return run_reference(setup, progress, {});
  const std::string refusal = optimised_refusal(setup);
  if (!refusal.empty()) {
    require(options.kind != EngineKind::kOptimised, "engine optimised: ", refusal);
    return run_reference(setup, progress, "reference engine: " + refusal);
  }
  fast::FastOptions fo;
  fo.threads = options.threads;
  RunResult r;
  r.summary = fast::FastSimulator(setup, fo).run();
  r.engine = to_string(EngineKind::kOptimised);
  return r;
}

std::vector<RunSummary> run_simulations(std::span<const SimulationSetup> setups,
                                        const EngineOptions& options) {
  require(options.threads >= 1, "engine: threads must be >= 1, got ", options.threads);
  std::vector<RunSummary> out;
  out.reserve(setups.size());
  for (const SimulationSetup& s : setups) {
    EngineOptions one = options;
    one.threads = 1;
    SimulationSetup copy = s;
    copy.output.record = false;
    out.push_back(run_simulation(copy, one).summary);
  }
  return out;
}

}  // namespace rendezvous
