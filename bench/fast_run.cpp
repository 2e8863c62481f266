// Whole-program driver for bench/compare.py. Builds Experiment 1 (bench/experiment1.hpp),
// runs it on the chosen engine and prints one JSON object: the initial state, the state
// at each requested time (a run of that duration: the step sequence is the same prefix),
// the summary and the best-of-`repeat` wall time of the full run.
//
//   rendezvous_fast_run --engine fast|reference|reference-dp54 --seed 1 --duration 60
//                       [--times 1,2,5] [--repeat 5] [--rtol 1e-6] [--step 1e-3]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "experiment1.hpp"
#include "rendezvous/fast/fast_simulator.hpp"
#include "rendezvous/sim/simulator.hpp"

using namespace rendezvous;

namespace {

struct Out {
  RunSummary summary;
  std::vector<std::vector<double>> state;
};

Out run_once(const std::string& engine, const SimulationSetup& s, bool want_state = true) {
  Out o;
  if (!want_state && engine != "fast") {
    o.summary = Simulator(s).run().summary;
    return o;
  }
  if (engine == "fast") {
    auto r = fast::FastSimulator(s).run_with_state();
    o.summary = r.summary;
    o.state = r.final_state;
    return o;
  }
  // The reference: recover the final state from its last recorded sample.
  SimulationSetup rs = s;
  rs.output.record = true;
  // the same output rate: the output grid clips the steps
  RunResult r = Simulator(rs).run();
  o.summary = r.summary;
  for (const RobotSample& rb : r.samples.back().robots) {
    std::vector<double> x(rb.x.data(), rb.x.data() + rb.x.size());
    x.insert(x.end(), rb.theta_hat.data(), rb.theta_hat.data() + rb.theta_hat.size());
    o.state.push_back(x);
  }
  return o;
}

void print_state(const std::vector<std::vector<double>>& st) {
  std::printf("[");
  for (std::size_t i = 0; i < st.size(); ++i) {
    std::printf("%s[", i ? "," : "");
    for (std::size_t c = 0; c < st[i].size(); ++c) std::printf("%s%.17g", c ? "," : "", st[i][c]);
    std::printf("]");
  }
  std::printf("]");
}

}  // namespace

int main(int argc, char** argv) {
  std::string engine = "fast";
  std::uint64_t seed = 1;
  double duration = 60.0, rtol = 1e-6, step = 1e-3, output_rate = 0.0;
  int repeat = 5;
  std::vector<double> times;
  CLI::App app{
      "Runs Experiment 1 (bench/experiment1.hpp) on one engine and prints JSON for "
      "bench/compare.py: initial and final states, samples at --times, wall time.",
      "rendezvous_fast_run"};
  app.add_option("--engine", engine, "fast | reference | reference-dp54")
      ->check(CLI::IsMember({"fast", "reference", "reference-dp54"}))
      ->capture_default_str();
  app.add_option("--seed", seed, "initial-pose seed")->capture_default_str();
  app.add_option("--duration", duration, "simulated time [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--repeat", repeat, "timed repetitions, best reported; 0 = run once untimed")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--rtol", rtol, "Dormand-Prince relative tolerance")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--step", step, "RK4 step [s]")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--times", times, "sample times [s], comma separated")->delimiter(',');
  app.add_option("--output-rate", output_rate,
                 "output grid [Hz] that clips the steps (default: the scenario's 50 Hz)")
      ->check(CLI::PositiveNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help: 0; bad usage: 2
  }
  SimulationSetup s = bench::experiment1(seed, duration);
  s.integrator.step = step;
  if (output_rate > 0.0) s.output.rate_hz = output_rate;
  std::string eng = engine;
  if (engine == "reference-dp54") {
    s.integrator.kind = IntegratorKind::kDormandPrince54;
    s.integrator.rtol = rtol;
    s.integrator.atol = rtol * 1e-3;
    eng = "reference";
  }
  std::printf("{\"engine\":\"%s\",\"seed\":%llu,\"duration\":%.17g,\"step\":%.17g,\"initial\":",
              engine.c_str(), static_cast<unsigned long long>(seed), duration, step);
  std::vector<std::vector<double>> init;
  for (const RobotSetup& r : s.robots) {
    std::vector<double> x(r.initial_state.data(), r.initial_state.data() + 5);
    x.push_back(0.0);
    x.push_back(0.0);
    init.push_back(x);
  }
  print_state(init);
  std::printf(",\"samples\":[");
  for (std::size_t k = 0; k < times.size(); ++k) {
    SimulationSetup sk = s;
    sk.stop.duration = times[k];
    const Out o = run_once(eng, sk);
    std::printf("%s{\"t\":%.17g,\"state\":", k ? "," : "", times[k]);
    print_state(o.state);
    std::printf("}");
  }
  std::printf("]");
  double best = 1e300;
  Out full = run_once(eng, s);
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const Out timed = run_once(eng, s, false);
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::min(best, dt);
    if (timed.summary.steps != full.summary.steps) return 3;
  }
  const RunSummary& m = full.summary;
  std::printf(
      ",\"wall_s\":%.9g,\"steps\":%ld,\"rejected\":%ld,\"rendezvous_time\":%.17g,"
      "\"final_spread\":%.17g,\"first_switch_off\":%.17g,\"switches\":%ld,"
      "\"status\":\"%s\",\"final\":",
      best, m.steps, m.rejected_steps, m.rendezvous_time ? *m.rendezvous_time : -1.0, m.final_spread,
      m.first_switch_off_time ? *m.first_switch_off_time : -1.0, m.edge_switches, to_string(m.status));
  print_state(full.state);
  std::printf("}\n");
  return 0;
}
