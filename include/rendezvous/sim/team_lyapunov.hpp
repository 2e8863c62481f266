#pragma once

#include <memory>
#include <span>

#include "rendezvous/control/lyapunov.hpp"
#include "rendezvous/sim/simulation_setup.hpp"

namespace rendezvous {

/// V of (7) of a whole team from its flat state, for the step-by-step Lyapunov check of
/// a recorded optimised run (src/sim/engine.cpp): one pass over the edges (each
/// bearing once, into a kept array) and one over the robots, reading a point-mass
/// team's flat state in place (other models' q and qd are first copied into a kept
/// array), with no per-robot sensing (NeighbourMeasurement) and no allocation per call.
///
/// It gives the reference's bits (Run::lyapunov in src/sim/simulator.cpp, the
/// references of bearing_references_into and lyapunov_function): the same operations in
/// the same order. Every edge's bearing (2) g_ij = (q_j - q_i) / |q_j - q_i| once from
/// its lower end (the upper end's is -g_ij, exactly); the references (5) qd_r_i = sum_j
/// a_ij g_ij summed from 0 in neighbour order and s_i = qd_i - qd_r_i; then (7): the
/// distance term over the edges in SensingGraph::edges() order, the kinetic term
/// 1/2 s_i^T M_i s_i and the estimation term 1/2 gamma_i^{-1} |theta_hat_i - theta_i|^2
/// robot by robot. A planar or spatial point mass (q = x[0, d), qd = x[d, 2d), M = m I)
/// is read from y directly; any other model through its q_into, qd_into and M_into.
///
/// For setups on the force path with no realism (what the optimised engine records);
/// `setup` must outlive this object.
class TeamLyapunov {
 public:
  /// A team of point masses alone (planar or spatial, at most 2 parameters each) of at
  /// least this many robots is evaluated on `threads` threads when threads > 1; any
  /// other team on one.
  static constexpr int kThreadedRobots = kThreadedTeamRobots;

  /// `threads` > 1: value() splits the edges and the robots of a large point-mass team
  /// (kThreadedRobots) into `threads` contiguous parts and sums the robots' terms in
  /// robot order afterwards, so V has the same bits for every thread count (the parts'
  /// threads are started at each call, so that path allocates).
  explicit TeamLyapunov(const SimulationSetup& setup, int threads = 1);
  ~TeamLyapunov();
  TeamLyapunov(TeamLyapunov&&) noexcept;
  TeamLyapunov& operator=(TeamLyapunov&&) noexcept;

  /// V of (7) at y = [x_0; theta_hat_0; x_1; theta_hat_1; ...] (the reference
  /// Simulator's layout, fast::FastEngine::team_state) with every edge of (22) active,
  /// which the caller has checked: the bearings are the ideal ones (2).
  LyapunovValue value(std::span<const double> y);

 private:
  LyapunovValue finish(LyapunovValue v) const;  ///< the distance term and the total
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rendezvous
