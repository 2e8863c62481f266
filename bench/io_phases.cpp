// Times the parse and write phases of `rendezvous run` on one scenario, without the
// simulation (bench/README.md session 12): load_scenario, emit_resolved, and
// write_run_output of a RunResult with the run's shape (every output sample holds each
// robot at its initial state), so the files have the run's sizes.
// Usage: rendezvous_io_phases SCENARIO OUT_DIR
#include <chrono>
#include <cstdio>
#include <string>

#include "rendezvous/io/run_output.hpp"
#include "rendezvous/io/scenario.hpp"

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

int main(int argc, char** argv) {
  using namespace rendezvous;
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SCENARIO OUT_DIR\n", argv[0]);
    return 2;
  }
  auto t0 = std::chrono::steady_clock::now();
  const Scenario sc = load_scenario(argv[1]);
  const double parse = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  const std::string text = emit_resolved(sc);
  const double emit = seconds_since(t0);

  RunResult result;
  const SimulationSetup& s = sc.setup;
  const std::size_t n = s.robots.size();
  const int samples = static_cast<int>(s.stop.duration * s.output.rate_hz + 1.5);
  for (int k = 0; k < samples; ++k) {
    TeamSample ts;
    ts.t = k / s.output.rate_hz;
    for (const RobotSetup& r : s.robots) {
      RobotSample rs;
      const int d = r.model->num_dofs();
      rs.x = r.initial_state;
      rs.q = r.initial_state.head(d);
      rs.qd = r.initial_state.segment(d, d);
      rs.tau = Eigen::VectorXd::Zero(d);
      rs.u = Eigen::VectorXd::Zero(r.model->num_inputs());
      rs.theta_hat = r.initial_theta_hat;
      ts.robots.push_back(std::move(rs));
    }
    result.samples.push_back(std::move(ts));
  }
  result.summary.peak_speed.assign(n, 0.0);
  result.summary.max_theta_hat_norm.assign(n, 0.0);
  result.summary.peak_linear_speed.assign(n, 0.0);
  result.summary.peak_angular_speed.assign(n, 0.0);
  result.summary.peak_input.assign(n, Eigen::VectorXd::Zero(s.robots.front().model->num_inputs()));
  result.engine = "optimised";

  WriteOptions options;
  options.timing = false;
  options.force = true;
  t0 = std::chrono::steady_clock::now();
  write_run_output(argv[2], sc, result, options);
  const double write = seconds_since(t0);
  std::printf("parse %.3f s  emit_resolved %.3f s (%zu bytes)  write_run_output %.3f s\n", parse, emit,
              text.size(), write);
  return 0;
}
