#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

namespace rendezvous {

/// What a robot knows about its own body (Problem 1, Remark 1 and Remark 2).
///
/// A robot has a physical state `x` of size num_states(). For a fully actuated
/// robot x = [q; qd]. A robot whose physical state is not (q, qd), such as the
/// unicycle of Section IV with x = [x_o, y_o, phi, v, omega], maps its state to
/// the generalized coordinates q (the head point (11)) and velocity qd ((12)).
///
/// This interface holds the *structure* of the Euler-Lagrange dynamics (1):
/// kinematics, the regressor Y of Property 3 and the map between the
/// generalized force tau and the robot's native input u. It deliberately holds
/// no inertial parameter values: the adaptive controller is written against this
/// interface, so it cannot read the true theta (see RobotModel).
///
/// Non-virtual public methods check their arguments and call the private
/// virtual do_* hooks (NVI). The checks throw InvalidArgument.
class RobotStructure {
 public:
  virtual ~RobotStructure() = default;

  /// d: dimension of the generalized coordinates q.
  int num_dofs() const { return do_num_dofs(); }
  /// Dimension of the unknown parameter vector theta of Property 3.
  int num_params() const { return do_num_params(); }
  /// Dimension of the physical state x.
  int num_states() const { return do_num_states(); }
  /// Dimension of the native input u (force/torque of (10) for the unicycle).
  int num_inputs() const { return do_num_inputs(); }
  /// Dimension of a pose: what a relocation event or an initial condition sets.
  int num_pose() const { return do_num_pose(); }
  /// Short model identifier, e.g. "unicycle".
  std::string name() const { return do_name(); }
  /// One name per entry of theta, e.g. {"m", "I/l^2"}.
  std::vector<std::string> param_names() const { return do_param_names(); }
  /// One name per entry of the physical state x, e.g. {"x_o", "y_o", "phi", "v", "omega"}.
  /// Outputs use them: a state named "phi" is reported as the heading, "v" and
  /// "omega" as the linear and angular velocity.
  std::vector<std::string> state_names() const { return do_state_names(); }
  /// The unit of q and of the distances between robots: "m", or "rad" for a robot that
  /// rendezvous in joint space (the two-link arm).
  std::string position_unit() const { return do_position_unit(); }

  /// Generalized position q(x).
  Eigen::VectorXd q(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// Generalized velocity qd(x).
  Eigen::VectorXd qd(const Eigen::Ref<const Eigen::VectorXd>& x) const;
  /// q(x) and qd(x) written into `out` (resized to num_dofs(), so no allocation once it
  /// has that size): the same values bit for bit, for loops over a whole team at every
  /// step (the per-step Lyapunov check, docs/simulator.md).
  void q_into(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd& out) const;
  void qd_into(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::VectorXd& out) const;

  /// Property 3: the regressor Y(x; a, b), num_dofs() x num_params(), with
  /// M(x) a + C(x) b + G(x) = Y(x; a, b) theta, where a is an acceleration and
  /// b a velocity (NOTES item 2). For the unicycle, Y is (20) with
  /// alpha = [a; phi] and beta = [b; omega] (NOTES item 4).
  Eigen::MatrixXd regressor(const Eigen::Ref<const Eigen::VectorXd>& x,
                            const Eigen::Ref<const Eigen::VectorXd>& a,
                            const Eigen::Ref<const Eigen::VectorXd>& b) const;

  /// Generalized force tau -> native input u. Identity for a fully actuated
  /// robot; u = J^{-T} tau for the unicycle (NOTES item 5).
  Eigen::VectorXd input_from_force(const Eigen::Ref<const Eigen::VectorXd>& x,
                                   const Eigen::Ref<const Eigen::VectorXd>& tau) const;
  /// Native input u -> generalized force: tau = J^T u for the unicycle ((18)).
  Eigen::VectorXd force_from_input(const Eigen::Ref<const Eigen::VectorXd>& x,
                                   const Eigen::Ref<const Eigen::VectorXd>& u) const;

  /// A physical state at rest at the given pose (velocities zero).
  Eigen::VectorXd rest_state(const Eigen::Ref<const Eigen::VectorXd>& pose) const;
  /// The pose part of a physical state.
  Eigen::VectorXd pose(const Eigen::Ref<const Eigen::VectorXd>& x) const;

 protected:
  /// Throws InvalidArgument unless v has `expected` entries, all finite.
  void check_size(const char* what, const Eigen::Ref<const Eigen::VectorXd>& v, int expected) const;

 private:
  virtual int do_num_dofs() const = 0;
  virtual int do_num_params() const = 0;
  virtual int do_num_states() const = 0;
  virtual int do_num_inputs() const = 0;
  virtual int do_num_pose() const = 0;
  virtual std::string do_name() const = 0;
  virtual std::vector<std::string> do_param_names() const = 0;
  /// Default: "x0", "x1", ...; models override with meaningful names.
  virtual std::vector<std::string> do_state_names() const;
  virtual std::string do_position_unit() const { return "m"; }
  virtual Eigen::VectorXd do_q(const Eigen::Ref<const Eigen::VectorXd>& x) const = 0;
  virtual Eigen::VectorXd do_qd(const Eigen::Ref<const Eigen::VectorXd>& x) const = 0;
  /// Default: out = do_q(x) (through a temporary). A model that overrides these writes
  /// in place and implements do_q / do_qd through them, so each formula is written once.
  virtual void do_q_into(const Eigen::Ref<const Eigen::VectorXd>& x,
                         Eigen::Ref<Eigen::VectorXd> out) const {
    out = do_q(x);
  }
  virtual void do_qd_into(const Eigen::Ref<const Eigen::VectorXd>& x,
                          Eigen::Ref<Eigen::VectorXd> out) const {
    out = do_qd(x);
  }
  virtual Eigen::MatrixXd do_regressor(const Eigen::Ref<const Eigen::VectorXd>& x,
                                       const Eigen::Ref<const Eigen::VectorXd>& a,
                                       const Eigen::Ref<const Eigen::VectorXd>& b) const = 0;
  virtual Eigen::VectorXd do_input_from_force(const Eigen::Ref<const Eigen::VectorXd>& x,
                                              const Eigen::Ref<const Eigen::VectorXd>& tau) const = 0;
  virtual Eigen::VectorXd do_force_from_input(const Eigen::Ref<const Eigen::VectorXd>& x,
                                              const Eigen::Ref<const Eigen::VectorXd>& u) const = 0;
  virtual Eigen::VectorXd do_rest_state(const Eigen::Ref<const Eigen::VectorXd>& pose) const = 0;
  virtual Eigen::VectorXd do_pose(const Eigen::Ref<const Eigen::VectorXd>& x) const = 0;
};

}  // namespace rendezvous
