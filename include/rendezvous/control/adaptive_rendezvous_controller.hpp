#pragma once

#include <memory>
#include <span>

#include <Eigen/Dense>

#include "rendezvous/control/neighbour_measurement.hpp"
#include "rendezvous/model/robot_structure.hpp"

namespace rendezvous {

/// Gains of robot i's law (4): k_c > 0 and the adaptation gain gamma_i > 0.
struct ControllerGains {
  double k_c = 5.0;
  double gamma = 0.5;
};

/// What the law does when every bearing of robot i is zero (all neighbours within
/// delta, Section V "controller set to zero"; NOTES last item).
enum class IsolatedPolicy {
  /// Keep law (4) as written: tau = -k_c s + Y theta_hat with qd_r = 0, which
  /// damps the robot to rest. Default.
  kDampToRest,
  /// Output tau = 0 and freeze theta_hat. A frictionless model then coasts.
  kZeroForce,
};

/// One evaluation of the law for robot i: a plain result struct.
struct ControllerOutput {
  Eigen::VectorXd tau;            ///< generalized force (4)
  Eigen::VectorXd theta_hat_dot;  ///< adaptation law (4)
  Eigen::VectorXd qd_r;           ///< velocity reference (5)
  Eigen::VectorXd qdd_r;          ///< acceleration reference sum_j a_ij gd_ij (NOTES item 3)
  Eigen::VectorXd s;              ///< sliding variable s = qd - qd_r (5)
  int active_bearings = 0;        ///< number of non-zero g_ij
};

/// The distributed adaptive force/torque law (4)-(5) of Theorem 1; applied to the
/// unicycle model it is law (21) of Corollary 1 (NOTES items 1, 2 and 4):
///
///   qd_r  = sum_j a_ij g_ij,   qdd_r = sum_j a_ij gd_ij,   s = qd - qd_r
///   tau   = -k_c s + qd_r + Y(x; qdd_r, qd_r) theta_hat
///   theta_hat_dot = -gamma Y(x; qdd_r, qd_r)^T s
///
/// The component is immutable and has no hidden state: theta_hat is passed in.
/// Its inputs are exactly Problem 1's information structure: the robot's own
/// physical state, and for each neighbour (a_ij, g_ij, gd_ij). It is built from a
/// RobotStructure, which carries no parameter values, so the true theta is out of
/// its reach by type.
class AdaptiveRendezvousController {
 public:
  AdaptiveRendezvousController(std::shared_ptr<const RobotStructure> structure, ControllerGains gains,
                               IsolatedPolicy policy = IsolatedPolicy::kDampToRest);

  const RobotStructure& structure() const { return *structure_; }
  const ControllerGains& gains() const { return gains_; }
  IsolatedPolicy isolated_policy() const { return policy_; }
  int num_dofs() const { return structure_->num_dofs(); }
  int num_params() const { return structure_->num_params(); }

  /// Evaluates the law. Throws InvalidArgument on size mismatches or
  /// non-finite inputs (the message names the neighbour and the field).
  ControllerOutput compute(const Eigen::Ref<const Eigen::VectorXd>& own_state,
                           std::span<const NeighbourMeasurement> neighbours,
                           const Eigen::Ref<const Eigen::VectorXd>& theta_hat) const;

 private:
  std::shared_ptr<const RobotStructure> structure_;
  ControllerGains gains_;
  IsolatedPolicy policy_;
};

}  // namespace rendezvous
