#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "rendezvous/model/robot_model.hpp"

namespace rendezvous {

/// Parameters of a fully actuated point mass in R^dim.
struct PointMassParameters {
  int dim = 2;                ///< d, 2 or 3
  double mass = 1.0;          ///< m [kg], > 0
  double gravity = 0.0;       ///< g [m/s^2] along the last axis (e_z for d = 3); known
  double drag = 0.0;          ///< b [N s/m] of the linear drag force b qd, >= 0
  bool drag_unknown = false;  ///< estimate b even when it is zero
};

/// Fully actuated point mass, a special case of (1):
///
///   M = m I,  C = 0,  G(x) = m g e_last + b qd.
///
/// The linear drag b qd is lumped into G because it is a state-dependent force
/// (G of RobotModel holds "gravity and other state-dependent forces"). The closed
/// loop proof of Theorem 1 still holds: (6) and (8) only use Property 3,
/// M a + C b + G = Y(x; a, b) theta, and the regressor evaluates the drag column
/// at the actual qd taken from x, so Y theta reproduces the true drag exactly.
/// Drag adds dissipation; Property 2 is untouched since C = 0.
///
/// theta = [m] when drag == 0 and !drag_unknown, else [m, b]: theta covers
/// every unknown the model uses. g is known. Regressor columns: a + g e_last
/// (for m) and qd (for b).
///
/// State x = [q; qd] (2d), pose = q, native input u = tau.
class PointMassModel final : public RobotModel {
 public:
  /// Throws InvalidArgument for dim not in {2, 3}, mass <= 0, drag < 0 or
  /// non-finite values.
  explicit PointMassModel(const PointMassParameters& parameters);

  const PointMassParameters& parameters() const { return parameters_; }

 private:
  int do_num_dofs() const override { return parameters_.dim; }
  int do_num_params() const override { return static_cast<int>(theta_.size()); }
  int do_num_states() const override { return 2 * parameters_.dim; }
  int do_num_inputs() const override { return parameters_.dim; }
  int do_num_pose() const override { return parameters_.dim; }
  std::string do_name() const override { return "point_mass"; }
  std::vector<std::string> do_param_names() const override;
  std::vector<std::string> do_state_names() const override;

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
  /// Bodies: centred at q; 0.1 m by default, of the order of a small ground robot's
  /// footprint (a convention: a point mass has no size of its own).
  double do_default_footprint_radius() const override { return 0.1; }
  Eigen::VectorXd do_rest_state(const Eigen::Ref<const Eigen::VectorXd>& pose) const override;
  Eigen::VectorXd do_pose(const Eigen::Ref<const Eigen::VectorXd>& x) const override;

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
    return KernelSpec{.kind = parameters_.dim == 2 ? KernelKind::kPointMass2 : KernelKind::kPointMass3,
                      .mass = parameters_.mass,
                      .drag = parameters_.drag,
                      .gravity = parameters_.gravity};
  }

  PointMassParameters parameters_;
  Eigen::VectorXd theta_;  // [m] or [m, b]
};

}  // namespace rendezvous
