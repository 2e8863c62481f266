#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "rendezvous/model/robot_model.hpp"

namespace rendezvous {

/// Parameters of an underwater vehicle that holds its attitude (an attitude loop keeps
/// roll, pitch and yaw fixed, its body axes along the world's) and is driven in
/// translation by its thrusters: Remark 3's underwater vehicles. Coefficients follow
/// Fossen's notation, given as positive numbers: added mass -X_udot, -Y_vdot, -Z_wdot,
/// linear damping -X_u, -Y_v, -Z_w, quadratic damping -X_u|u|, -Y_v|v|, -Z_w|w|.
struct UnderwaterVehicleParameters {
  double mass = 1.0;                                            ///< m [kg], > 0
  Eigen::Vector3d added_mass = Eigen::Vector3d::Zero();         ///< [kg] per axis, >= 0
  Eigen::Vector3d linear_damping = Eigen::Vector3d::Zero();     ///< [N s/m] per axis, >= 0
  Eigen::Vector3d quadratic_damping = Eigen::Vector3d::Zero();  ///< [N s^2/m^2] per axis, >= 0
  double weight = 0.0;                                          ///< W = m g [N]
  double buoyancy = 0.0;  ///< B = rho g V [N]; W - B acts along -z (z up)

  /// A BlueROV2 Heavy, from von Benzon et al., "An Open-Source Benchmark Simulator:
  /// Control of a BlueROV2 Underwater Robot", J. Mar. Sci. Eng. 10(12):1898, 2022,
  /// Table A1: m = 13.5 kg; added mass 6.36, 7.12, 18.68 kg (surge, sway, heave);
  /// linear damping 13.7, 0, 33 N s/m; quadratic damping 141, 217, 190 N s^2/m^2;
  /// displaced volume 0.0134 m^3 in fresh water (rho = 1000 kg/m^3), g = 9.82 m/s^2:
  /// W = 132.57 N, B = 131.588 N (B/W = 0.993, slightly heavy).
  static UnderwaterVehicleParameters bluerov2_heavy();

  /// The BlueROV2 Heavy's footprint radius [m]: the sphere about its centre that holds
  /// its 0.46 x 0.58 x 0.38 m frame (the same paper), the half diagonal 0.416 m rounded
  /// up to 0.42 m.
  static constexpr double kBlueRov2FootprintRadius = 0.42;
};

/// Underwater vehicle in translation, a special case of (1) in R^3:
///
///   M = diag(m + a_x, m + a_y, m + a_z),  C = 0,
///   G(x) = D qd + D_q (|qd| o qd) + (W - B) e_z,
///
/// with a the added masses, D and D_q the diagonal linear and quadratic damping, o the
/// entrywise product. With the attitude held fixed the rigid-body and added-mass
/// Coriolis terms of a 6-DOF vehicle vanish (they multiply the angular velocity), so
/// C = 0 and Property 2 holds trivially; M is constant and positive definite
/// (Property 1). Damping and the net weight are state-dependent forces, lumped into
/// G as for the point mass: Property 3 holds with
///
///   theta = [m + a_x, m + a_y, m + a_z, d_x, d_y, d_z, q_x, q_y, q_z, W - B],
///   Y(x; a, b) = [diag(a), diag(qd), diag(|qd| o qd), e_z]   (3 x 10),
///
/// every entry unknown to the robot: it does not know its added mass, its damping
/// or its trim. State x = [q; qd] (6), pose = q, native input u = tau (the thrusters'
/// net force in the world frame).
class UnderwaterVehicleModel final : public RobotModel {
 public:
  /// Throws InvalidArgument for mass <= 0, a negative added mass or damping, or
  /// non-finite values.
  explicit UnderwaterVehicleModel(const UnderwaterVehicleParameters& parameters);

  const UnderwaterVehicleParameters& parameters() const { return parameters_; }

 private:
  int do_num_dofs() const override { return 3; }
  int do_num_params() const override { return 10; }
  int do_num_states() const override { return 6; }
  int do_num_inputs() const override { return 3; }
  int do_num_pose() const override { return 3; }
  std::string do_name() const override { return "underwater_vehicle"; }
  std::vector<std::string> do_param_names() const override;
  std::vector<std::string> do_state_names() const override { return {"x", "y", "z", "vx", "vy", "vz"}; }

  Eigen::VectorXd do_q(const Eigen::Ref<const Eigen::VectorXd>& x) const override;
  Eigen::VectorXd do_qd(const Eigen::Ref<const Eigen::VectorXd>& x) const override;
  Eigen::MatrixXd do_regressor(const Eigen::Ref<const Eigen::VectorXd>& x,
                               const Eigen::Ref<const Eigen::VectorXd>& a,
                               const Eigen::Ref<const Eigen::VectorXd>& b) const override;
  Eigen::VectorXd do_input_from_force(const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::Ref<const Eigen::VectorXd>& tau) const override;
  Eigen::VectorXd do_force_from_input(const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::Ref<const Eigen::VectorXd>& u) const override;
  double do_default_footprint_radius() const override {
    return UnderwaterVehicleParameters::kBlueRov2FootprintRadius;
  }
  Eigen::VectorXd do_rest_state(const Eigen::Ref<const Eigen::VectorXd>& pose) const override;
  Eigen::VectorXd do_pose(const Eigen::Ref<const Eigen::VectorXd>& x) const override;

  const Eigen::VectorXd& do_theta() const override { return theta_; }
  Eigen::MatrixXd do_M(const Eigen::Ref<const Eigen::VectorXd>& x) const override;
  Eigen::MatrixXd do_C(const Eigen::Ref<const Eigen::VectorXd>& x) const override;
  Eigen::VectorXd do_G(const Eigen::Ref<const Eigen::VectorXd>& x) const override;
  Eigen::VectorXd do_state_derivative(const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::Ref<const Eigen::VectorXd>& u) const override;
  std::unique_ptr<RobotModel> do_with_theta(
      const Eigen::Ref<const Eigen::VectorXd>& theta) const override;
  /// The regressor kernel: it reads theta() alone.
  std::optional<KernelSpec> do_kernel_spec() const override {
    return KernelSpec{.kind = KernelKind::kUnderwater};
  }

  UnderwaterVehicleParameters parameters_;
  Eigen::VectorXd theta_;  // see the class comment
};

}  // namespace rendezvous
