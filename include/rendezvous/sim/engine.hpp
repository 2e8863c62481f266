#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "rendezvous/sim/run_result.hpp"
#include "rendezvous/sim/simulation_setup.hpp"
#include "rendezvous/sim/simulator.hpp"

namespace rendezvous {

/// Which implementation of the closed loop runs a setup.
enum class EngineKind {
  kAuto,       ///< the optimised engine where it supports the setup, else the reference (said in
               ///< RunResult::engine_note)
  kOptimised,  ///< the optimised engine (rendezvous::fast); a setup it cannot run is an InvalidArgument
  kReference,  ///< the plain reference Simulator (src/sim/simulator.cpp), the oracle of the tests
};

/// "auto", "optimised", "reference".
const char* to_string(EngineKind kind);
/// Parses to_string()'s names; throws InvalidArgument naming the accepted values.
EngineKind engine_kind_from_string(std::string_view name);

struct EngineOptions {
  EngineKind kind = EngineKind::kAuto;
  int threads = 1;  ///< worker threads (inside one run, or across the runs of a batch)
  /// run_simulation() only: called with each recorded sample as soon as either
  /// engine makes it, in time order (`rendezvous run --foxglove`'s live view).
  Simulator::SampleObserver on_sample;
};

/// The one entry point for a single run, used by `rendezvous run`, the sweep, the
/// Python module and the benchmarks. Validates the setup (throws InvalidArgument
/// naming the bad field). RunResult::engine names the engine that ran and
/// RunResult::engine_note says, in one line, why kAuto did not use the optimised one.
/// With OutputSettings::record the optimised engine records the same time series
/// and Lyapunov summary fields as the reference, through the reference's recording
/// code (ReferenceRecorder; V of (7) step by step through TeamLyapunov and
/// LyapunovTrend, with the reference's bits); docs/simulator.md gives the agreement per
/// quantity.
RunResult run_simulation(const SimulationSetup& setup, const EngineOptions& options = {},
                         const Simulator::Progress& progress = {});

/// Why the optimised engine cannot run `setup`, in one line naming the first
/// unsupported feature; empty when it can.
std::string optimised_refusal(const SimulationSetup& setup);

/// Summaries of many independent runs (a sweep), in the order of `setups`, each as
/// run_simulation() with record = false would give it; results do not depend on
/// options.threads. With kAuto / kOptimised the runs the optimised engine supports
/// are grouped by team shape and each group runs as one fast::run_batch (parallel
/// over options.threads); the others run one by one on the reference, spread over
/// the threads. `engine_note` (optional) receives the first run's fallback line
/// ("reference engine: <reason>"), or stays empty when every run was optimised.
std::vector<RunSummary> run_simulations(std::span<const SimulationSetup> setups,
                                        const EngineOptions& options = {},
                                        std::string* engine_note = nullptr);

}  // namespace rendezvous
