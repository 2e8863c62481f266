#pragma once

#include <memory>
#include <optional>

#include <Eigen/Dense>

#include "rendezvous/model/kernel_spec.hpp"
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
  /// M(x) written into `out` (resized to num_dofs() x num_dofs(); no allocation once it
  /// has that size), the same values bit for bit.
  void M_into(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::MatrixXd& out) const;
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

  // Bodies (docs/bodies.md). Every robot is a rigid disc (d = 2) or sphere (d = 3) in
  // the space its bearings live in; the default fully actuated convention is a body
  // centred at q. The unicycle's body is centred at its centroid (x_o, y_o), not at the
  // head point q of (11).

  /// Radius of the footprint disc or sphere when the scenario sets none [m, or rad in
  /// joint space for an arm]; > 0.
  double default_footprint_radius() const { return do_default_footprint_radius(); }
  /// Centre of the body at state x (num_dofs() entries).
  Eigen::VectorXd body_centre(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// Its velocity.
  Eigen::VectorXd body_velocity(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// The native input a force F applied at the body centre adds to u: J_b^T F, with J_b
  /// the Jacobian of body_velocity() with respect to the model's velocity coordinates
  /// (unicycle: [F . e_phi, 0], the wheels take the lateral part; fully actuated: F).
  Eigen::VectorXd input_from_body_force(const Eigen::Ref<const Eigen::VectorXd>& x,
                                        const Eigen::Ref<const Eigen::VectorXd>& force) const;
  /// The smallest mass the body presents to a force at its centre at state x,
  /// 1 / lambda_max(J_b Mbar^{-1} J_b^T) over the directions it can move in (unicycle:
  /// m; point mass: m; arm: lambda_min(M(x))): the contact model's stability bound.
  double body_mass(const Eigen::Ref<const Eigen::VectorXd>& x) const;

  /// The same model with another true parameter vector (all entries must be
  /// physically admissible for the model, e.g. positive masses).
  std::unique_ptr<RobotModel> with_theta(const Eigen::Ref<const Eigen::VectorXd>& theta) const;

  /// The optimised engine's kernel this model runs on and what it reads from the model
  /// (model/kernel_spec.hpp), or none: the model runs on the reference Simulator only.
  /// The engine chooses its kernel from this alone (src/fast/fast_simulator.cpp).
  std::optional<KernelSpec> kernel_spec() const { return do_kernel_spec(); }

 private:
  virtual const Eigen::VectorXd& do_theta() const = 0;
  virtual Eigen::MatrixXd do_M(const Eigen::Ref<const Eigen::VectorXd>& x) const = 0;
  /// Default: out = do_M(x) (through a temporary); see RobotStructure::do_q_into.
  virtual void do_M_into(const Eigen::Ref<const Eigen::VectorXd>& x,
                         Eigen::Ref<Eigen::MatrixXd> out) const {
    out = do_M(x);
  }
  virtual Eigen::MatrixXd do_C(const Eigen::Ref<const Eigen::VectorXd>& x) const = 0;
  virtual Eigen::VectorXd do_G(const Eigen::Ref<const Eigen::VectorXd>& x) const = 0;
  virtual Eigen::VectorXd do_state_derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                                              const Eigen::Ref<const Eigen::VectorXd>& u) const = 0;
  virtual double do_default_footprint_radius() const = 0;
  virtual Eigen::VectorXd do_body_centre(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  virtual Eigen::VectorXd do_body_velocity(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  virtual Eigen::VectorXd do_input_from_body_force(const Eigen::Ref<const Eigen::VectorXd>& x,
                                                   const Eigen::Ref<const Eigen::VectorXd>& force) const;
  virtual double do_body_mass(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  virtual std::unique_ptr<RobotModel> do_with_theta(
      const Eigen::Ref<const Eigen::VectorXd>& theta) const = 0;
  virtual std::optional<KernelSpec> do_kernel_spec() const { return std::nullopt; }
};

}  // namespace rendezvous
