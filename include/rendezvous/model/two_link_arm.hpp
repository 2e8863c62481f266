#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "rendezvous/model/robot_model.hpp"

namespace rendezvous {

/// Physical parameters of a planar two-link arm in a vertical plane.
/// Defaults: two uniform 1 kg, 1 m rods (lc = l/2, I = m l^2 / 12 about the
/// centre of mass), g = 9.81 m/s^2.
struct TwoLinkArmParameters {
  double m1 = 1.0;         ///< [kg], > 0
  double m2 = 1.0;         ///< [kg], > 0
  double l1 = 1.0;         ///< [m], > 0
  double l2 = 1.0;         ///< [m], > 0
  double lc1 = 0.5;        ///< joint 1 to centre of mass of link 1 [m], 0 < lc1 <= l1
  double lc2 = 0.5;        ///< joint 2 to centre of mass of link 2 [m], 0 < lc2 <= l2
  double I1 = 1.0 / 12.0;  ///< link 1 inertia about its centre of mass [kg m^2], >= 0
  double I2 = 1.0 / 12.0;  ///< link 2 inertia about its centre of mass [kg m^2], >= 0
  double gravity = 9.81;   ///< g [m/s^2], known, finite
};

/// Planar two-link manipulator in a vertical plane (Spong, Hutchinson and
/// Vidyasagar, Robot Modeling and Control, Sec. 7.4; Siciliano et al. 7.3.2),
/// a fully actuated instance of (1). Joint angles q = [q1, q2], q1 measured
/// from the horizontal, q2 relative to link 1. State x = [q1, q2, qd1, qd2],
/// pose = q, native input u = tau (joint torques).
///
/// Property 3 with the (base) parameters, g known:
///   theta1 = m1 lc1^2 + m2 l1^2 + I1,  theta2 = m2 lc2^2 + I2,
///   theta3 = m2 l1 lc2,  theta4 = m1 lc1 + m2 l1,  theta5 = m2 lc2,
///   M = [t1 + t2 + 2 t3 c2, t2 + t3 c2; t2 + t3 c2, t2],
///   C = [-t3 s2 qd2, -t3 s2 (qd1 + qd2); t3 s2 qd1, 0],
///   G = [t4 g c1 + t5 g c12; t5 g c12].
/// The dynamics depend on the physical parameters only through theta, so a
/// model can be built from theta alone (from_theta, with_theta).
///
/// M is positive definite for every q2 iff t2 > 0 and t1 t2 > t3^2
/// (det M = t1 t2 - t3^2 cos^2 q2, M22 = t2); from_theta checks this.
/// Physically t3 = l1 t5 as well; from_theta does not enforce it, so that a
/// model can be built from an estimate theta_hat.
class TwoLinkArmModel final : public RobotModel {
 public:
  /// Throws InvalidArgument for non-positive masses or lengths, lc outside
  /// (0, l], negative inertias or non-finite values.
  explicit TwoLinkArmModel(const TwoLinkArmParameters& parameters);

  /// A model with the given theta (5 entries), link 1 length l1 (recorded, not
  /// used by the dynamics) and gravity. Throws InvalidArgument unless every
  /// theta entry is positive and t1 t2 > t3^2 (M positive definite for all q2).
  static TwoLinkArmModel from_theta(const Eigen::Ref<const Eigen::VectorXd>& theta, double l1,
                                    double gravity);

  /// The physical parameters, when the model was built from them.
  const std::optional<TwoLinkArmParameters>& parameters() const { return parameters_; }
  double l1() const { return l1_; }
  double gravity() const { return gravity_; }

 private:
  TwoLinkArmModel(const Eigen::Ref<const Eigen::VectorXd>& theta, double l1, double gravity);

  int do_num_dofs() const override { return 2; }
  int do_num_params() const override { return 5; }
  int do_num_states() const override { return 4; }
  int do_num_inputs() const override { return 2; }
  int do_num_pose() const override { return 2; }
  std::string do_name() const override { return "two_link_arm"; }
  std::string do_position_unit() const override { return "rad"; }  // q = joint angles
  std::vector<std::string> do_param_names() const override;
  std::vector<std::string> do_state_names() const override { return {"q1", "q2", "qd1", "qd2"}; }

  Eigen::VectorXd do_q(const Eigen::Ref<const Eigen::VectorXd>& x) const override;
  Eigen::VectorXd do_qd(const Eigen::Ref<const Eigen::VectorXd>& x) const override;
  Eigen::MatrixXd do_regressor(const Eigen::Ref<const Eigen::VectorXd>& x,
                               const Eigen::Ref<const Eigen::VectorXd>& a,
                               const Eigen::Ref<const Eigen::VectorXd>& b) const override;
  Eigen::VectorXd do_input_from_force(const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::Ref<const Eigen::VectorXd>& tau) const override;
  Eigen::VectorXd do_force_from_input(const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::Ref<const Eigen::VectorXd>& u) const override;
  /// Bodies: the arm rendezvous in joint space, so its "body" is a disc about q in joint
  /// space, 0.005 rad by default (a convention: two arms whose configurations agree to
  /// 0.01 rad count as touching; their links are not modelled as solids).
  double do_default_footprint_radius() const override { return 0.005; }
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
  /// The regressor kernel: it reads theta() and the team's one gravity.
  std::optional<KernelSpec> do_kernel_spec() const override {
    return KernelSpec{.kind = KernelKind::kTwoLinkArm, .gravity = gravity_};
  }

  std::optional<TwoLinkArmParameters> parameters_;
  Eigen::VectorXd theta_;  // [t1, ..., t5]
  double l1_;
  double gravity_;
};

}  // namespace rendezvous
