#pragma once

#include <memory>

#include <Eigen/Dense>

#include "rendezvous/model/robot_structure.hpp"

namespace rendezvous {

/// A robot with its true physical parameters: the plant the simulator integrates.
///
/// Adds to RobotStructure what only the world knows: the true theta of
/// Property 3, the matrices M, C, G of (1) computed in closed form (independently
/// of the regressor, so Property 3 can be tested), and the equations of motion of
/// the physical state. The controller never receives a RobotModel's parameters:
/// it is written against RobotStructure, which has no parameter accessor.
///
/// Components are immutable: a model with other parameters is a new object
/// (with_theta).
class RobotModel : public RobotStructure {
 public:
  /// True parameter vector theta (size num_params()).
  const Eigen::VectorXd& theta() const { return do_theta(); }

  /// Inertia matrix M(x), Property 1: symmetric positive definite.
  Eigen::MatrixXd M(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// Coriolis/centrifugal matrix C(x), Property 2: Mdot - 2C skew-symmetric.
  Eigen::MatrixXd C(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// Gravity (and other state-dependent forces such as linear drag) G(x).
  Eigen::VectorXd G(const Eigen::Ref<const Eigen::VectorXd>& x) const;

  /// Time derivative of the physical state under native input u:
  /// (9)-(10) for the unicycle, [qd; M^{-1}(u - C qd - G)] for a fully actuated robot.
  Eigen::VectorXd state_derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                                   const Eigen::Ref<const Eigen::VectorXd>& u) const;

  /// Generalized acceleration qdd under generalized force tau, from (1):
  /// qdd = M^{-1}(tau - C qd - G).
  Eigen::VectorXd generalized_acceleration(const Eigen::Ref<const Eigen::VectorXd>& x,
                                           const Eigen::Ref<const Eigen::VectorXd>& tau) const;

  /// The same model with another true parameter vector (all entries must be
  /// physically admissible for the model, e.g. positive masses).
  std::unique_ptr<RobotModel> with_theta(const Eigen::Ref<const Eigen::VectorXd>& theta) const;

 private:
  virtual const Eigen::VectorXd& do_theta() const = 0;
  virtual Eigen::MatrixXd do_M(const Eigen::Ref<const Eigen::VectorXd>& x) const = 0;
  virtual Eigen::MatrixXd do_C(const Eigen::Ref<const Eigen::VectorXd>& x) const = 0;
  virtual Eigen::VectorXd do_G(const Eigen::Ref<const Eigen::VectorXd>& x) const = 0;
  virtual Eigen::VectorXd do_state_derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                                              const Eigen::Ref<const Eigen::VectorXd>& u) const = 0;
  virtual std::unique_ptr<RobotModel> do_with_theta(
      const Eigen::Ref<const Eigen::VectorXd>& theta) const = 0;
};

}  // namespace rendezvous
