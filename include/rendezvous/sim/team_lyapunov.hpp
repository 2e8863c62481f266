#pragma once

#include <span>
#include <vector>

#include <Eigen/Dense>

#include "rendezvous/control/lyapunov.hpp"
#include "rendezvous/sim/simulation_setup.hpp"

namespace rendezvous {

/// V of (7) of a whole team from its flat state, for the step-by-step Lyapunov check of
/// a recorded optimised run (src/sim/engine.cpp): edge by edge and robot by robot over
/// structure-of-arrays buffers kept between calls, with no per-robot sensing
/// (NeighbourMeasurement) and no allocation per call.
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
  explicit TeamLyapunov(const SimulationSetup& setup);

  /// V of (7) at y = [x_0; theta_hat_0; x_1; theta_hat_1; ...] (the reference
  /// Simulator's layout, fast::FastEngine::team_state) with every edge of (22) active,
  /// which the caller has checked: the bearings are the ideal ones (2).
  LyapunovValue value(std::span<const double> y);

 private:
  const SimulationSetup& s_;
  int n_ = 0, d_ = 0, num_edges_ = 0;
  std::vector<int> x_off_, th_off_;  ///< robot i's x and theta_hat in y
  std::vector<char> point_mass_;     ///< robot i is a point mass (read from y directly)
  std::vector<double> mass_;         ///< its m (M = m I)
  /// Neighbour lists, robot by robot in neighbour order: the edge, a_ij, and the sign
  /// of g_ij against the edge's bearing (from its lower end).
  std::vector<int> nb_begin_, nb_edge_;
  std::vector<double> nb_a_, nb_sign_;
  std::vector<int> lo_, hi_;      ///< E: each edge's lower and upper end
  std::vector<double> q_, qd_;    ///< d * n: q_i, qd_i (component c of robot i at [c * n + i])
  std::vector<double> g_, dist_;  ///< d * E and E: each edge's bearing (2) and |q_j - q_i|
  std::vector<double> sv_;        ///< d * n: s_i of (5)
  Eigen::VectorXd xq_, s_i_, scratch_, theta_tilde_;  ///< the other models' per-robot terms
  Eigen::MatrixXd M_;
};

}  // namespace rendezvous
