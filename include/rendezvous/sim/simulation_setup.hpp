#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "rendezvous/control/adaptive_rendezvous_controller.hpp"
#include "rendezvous/control/control_law.hpp"
#include "rendezvous/graph/sensing_graph.hpp"
#include "rendezvous/model/robot_model.hpp"
#include "rendezvous/sim/contact_model.hpp"
#include "rendezvous/sim/plant.hpp"
#include "rendezvous/sim/realism.hpp"
#include "rendezvous/sim/safety_settings.hpp"

namespace rendezvous {

/// One robot of a team: the plant (true model), its controller gains and its
/// initial conditions. Teams may be heterogeneous (Remark 3), but every robot of
/// one team must have the same num_dofs() (the bearings live in one R^d).
struct RobotSetup {
  std::string name;
  std::shared_ptr<const RobotModel> model;
  ControllerGains gains;
  Eigen::VectorXd initial_state;      ///< physical state x_i(t0)
  Eigen::VectorXd initial_theta_hat;  ///< theta_hat_i(t0), arbitrary (Section III-A)
  /// Robot i's control law; null: the adaptive law (4)-(5), AdaptiveLaw(model, gains,
  /// isolated). Only the reference Simulator runs a law set here.
  std::shared_ptr<const ControlLaw> law;
  /// Radius of the robot's body, a disc (a sphere for d = 3) about
  /// model->body_centre() (docs/bodies.md); unset: model->default_footprint_radius().
  std::optional<double> footprint_radius;

  /// The footprint radius in use.
  double footprint() const {
    return footprint_radius ? *footprint_radius : model->default_footprint_radius();
  }
};

enum class IntegratorKind {
  kRk4,             ///< classical fixed-step Runge-Kutta 4
  kDormandPrince54  ///< embedded 5(4) pair with error control
};

struct IntegratorSettings {
  IntegratorKind kind = IntegratorKind::kRk4;
  double step = 1e-3;       ///< RK4 step; initial step guess for Dormand-Prince [s]
  double rtol = 1e-6;       ///< Dormand-Prince relative tolerance
  double atol = 1e-9;       ///< Dormand-Prince absolute tolerance
  double min_step = 1e-10;  ///< below this an adaptive step is accepted as is [s]
  double max_step = 0.05;   ///< upper bound on an adaptive step [s]
};

enum class ControllerTiming {
  kContinuous,  ///< the law is evaluated inside the right-hand side
  kSampled      ///< evaluated at rate_hz, held constant in between (zero-order hold)
};

struct ControllerTimingSettings {
  ControllerTiming mode = ControllerTiming::kContinuous;
  double rate_hz = 50.0;  ///< sampled mode only
};

/// What to do with the ideal law (delta = 0), which is singular where robots meet
/// (NOTES, numerical facts). See docs/simulator.md.
enum class CoincidencePolicy {
  kRefuse,  ///< delta = 0 is rejected at validation with an explanation (default)
  kStop,    ///< run, and stop with status "coincidence" when an edge shrinks below coincidence_radius
  kMerge    ///< run; an edge shorter than coincidence_radius is latched off: the two robots count as
            ///< merged
};

struct SensingSettings {
  double delta = 0.6;  ///< proximity threshold of the practical bearing (22) [m]
  CoincidencePolicy coincidence = CoincidencePolicy::kRefuse;
  double coincidence_radius = 1e-3;  ///< used by kStop and kMerge when delta = 0 [m]
};

/// Experiment 2's disturbance: at `time`, robot `robot` is put at rest at `pose`
/// (RobotStructure::rest_state). theta_hat is kept.
struct RelocateEvent {
  double time = 0.0;
  int robot = 0;
  Eigen::VectorXd pose;
};

struct StopSettings {
  double duration = 60.0;  ///< simulated time [s]
  std::optional<double>
      rendezvous_hold_s;          ///< stop once Delta = 1 held this long (after the last event)
  double divergence_bound = 1e6;  ///< |x|, |theta_hat| or |tau| above this counts as diverged
};

struct OutputSettings {
  double rate_hz = 50.0;  ///< samples per second in the recorded series
  bool record = true;     ///< false: keep only the summary (sweeps)
};

/// Teams of at least this many robots split the work of a recorded run's samples
/// (ReferenceRecorder) and, for a team of point masses, its per-step check of V
/// (TeamLyapunov) over the run's threads when it has more than one (`rendezvous run
/// --threads`). Smaller teams use one.
inline constexpr int kThreadedTeamRobots = 4096;

/// Everything that defines a closed-loop run. Plain data; validate() checks it and
/// throws InvalidArgument naming the offending field.
struct SimulationSetup {
  std::vector<RobotSetup> robots;
  std::shared_ptr<const SensingGraph> graph;
  SensingSettings sensing;
  IntegratorSettings integrator;
  ControllerTimingSettings controller;
  IsolatedPolicy isolated = IsolatedPolicy::kDampToRest;
  std::vector<RelocateEvent>
      events;  ///< sorted by time by validate()'s caller or not: validate rejects unsorted
  StopSettings stop;
  OutputSettings output;
  RealismSettings realism;  ///< real-world sensing, actuation and plant; all off by default
  BodySettings bodies;      ///< what collisions do (docs/bodies.md); ghost by default
  SafetySettings safety;    ///< the safety filter (docs/safety.md); off by default
  /// The robots' plant (docs/physics.md); null: each robot's model, integrated with the
  /// controller (VelocityTrackingUnicycle on the velocity path). Shared and immutable.
  std::shared_ptr<const Plant> plant;

  void validate() const;
};

}  // namespace rendezvous
