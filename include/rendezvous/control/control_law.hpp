#pragma once

#include <memory>
#include <span>
#include <string>

#include <Eigen/Dense>

#include "rendezvous/control/adaptive_rendezvous_controller.hpp"  // ControllerOutput
#include "rendezvous/control/neighbour_measurement.hpp"
#include "rendezvous/model/robot_structure.hpp"

namespace rendezvous {

/// What a law's output drives (ControlLaw::output()).
enum class LawOutput {
  /// The generalized force tau of (4): the plant's input on the force path, the
  /// virtual dynamics' input (10) on Section V's velocity path. Every law of (4).
  kForce,
  /// A velocity command for the generalized coordinates: ControllerOutput::qd_r is
  /// the commanded qd (tau and theta_hat_dot are zero). A kinematic law; it runs only
  /// on Section V's velocity path, where the command is sent to the robot with no
  /// dynamics compensation (SimulationSetup::validate refuses it elsewhere).
  kVelocity,
};

/// Robot i's control law: one component with one interface, so that a new law
/// is one class deriving from this and the reference simulator runs any law per
/// robot (RobotSetup::law). compute() receives exactly Problem 1's information:
/// robot i's own physical state x_i (q_i, qd_i and, for a unicycle, the heading
/// and turn rate its regressor needs), its own theta_hat_i, and per neighbour
/// (a_ij, g_ij, gd_ij) (NeighbourMeasurement has no field for a neighbour's
/// state). The law is built from a RobotStructure, which has the regressor but
/// no parameter values. Immutable; theta_hat is state and is passed in.
///
/// A law returns tau and theta_hat_dot, and the references qd_r, qdd_r, s of (5)
/// (bearing_references() computes them), which the simulator's V (7) and V_dot use.
class ControlLaw {
 public:
  virtual ~ControlLaw() = default;

  const RobotStructure& structure() const { return *structure_; }
  int num_dofs() const { return structure_->num_dofs(); }
  int num_params() const { return structure_->num_params(); }
  /// Names the law in results and messages, e.g. "adaptive".
  std::string name() const { return do_name(); }
  /// What the output drives: a force (default) or a velocity command.
  LawOutput output() const { return do_output(); }
  /// True when compute() returns bearing_references()' qd_r, qdd_r and s of (5)
  /// unchanged, computed from theta_hat as passed: the simulator then takes the
  /// references of V (7) from bearing_references() alone, without the rest of the law.
  /// False (the default) for any other law, whose own references are used.
  bool returns_bearing_references() const { return do_returns_bearing_references(); }
  /// The controller whose compute() gives this law's tau and references unchanged
  /// (AdaptiveLaw: (4)-(5) as written), or nullptr (the default): the reference
  /// simulator's recorded samples then evaluate tau of (4) in place with it, without
  /// theta_hat_dot, instead of calling compute().
  const AdaptiveRendezvousController* adaptive_controller() const { return do_adaptive_controller(); }

  /// Evaluates the law (NVI). Throws InvalidArgument on bad inputs (the law's own
  /// checks) and when the law returns vectors of the wrong size (the message names
  /// the law and the field).
  ControllerOutput compute(const Eigen::Ref<const Eigen::VectorXd>& own_state,
                           std::span<const NeighbourMeasurement> neighbours,
                           const Eigen::Ref<const Eigen::VectorXd>& theta_hat) const;

 protected:
  /// Throws InvalidArgument when structure is null.
  explicit ControlLaw(std::shared_ptr<const RobotStructure> structure);

 private:
  virtual ControllerOutput do_compute(const Eigen::Ref<const Eigen::VectorXd>& own_state,
                                      std::span<const NeighbourMeasurement> neighbours,
                                      const Eigen::Ref<const Eigen::VectorXd>& theta_hat) const = 0;
  virtual std::string do_name() const = 0;
  virtual LawOutput do_output() const { return LawOutput::kForce; }
  virtual bool do_returns_bearing_references() const { return false; }
  virtual const AdaptiveRendezvousController* do_adaptive_controller() const { return nullptr; }

  std::shared_ptr<const RobotStructure> structure_;
};

}  // namespace rendezvous
