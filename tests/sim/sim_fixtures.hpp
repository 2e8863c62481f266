#pragma once

// Small team builders shared by the simulator tests.

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "rendezvous/graph/sensing_graph.hpp"
#include "rendezvous/model/point_mass.hpp"
#include "rendezvous/model/two_link_arm.hpp"
#include "rendezvous/model/unicycle.hpp"
#include "rendezvous/sim/simulation_setup.hpp"

namespace rendezvous::testing {

/// Scenarios (YAML) whose values are finite but overflow during the run, found by
/// mutating the shipped scenarios (issue 15): each must end as diverged, never throw.
/// The first element names the mutation; `noise_std_deg` needs the realism path
/// (reference engine only).
inline std::vector<std::pair<std::string, std::string>> overflowing_scenarios() {
  const auto two = [](const std::string& model_a, const std::string& rest) {
    return "name: overflow\nrobots:\n  - {name: a, model: {type: point_mass" + model_a +
           "}, initial_pose: [0, 0]}\n  - {name: b, model: {type: point_mass}, initial_pose: [1, "
           "0.5]}\nsimulation: {duration: 2}\n" +
           rest;
  };
  const std::string path = "graph: {type: path}\n";
  return {
      {"mass 1e-300", two(", mass: 1e-300", path)},
      {"k_c 1e200", two("", path + "controller: {k_c: 1e200}\n")},
      {"gravity 1e308", two(", gravity: 1e308", path)},
      {"drag 1e308", two(", drag: 1e308", path)},
      {"edge weight 1e308", two("", "graph: {type: edges, edges: [[0, 1, 1e308]]}\n")},
      {"noise_std_deg 1e308", two("", path + "realism: {sensing: {noise_std_deg: 1e308}}\n")},
  };
}

/// The project's 6-node stand-in for Fig. 2: a ring plus the chords 0-3 and 1-4.
inline std::shared_ptr<const SensingGraph> six_node_graph() {
  std::vector<Edge> edges{{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 0}, {0, 3}, {1, 4}};
  return std::make_shared<SensingGraph>(6, edges);
}

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/// Experiment 1 of Section V: six Burgers, k_c = 5, gamma = 0.5, a_ij = 1,
/// delta = 0.6 m, qd(0) = 0, theta_hat(0) = 0, random poses in a 5 m box.
inline SimulationSetup experiment1(std::uint64_t seed, double duration = 30.0) {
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
  s.graph = six_node_graph();
  s.sensing.delta = 0.6;
  s.stop.duration = duration;
  s.output.rate_hz = 20.0;
  return s;
}

/// N planar point masses with heterogeneous masses on a ring.
inline SimulationSetup point_masses(int n, std::uint64_t seed, double delta, double duration) {
  SimulationSetup s;
  std::mt19937_64 rng(seed);
  std::vector<Edge> edges;
  for (int i = 0; i < n; ++i) edges.push_back({i, (i + 1) % n});
  s.graph = std::make_shared<SensingGraph>(n, edges);
  for (int i = 0; i < n; ++i) {
    PointMassParameters p;
    p.mass = uniform(rng, 0.5, 2.0);
    auto model = std::make_shared<PointMassModel>(p);
    RobotSetup r;
    r.name = "pm_" + std::to_string(i);
    r.model = model;
    r.gains = {2.0, 0.5};
    Eigen::Vector2d q(uniform(rng, -3, 3), uniform(rng, -3, 3));
    r.initial_state = model->rest_state(q);
    r.initial_theta_hat = Eigen::VectorXd::Zero(model->num_params());
    s.robots.push_back(r);
  }
  s.sensing.delta = delta;
  s.stop.duration = duration;
  s.output.rate_hz = 20.0;
  return s;
}

/// A team of n robots from make(i), on a ring with chords (i, i + 3) and weights in
/// [0.5, 2], poses in a 10 m box, random velocities and theta_hat; delta = 1e-3, so
/// every edge is active.
template <class Make>
inline SimulationSetup team(int n, std::uint64_t seed, Make make) {
  SimulationSetup s;
  std::mt19937_64 rng(seed);
  std::vector<Edge> edges;
  for (int i = 0; i < n; ++i) edges.push_back({i, (i + 1) % n, uniform(rng, 0.5, 2.0)});
  for (int i = 0; i + 3 < n; i += 2) edges.push_back({i + 3, i, uniform(rng, 0.5, 2.0)});
  s.graph = std::make_shared<SensingGraph>(n, edges);
  for (int i = 0; i < n; ++i) {
    RobotSetup r;
    r.name = "r" + std::to_string(i);
    r.model = make(i, rng);
    r.gains = {uniform(rng, 1.0, 5.0), uniform(rng, 0.2, 2.0)};
    r.initial_state = Eigen::VectorXd::Zero(r.model->num_states());
    r.initial_theta_hat = Eigen::VectorXd::Zero(r.model->num_params());
    s.robots.push_back(r);
  }
  s.sensing.delta = 1e-3;
  s.stop.duration = 1.0;
  return s;
}

/// A random flat state y = [x_0; theta_hat_0; ...] of the team.
inline Eigen::VectorXd random_state(const SimulationSetup& s, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> y;
  for (const RobotSetup& r : s.robots) {
    const int d = r.model->num_dofs();
    for (int k = 0; k < r.model->num_states(); ++k)
      y.push_back(k < d ? uniform(rng, -5.0, 5.0) : uniform(rng, -1.0, 1.0));
    for (int k = 0; k < r.model->num_params(); ++k) y.push_back(uniform(rng, -2.0, 3.0));
  }
  return Eigen::Map<Eigen::VectorXd>(y.data(), static_cast<Eigen::Index>(y.size()));
}

/// A planar (dim 2) or spatial (dim 3) point mass of random mass, with a random unknown
/// drag when `drag`.
inline std::shared_ptr<const RobotModel> point_mass(int dim, std::mt19937_64& rng, bool drag) {
  PointMassParameters p;
  p.dim = dim;
  p.mass = uniform(rng, 0.5, 2.0);
  p.drag = drag ? uniform(rng, 0.0, 0.5) : 0.0;
  p.drag_unknown = drag;
  return std::make_shared<PointMassModel>(p);
}

/// A two-link arm of random link masses.
inline std::shared_ptr<const RobotModel> two_link_arm(std::mt19937_64& rng) {
  TwoLinkArmParameters p;
  p.m1 = uniform(rng, 0.5, 2.0);
  p.m2 = uniform(rng, 0.5, 2.0);
  return std::make_shared<TwoLinkArmModel>(p);
}

// The teams (team() above) that the recorded-run tests check for every model the
// optimised engine records (team_lyapunov_test, reference_recorder_test).
inline std::vector<SimulationSetup> planar_point_mass_teams() {
  return {team(12, 3, [](int, std::mt19937_64& rng) { return point_mass(2, rng, false); }),
          team(9, 4, [](int, std::mt19937_64& rng) { return point_mass(2, rng, true); })};
}
inline SimulationSetup spatial_point_mass_team() {
  return team(10, 5, [](int i, std::mt19937_64& rng) { return point_mass(3, rng, i % 2); });
}
inline SimulationSetup unicycle_team() {
  const auto burger = std::make_shared<UnicycleModel>(UnicycleParameters::turtlebot3_burger());
  return team(7, 6, [&](int, std::mt19937_64&) { return burger; });
}
inline SimulationSetup two_link_arm_team() {
  return team(6, 8, [](int, std::mt19937_64& rng) { return two_link_arm(rng); });
}
/// Unicycles, arms and planar point masses (with and without drag) in turn.
inline SimulationSetup mixed_team() {
  const auto burger = std::make_shared<UnicycleModel>(UnicycleParameters::turtlebot3_burger());
  return team(9, 7, [&](int i, std::mt19937_64& rng) -> std::shared_ptr<const RobotModel> {
    if (i % 3 == 0) return burger;
    if (i % 3 == 1) return two_link_arm(rng);
    return point_mass(2, rng, i % 2);
  });
}

}  // namespace rendezvous::testing
