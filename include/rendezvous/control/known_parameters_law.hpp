#pragma once

#include <memory>
#include <span>
#include <string>

#include <Eigen/Dense>

#include "rendezvous/control/adaptive_rendezvous_controller.hpp"
#include "rendezvous/control/control_law.hpp"

namespace rendezvous {

/// Baseline "known parameters", named "known": law (4) evaluated with a fixed
/// theta given at construction instead of an estimate, and no adaptation:
///
///   tau = -k_c s + qd_r + Y(x; qdd_r, qd_r) theta_known,   theta_hat_dot = 0
///
/// This is the computed-torque law the adaptive one is measured against. The
/// information structure of Problem 1 is kept at run time: compute() still
/// receives only the robot's own state, its own theta_hat (ignored) and per
/// neighbour (a_ij, g_ij, gd_ij). The parameters are the designer's knowledge,
/// handed over once when the law is built (the scenario's model parameters,
/// law_registry.hpp), never read from the plant while it runs; under
/// realism.plant.mass_scale the plant then differs from what the law "knows".
class KnownParametersLaw final : public ControlLaw {
 public:
  /// Throws InvalidArgument unless theta has num_params() finite entries.
  KnownParametersLaw(std::shared_ptr<const RobotStructure> structure, ControllerGains gains,
                     Eigen::VectorXd theta, IsolatedPolicy policy = IsolatedPolicy::kDampToRest);

  const Eigen::VectorXd& theta() const { return theta_; }

 private:
  ControllerOutput do_compute(const Eigen::Ref<const Eigen::VectorXd>& own_state,
                              std::span<const NeighbourMeasurement> neighbours,
                              const Eigen::Ref<const Eigen::VectorXd>& theta_hat) const override;
  std::string do_name() const override { return "known"; }

  AdaptiveRendezvousController controller_;
  Eigen::VectorXd theta_;
};

}  // namespace rendezvous
