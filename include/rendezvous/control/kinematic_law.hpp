#pragma once

#include <memory>
#include <span>
#include <string>

#include "rendezvous/control/control_law.hpp"

namespace rendezvous {

/// Baseline "kinematic": bearing-only rendezvous for single integrators, the law
/// the paper's dynamic one extends. Robot i commands the velocity of its
/// generalized coordinates directly (LawOutput::kVelocity):
///
///   qd_cmd = qd_r = sum_j a_ij g_ij                          (5)
///
/// with no model, no gains and no estimate (tau = 0, theta_hat_dot = 0; s and qdd_r
/// are reported as for (5)). On Section V's velocity path the simulator turns
/// qd_cmd into the robot's (v, omega) command by inverting the head-point
/// kinematics (12) (VirtualController::command_for_head_velocity), with the
/// hardware limits applied and no dynamics compensation: the robot's own velocity
/// loop is all that tracks it.
class KinematicLaw final : public ControlLaw {
 public:
  explicit KinematicLaw(std::shared_ptr<const RobotStructure> structure);

 private:
  ControllerOutput do_compute(const Eigen::Ref<const Eigen::VectorXd>& own_state,
                              std::span<const NeighbourMeasurement> neighbours,
                              const Eigen::Ref<const Eigen::VectorXd>& theta_hat) const override;
  std::string do_name() const override { return "kinematic"; }
  LawOutput do_output() const override { return LawOutput::kVelocity; }
  bool do_returns_bearing_references() const override { return true; }
};

}  // namespace rendezvous
