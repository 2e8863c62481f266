#pragma once

#include <span>

#include <Eigen/Dense>

#include "rendezvous/graph/sensing_graph.hpp"

namespace rendezvous {

/// Per-robot quantities that enter V of (7). These need the true parameters
/// (M_i and theta_i), so V is a checking quantity computed by the simulator, never
/// by a controller.
struct LyapunovRobotTerms {
  Eigen::VectorXd q;            ///< generalized position q_i
  Eigen::VectorXd s;            ///< sliding variable s_i of (5)
  Eigen::MatrixXd M;            ///< true inertia M_i(q_i)
  Eigen::VectorXd theta_tilde;  ///< theta_hat_i - theta_i
  Eigen::VectorXd qd_r;         ///< velocity reference (5)
  double k_c = 0.0;
  double gamma = 0.0;
};

/// The three parts of V and their sum.
struct LyapunovValue {
  double distance = 0.0;    ///< 1/2 sum_i sum_{j in N_i} a_ij |q_i - q_j|  = sum_edges a_ij |q_i - q_j|
  double kinetic = 0.0;     ///< 1/2 sum_i s_i^T M_i s_i
  double estimation = 0.0;  ///< 1/2 sum_i gamma_i^{-1} |theta_tilde_i|^2
  double total = 0.0;
};

/// (7): V = sum_i V_i. Throws InvalidArgument if robots.size() != graph.num_nodes().
LyapunovValue lyapunov_function(const SensingGraph& graph, std::span<const LyapunovRobotTerms> robots);
/// The same with `scratch` holding M_i s_i (no allocation once it has num_dofs()
/// entries): the one evaluation of (7), which the two-argument form calls. A step-by-step
/// check over a whole team keeps its scratch (and its terms) between calls.
LyapunovValue lyapunov_function(const SensingGraph& graph, std::span<const LyapunovRobotTerms> robots,
                                Eigen::VectorXd& scratch);

/// (8) as corrected in NOTES item 1: dV/dt = -sum_i (k_c |s_i|^2 + |qd_ri|^2),
/// valid for the ideal bearing (2) away from coincidence.
double lyapunov_derivative(std::span<const LyapunovRobotTerms> robots);

}  // namespace rendezvous
