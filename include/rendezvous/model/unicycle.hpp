#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "rendezvous/model/robot_model.hpp"

namespace rendezvous {

/// Physical parameters of a unicycle-type wheeled robot (Section IV, Fig. 1).
///
/// The speed limits and wheel geometry are recorded for whoever needs them
/// (saturation, wheel-level commands); UnicycleModel does not enforce them.
struct UnicycleParameters {
  double mass;               ///< m_i [kg], (10)
  double inertia;            ///< I_i [kg m^2] about the vertical axis through the centroid, (10)
  double head_offset;        ///< l_i [m], centroid-to-head distance, (11); any non-zero value
  double wheel_separation;   ///< [m]
  double wheel_radius;       ///< [m]
  double max_linear_speed;   ///< [m/s]
  double max_angular_speed;  ///< [rad/s]

  /// ROBOTIS TurtleBot3 Burger (the robots of Section V):
  /// mass 1.0 kg, wheel separation 0.160 m, wheel radius 0.033 m,
  /// 0.22 m/s and 2.84 rad/s, head offset l = 0.1 m, and
  /// I = m r^2 / 2 = 2.45e-3 kg m^2: a uniform solid cylinder of the Burger's
  /// ~0.14 m footprint diameter (r = 0.07 m) about its vertical axis.
  static UnicycleParameters turtlebot3_burger();

  /// The Burger's footprint radius [m]: the disc about the centroid that holds its
  /// 138 x 178 mm body (ROBOTIS e-Manual, TurtleBot3 specifications), the half
  /// diagonal sqrt(0.069^2 + 0.089^2) = 0.1126 m rounded up to 0.113 m. The default
  /// footprint of every unicycle (docs/bodies.md).
  static constexpr double kBurgerFootprintRadius = 0.113;
};

/// Unicycle robot of Section IV viewed through its head point.
///
/// Physical state x = [x_o, y_o, phi, v, omega]: centroid position, heading,
/// linear and angular velocity, evolving by (9) and (10) with Mbar = diag(m, I).
/// Native input u = [force along the heading, torque] of (10).
/// Generalized coordinates q = p, the head point (11); qd = pd from (12).
/// The head dynamics (18) have M, C from (19), G = 0, tau = J^T u with J from
/// (17), and Property 3 holds with theta = [m, I/l^2] and the regressor (20),
/// where a3 = phi and b3 = omega are read from x (NOTES item 4).
/// Pose = [x_o, y_o, phi] (centroid pose).
class UnicycleModel final : public RobotModel {
 public:
  /// Throws InvalidArgument for head_offset == 0, non-finite values, or
  /// non-positive mass, inertia, wheel geometry or speed limits.
  explicit UnicycleModel(const UnicycleParameters& parameters);

  const UnicycleParameters& parameters() const { return parameters_; }
  double max_linear_speed() const { return parameters_.max_linear_speed; }
  double max_angular_speed() const { return parameters_.max_angular_speed; }

 private:
  int do_num_dofs() const override { return 2; }
  int do_num_params() const override { return 2; }
  int do_num_states() const override { return 5; }
  int do_num_inputs() const override { return 2; }
  int do_num_pose() const override { return 3; }
  std::string do_name() const override { return "unicycle"; }
  std::vector<std::string> do_param_names() const override { return {"m", "I/l^2"}; }
  std::vector<std::string> do_state_names() const override {
    return {"x_o", "y_o", "phi", "v", "omega"};
  }

  Eigen::VectorXd do_q(const Eigen::Ref<const Eigen::VectorXd>& x) const override;
  Eigen::VectorXd do_qd(const Eigen::Ref<const Eigen::VectorXd>& x) const override;
  void do_q_into(const Eigen::Ref<const Eigen::VectorXd>& x,
                 Eigen::Ref<Eigen::VectorXd> out) const override;
  void do_qd_into(const Eigen::Ref<const Eigen::VectorXd>& x,
                  Eigen::Ref<Eigen::VectorXd> out) const override;
  Eigen::MatrixXd do_regressor(const Eigen::Ref<const Eigen::VectorXd>& x,
                               const Eigen::Ref<const Eigen::VectorXd>& a,
                               const Eigen::Ref<const Eigen::VectorXd>& b) const override;
  Eigen::VectorXd do_input_from_force(const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::Ref<const Eigen::VectorXd>& tau) const override;
  Eigen::VectorXd do_force_from_input(const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::Ref<const Eigen::VectorXd>& u) const override;
  Eigen::VectorXd do_rest_state(const Eigen::Ref<const Eigen::VectorXd>& pose) const override;
  Eigen::VectorXd do_pose(const Eigen::Ref<const Eigen::VectorXd>& x) const override;

  // Bodies: centred at the centroid (x_o, y_o); a force F there adds F . e_phi to the
  // force along the heading of (10) and no torque (it acts through the centroid).
  double do_default_footprint_radius() const override {
    return UnicycleParameters::kBurgerFootprintRadius;
  }
  Eigen::VectorXd do_body_centre(const Eigen::Ref<const Eigen::VectorXd>& x) const override;
  Eigen::VectorXd do_body_velocity(const Eigen::Ref<const Eigen::VectorXd>& x) const override;
  Eigen::VectorXd do_input_from_body_force(
      const Eigen::Ref<const Eigen::VectorXd>& x,
      const Eigen::Ref<const Eigen::VectorXd>& force) const override;
  double do_body_mass(const Eigen::Ref<const Eigen::VectorXd>&) const override {
    return parameters_.mass;
  }

  const Eigen::VectorXd& do_theta() const override { return theta_; }
  Eigen::MatrixXd do_M(const Eigen::Ref<const Eigen::VectorXd>& x) const override;
  void do_M_into(const Eigen::Ref<const Eigen::VectorXd>& x,
                 Eigen::Ref<Eigen::MatrixXd> out) const override;
  Eigen::MatrixXd do_C(const Eigen::Ref<const Eigen::VectorXd>& x) const override;
  Eigen::VectorXd do_G(const Eigen::Ref<const Eigen::VectorXd>& x) const override;
  Eigen::VectorXd do_state_derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::Ref<const Eigen::VectorXd>& u) const override;
  std::unique_ptr<RobotModel> do_with_theta(
      const Eigen::Ref<const Eigen::VectorXd>& theta) const override;
  std::optional<KernelSpec> do_kernel_spec() const override {
    return KernelSpec{.kind = KernelKind::kUnicycle,
                      .mass = parameters_.mass,
                      .inertia = parameters_.inertia,
                      .head_offset = parameters_.head_offset};
  }

  UnicycleParameters parameters_;
  Eigen::VectorXd theta_;  // [m, I/l^2]
};

}  // namespace rendezvous
