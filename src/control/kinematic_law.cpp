#include "rendezvous/control/kinematic_law.hpp"

#include "rendezvous/control/bearing_references.hpp"

namespace rendezvous {

KinematicLaw::KinematicLaw(std::shared_ptr<const RobotStructure> structure)
    : ControlLaw(std::move(structure)) {}

ControllerOutput KinematicLaw::do_compute(const Eigen::Ref<const Eigen::VectorXd>& own_state,
                                          std::span<const NeighbourMeasurement> neighbours,
                                          const Eigen::Ref<const Eigen::VectorXd>& theta_hat) const {
  BearingReferences ref =
      bearing_references(structure(), own_state, neighbours, theta_hat, "KinematicLaw");
  ControllerOutput out;
  out.qd_r = std::move(ref.qd_r);  // (5): the velocity command sum_j a_ij g_ij
  out.qdd_r = std::move(ref.qdd_r);
  out.s = std::move(ref.s);
  out.active_bearings = ref.active_bearings;
  out.tau = Eigen::VectorXd::Zero(num_dofs());
  out.theta_hat_dot = Eigen::VectorXd::Zero(num_params());
  return out;
}

}  // namespace rendezvous
