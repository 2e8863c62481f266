// Google Benchmark suite of the optimised engine (bench/README.md explains each row).
// Run with bench/run.sh; never part of the test suite.
#include <benchmark/benchmark.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "experiment1.hpp"
#include "rendezvous/fast/fast_simulator.hpp"
#include "rendezvous/fast/spatial.hpp"
#include "rendezvous/graph/generators.hpp"
#include "rendezvous/sim/simulator.hpp"

using namespace rendezvous;

namespace {

long peak_rss_kib() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

// Experiment 1, 60 s, RK4 at 1 kHz: one run on the fast engine.
void BM_Experiment1_Fast(benchmark::State& state) {
  const SimulationSetup s = bench::experiment1(1, 60.0);
  const fast::FastSimulator sim(s);
  long steps = 0;
  for (auto _ : state) {
    const RunSummary r = sim.run();
    steps = r.steps;
    benchmark::DoNotOptimize(r.final_spread);
  }
  state.counters["steps"] = static_cast<double>(steps);
  state.counters["robot_steps_per_s"] =
      benchmark::Counter(6.0 * steps * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Experiment1_Fast)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The same run on the reference Simulator (summary only).
void BM_Experiment1_Reference(benchmark::State& state) {
  const SimulationSetup s = bench::experiment1(1, 60.0);
  const Simulator sim(s);
  for (auto _ : state) benchmark::DoNotOptimize(sim.run().summary.final_spread);
}
BENCHMARK(BM_Experiment1_Reference)->Unit(benchmark::kMillisecond)->Iterations(3);

// The reference's Dormand-Prince 5(4) at rtol 1e-6 (the adaptive path).
void BM_Experiment1_ReferenceDP54(benchmark::State& state) {
  SimulationSetup s = bench::experiment1(1, 60.0);
  s.integrator.kind = IntegratorKind::kDormandPrince54;
  s.integrator.rtol = 1e-6;
  s.integrator.atol = 1e-9;
  const Simulator sim(s);
  long steps = 0;
  for (auto _ : state) {
    const RunSummary r = sim.run().summary;
    steps = r.steps;
  }
  state.counters["steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_Experiment1_ReferenceDP54)->Unit(benchmark::kMillisecond)->Iterations(3);

// Section V's velocity path (scenarios/experiment1.yaml's realism): law (21) on a
// virtual unicycle saturated to a Burger's 0.22 m/s and 2.84 rad/s, a 0.1 s lag, a
// 100 Hz sensor with the estimated rate (5 Hz cut-off); 60 s. range(0) = 0 the
// optimised engine, 1 the reference Simulator (summary only, collision report included).
SimulationSetup velocity_path(std::uint64_t seed) {
  SimulationSetup s = bench::experiment1(seed, 60.0);
  ActuationRealism& a = s.realism.actuation;
  a.command = CommandPath::kVelocity;
  a.max_speed = 0.22;
  a.max_turn_rate = 2.84;
  a.time_constant = 0.1;
  s.realism.sensing.sample_rate_hz = 100.0;
  s.realism.sensing.rate = BearingRateSource::kEstimated;
  s.realism.sensing.rate_cutoff_hz = 5.0;
  s.realism.seed = seed;
  return s;
}

void BM_Experiment1_VelocityPath(benchmark::State& state) {
  const SimulationSetup s = velocity_path(1);
  const bool reference = state.range(0) == 1;
  const std::unique_ptr<fast::FastSimulator> fast_sim =
      reference ? nullptr : std::make_unique<fast::FastSimulator>(s);
  const Simulator ref_sim(s);
  long steps = 0;
  for (auto _ : state) {
    const RunSummary r = reference ? ref_sim.run().summary : fast_sim->run();
    steps = r.steps;
    benchmark::DoNotOptimize(r.final_spread);
  }
  state.counters["steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_Experiment1_VelocityPath)->Arg(0)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_Experiment1_VelocityPath)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);

// range(0) velocity-path runs (seeds 1..) in batches (fast::run_batch) on range(1) threads.
void BM_Sweep_VelocityPath(benchmark::State& state) {
  const int runs = static_cast<int>(state.range(0));
  std::vector<SimulationSetup> setups;
  for (int k = 0; k < runs; ++k) setups.push_back(velocity_path(1 + k));
  fast::FastOptions o;
  o.threads = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(fast::run_batch(setups, o).size());
  state.counters["runs_per_s"] =
      benchmark::Counter(static_cast<double>(runs) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Sweep_VelocityPath)->Args({256, 1})->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// A sweep: range(0) runs of Experiment 1 (60 s each, seeds 1..) in one batch, on
// range(1) threads.
void BM_Sweep_Experiment1(benchmark::State& state) {
  const int runs = static_cast<int>(state.range(0));
  std::vector<SimulationSetup> setups;
  for (int k = 0; k < runs; ++k) setups.push_back(bench::experiment1(1 + k, 60.0));
  fast::FastOptions o;
  o.threads = static_cast<int>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(fast::run_batch(setups, o).size());
  state.counters["runs_per_s"] =
      benchmark::Counter(static_cast<double>(runs) * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Sweep_Experiment1)
    ->Args({256, 1})
    ->Args({256, 2})
    ->Args({10000, 2})
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

// Swarm on a random geometric graph (mean degree 6): time per RK4 step against N.
// range(0) = N, range(1) = threads, range(2) = 0 unicycle / 1 point mass.
void BM_Swarm(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const auto kind = state.range(2) == 0 ? fast::ModelKind::kUnicycle : fast::ModelKind::kPointMass2;
  double edges = 0.0, h = 0.0;
  std::unique_ptr<fast::FastEngine> engine;
  {
    fast::Swarm sw = fast::random_geometric_swarm(n, 6.0, 7);
    edges = static_cast<double>(sw.edges.size());
    // delta = 0.6 m as in the paper; robots start at rest on a density-1 disc graph
    fast::FastProblem p = fast::swarm_problem(sw, kind, 0.6, 1e9, 11);
    sw = fast::Swarm{};
    p.output_rate_hz = 1e-6;  // no output grid inside the timed window
    h = p.step;
    fast::FastOptions o;
    o.threads = threads;
    o.spatial_renumber = 0;  // the swarm is generated in Morton order already
    o.final_spread = false;
    engine = std::make_unique<fast::FastEngine>(std::move(p), o);
  }
  const long steps_per_iter = std::max(1L, 2000000L / n);
  double t = 0.0;
  engine->advance(t += h * 0.5);  // warm-up: one step
  const long steps0 = engine->steps();
  for (auto _ : state) engine->advance(t += h * static_cast<double>(steps_per_iter));
  const double steps = static_cast<double>(engine->steps() - steps0);
  if (engine->summaries()[0].status != RunStatus::kOk) state.SkipWithError("the swarm diverged");
  state.counters["robot_steps_per_s"] =
      benchmark::Counter(static_cast<double>(n) * steps, benchmark::Counter::kIsRate);
  state.counters["s_per_step"] =
      benchmark::Counter(steps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["edges"] = edges;
  state.counters["peak_rss_MiB"] = static_cast<double>(peak_rss_kib()) / 1024.0;
}
BENCHMARK(BM_Swarm)
    ->ArgsProduct({{10, 100, 1000, 10000, 100000, 1000000}, {1}, {0}})
    ->Args({1000000, 2, 0})
    ->Args({1000000, 2, 1})
    ->Args({1000000, 1, 1})
    ->Args({100000, 2, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);

// Swarm graph generators: the symmetric k-nearest-neighbour graph (k = 6) and the
// disc graph (mean degree 6) of N uniform planar points, core library.
void BM_Generator(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const bool knn = state.range(1) == 0;
  const fast::Swarm sw = fast::random_geometric_swarm(n, 6.0, 3);
  Eigen::MatrixXd p(2, n);
  for (int i = 0; i < n; ++i) p.col(i) << sw.x[i], sw.y[i];
  const SensingGraph::Options loose{.allow_disconnected = true};
  long edges = 0;
  for (auto _ : state) {
    const SensingGraph g =
        knn ? k_nearest(p, 6, 1.0, loose) : random_geometric(p, sw.radius, 1.0, loose);
    edges = g.num_edges();
  }
  state.counters["edges"] = static_cast<double>(edges);
  state.SetLabel(knn ? "k_nearest k=6" : "random_geometric degree 6");
}
BENCHMARK(BM_Generator)
    ->ArgsProduct({{1000, 100000, 1000000}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
