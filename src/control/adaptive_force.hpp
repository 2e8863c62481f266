#pragma once

// Private to the library: the force of law (4) from references (5) already computed,
// shared by AdaptiveRendezvousController::compute and the recorded sample
// (src/sim/simulator.cpp), which needs tau but not theta_hat_dot.

#include <Eigen/Dense>

#include "rendezvous/control/adaptive_rendezvous_controller.hpp"

namespace rendezvous::control_detail {

/// (4): tau = -k_c s + qd_r + Y(x; qdd_r, qd_r) theta_hat into `tau`, with Y returned
/// (theta_hat_dot = -gamma Y^T s needs it). Y theta_hat is formed in tau's own storage
/// and the sum added to it element by element, ((-k_c s_i) + qd_r_i) + (Y theta_hat)_i:
/// the same operations in the same order as the single expression, so the same bits,
/// and no allocation besides Y's once tau has its size.
inline Eigen::MatrixXd adaptive_force_into(const RobotStructure& structure, double k_c,
                                           const Eigen::Ref<const Eigen::VectorXd>& own_state,
                                           const Eigen::VectorXd& qd_r, const Eigen::VectorXd& qdd_r,
                                           const Eigen::VectorXd& s,
                                           const Eigen::Ref<const Eigen::VectorXd>& theta_hat,
                                           Eigen::VectorXd& tau) {
  Eigen::MatrixXd Y = structure.regressor(own_state, qdd_r, qd_r);
  tau.resize(Y.rows());
  tau.noalias() = Y * theta_hat;
  tau = -k_c * s + qd_r + tau;
  return Y;
}

}  // namespace rendezvous::control_detail
