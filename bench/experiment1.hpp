#pragma once
// Experiment 1 of Section V as the benchmarks use it (scenarios/experiment1.yaml's
// team, graph, gains and delta; the initial poses drawn from `seed` as in
// tests/sim/sim_fixtures.hpp): 6 TurtleBot3 Burgers, ring 0-..-5-0 plus chords 0-3, 1-4,
// k_c = 5, gamma = 0.5, a_ij = 1, delta = 0.6 m, RK4 at 1 kHz, output grid 50 Hz.
#include <cstdint>
#include <memory>
#include <random>
#include <string>

#include "rendezvous/model/unicycle.hpp"
#include "rendezvous/sim/simulation_setup.hpp"

namespace rendezvous::bench {

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

inline SimulationSetup experiment1(std::uint64_t seed, double duration = 60.0) {
  SimulationSetup s;
  std::mt19937_64 rng(seed);
  auto model = std::make_shared<UnicycleModel>(UnicycleParameters::turtlebot3_burger());
  for (int i = 0; i < 6; ++i) {
    RobotSetup r;
    r.name = "tb3_" + std::to_string(i);
    r.model = model;
    r.gains = {5.0, 0.5};
    Eigen::Vector3d pose(uniform(rng, -2.5, 2.5), uniform(rng, -2.5, 2.5),
                         uniform(rng, -3.14159, 3.14159));
    r.initial_state = model->rest_state(pose);
    r.initial_theta_hat = Eigen::VectorXd::Zero(2);
    s.robots.push_back(r);
  }
  std::vector<Edge> edges{{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 0}, {0, 3}, {1, 4}};
  s.graph = std::make_shared<SensingGraph>(6, edges);
  s.sensing.delta = 0.6;
  s.integrator.step = 1e-3;
  s.stop.duration = duration;
  s.output.rate_hz = 50.0;
  s.output.record = false;
  return s;
}

}  // namespace rendezvous::bench
