#pragma once
// Experiment 1 of Section V as the benchmarks use it: the same team the tests build
// (tests/sim/sim_fixtures.hpp, matching scenarios/experiment1_ideal.yaml's team, graph,
// gains and delta: 6 TurtleBot3 Burgers, ring 0-..-5-0 plus chords 0-3, 1-4,
// k_c = 5, gamma = 0.5, a_ij = 1, delta = 0.6 m, RK4 at 1 kHz), with a 50 Hz output
// grid and no recording.
#include <cstdint>

#include "sim/sim_fixtures.hpp"

namespace rendezvous::bench {

inline SimulationSetup experiment1(std::uint64_t seed, double duration = 60.0) {
  SimulationSetup s = testing::experiment1(seed, duration);
  s.integrator.step = 1e-3;
  s.output.rate_hz = 50.0;
  s.output.record = false;
  return s;
}

}  // namespace rendezvous::bench
