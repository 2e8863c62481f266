#pragma once

#include <memory>
#include <span>

#include <Eigen/Dense>

#include "rendezvous/sim/run_result.hpp"
#include "rendezvous/sim/simulation_setup.hpp"

namespace rendezvous {

/// The reference Simulator's recording (its output sample, src/sim/simulator.cpp),
/// driven by states computed elsewhere: the optimised engine records through this one
/// piece of code, so the two engines' time series differ only as much as their states
/// do. (Its step-by-step check of V of (7) runs through TeamLyapunov, which gives the
/// reference's bits, and LyapunovTrend, which both engines use.)
///
/// For setups with no realism or Section V's velocity path (what the optimised engine
/// runs); the constructor throws InvalidArgument otherwise. With sampled controller
/// timing the sample records the input held at the last tick (hold_inputs()). On the velocity path the
/// sample also needs the command state the law ran with (set_velocity_inputs()), as the reference
/// records it: u the virtual unicycle's input, tau = J^T u, v and omega the robot's. `setup` must
/// outlive the recorder. A state y is the reference's flat layout
/// [x_0; theta_hat_0; x_1; theta_hat_1; ...].
class ReferenceRecorder {
 public:
  /// A team of kThreadedRobots or more samples with `threads` > 1 forms the closest pair
  /// and the spread (9) on a second thread beside the rest of the sample (the same values).
  static constexpr int kThreadedRobots = kThreadedTeamRobots;
  explicit ReferenceRecorder(const SimulationSetup& setup, int threads = 1);
  ~ReferenceRecorder();
  ReferenceRecorder(const ReferenceRecorder&) = delete;
  ReferenceRecorder& operator=(const ReferenceRecorder&) = delete;

  int state_size() const;
  /// The TeamSample at time t (edge modes of (22) from y, law (4)-(5) evaluated at y).
  TeamSample sample(double t, const Eigen::VectorXd& y);
  /// Velocity path: before sample(), the virtual velocity eta and the held input u of
  /// every robot (2 per robot) and, with the sampled sensor, the held measurements
  /// (g_ij, gd_ij: 2 each per directed measurement, robot by robot in neighbour order).
  void set_velocity_inputs(std::span<const double> eta, std::span<const double> u,
                           std::span<const double> g, std::span<const double> gd);
  /// controller.timing: sampled: the reference's controller tick at state y (the law
  /// (4)-(5) at y with the modes of y); its u is held for the samples until the next tick.
  void hold_inputs(const Eigen::VectorXd& y);
  /// The edge modes decided from a step's end state y: with delta = 0 and
  /// sensing.coincidence: merge they latch merged edges off, as the reference decides
  /// them after every step (call it after every step). Other setups need not call it.
  void observe_modes(const Eigen::VectorXd& y);
  /// Whether every edge is active at y (the reference's modes of (22)).
  bool all_edges_active(const Eigen::VectorXd& y);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rendezvous
