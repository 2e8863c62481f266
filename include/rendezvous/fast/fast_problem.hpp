#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "rendezvous/control/adaptive_rendezvous_controller.hpp"
#include "rendezvous/model/kernel_spec.hpp"

namespace rendezvous::fast {

/// The robot models the optimised engine has kernels for (a model declares its own:
/// RobotModel::kernel_spec). A team handled by the engine is homogeneous in kind (all
/// unicycles, or all planar point masses...), or mixes unicycles and planar point
/// masses (FastProblem::kinds); parameters (m, I, l, gains) may differ robot by robot.
using ModelKind = KernelKind;

int num_states(ModelKind kind);
int num_dofs(ModelKind kind);

/// Experiment 2's disturbance for the engine: at `time`, robot `robot` of every
/// team (or of team `team` when >= 0) is put at rest at `pose`.
struct FastEvent {
  double time = 0.0;
  int robot = 0;
  int team = -1;
  std::vector<double> pose;  ///< num_pose entries (3 for the unicycle, d for a point mass)
};

/// The sampled bearing sensor of Section V's robots (realism.sensing; docs/realism.md),
/// as the velocity path runs it.
struct FastSensor {
  double period = 0.01;     ///< T_s [s]
  int latency_samples = 0;  ///< whole sensor periods
  double noise_std_deg = 0.0;
  double bias_std_deg = 0.0;
  bool estimated_rate = false;  ///< gd_ij by finite difference + low-pass
  double rate_cutoff_hz = 5.0;
  double dropout_probability = 0.0;
  bool dropout_hold = true;  ///< a dropped sample repeats the last one, else is absent
  double range = std::numeric_limits<double>::infinity();  ///< [m]
  double fov_deg = 360.0;                                  ///< full field of view about the heading
  bool operator==(const FastSensor&) const = default;
};

/// Section V's velocity path (docs/realism.md) for a unicycle team: law (21) drives a
/// virtual unicycle (10) whose saturated (v, omega) is the command a first-order-lag
/// robot tracks, and (optionally) the bearings come from a sampled sensor. Shared by
/// every team of a problem except the per-team seeds and the virtual inertias.
struct FastVelocityPath {
  bool enabled = false;
  double max_speed = 0.0;      ///< |v| limit [m/s] (infinity allowed)
  double max_turn_rate = 0.0;  ///< |omega| limit [rad/s] (infinity allowed)
  double time_constant = 0.1;  ///< the robot's lag [s]; 0 = it moves with the command
  std::vector<double> virtual_mass, virtual_inertia;  ///< m_v, I_v of (10), per robot
  /// The sampled sensor (realism.sensing); off: the exact bearings of (22) at every
  /// command update, as the reference's ClosedLoop::sense().
  bool sensor = false;
  FastSensor sensing;
  std::vector<std::uint64_t> seed;  ///< per team: realism.seed (noise, bias, dropout streams)
};

/// Plain-data description of one run, or of a batch of independent runs of the same
/// team shape ("teams"): robot r of team t is global robot t * robots_per_team + r.
/// All arrays indexed by robot are structure-of-arrays over the global robots.
///
/// This is the documented subset the engine supports: a homogeneous team (or a mixed
/// team of unicycles and planar point masses under the continuous law), law
/// (4)-(5) evaluated continuously or sampled (zero-order hold), classical RK4 with
/// steps clipped to output, controller-tick and event boundaries exactly as
/// rendezvous::Simulator does, the practical bearing (22) with delta > 0 or the ideal
/// bearing (2) with a coincidence policy (edge modes frozen within a step), relocation
/// events.
struct FastProblem {
  ModelKind model = ModelKind::kUnicycle;
  /// A mixed team (Remark 3): kinds[r], num_params_of[r] for robot r of a team (every
  /// team alike), each kUnicycle or kPointMass2 with 2 or 1-2 parameters; `model` is then
  /// kUnicycle, the widest layout: initial_state has its 5 components and
  /// initial_theta_hat 2 (a point mass uses the first 4 and its num_params_of[r], the
  /// rest are 0). Empty: every robot is `model` with num_params. Continuous law only.
  std::vector<ModelKind> kinds;
  std::vector<int> num_params_of;
  int robots_per_team = 0;
  int num_teams = 1;

  /// Edges of ONE team (i < j or j < i, 0-based within the team), shared by all teams.
  struct TeamEdge {
    int i;
    int j;
    double a_ij;
  };
  std::vector<TeamEdge> edges;

  // Per-robot parameters (size robots_per_team * num_teams each).
  std::vector<double> mass;         ///< m
  std::vector<double> inertia;      ///< I (unicycle)
  std::vector<double> head_offset;  ///< l (unicycle)
  std::vector<double> drag;         ///< b (point mass)
  std::vector<double> k_c, gamma;   ///< gains of (4)
  double gravity = 0.0;             ///< point mass: g along the last axis; arm: g (known, team-wide)
  int num_params = 2;  ///< unicycle: 2; point mass: 1 (m) or 2 (m, b); arm: 5; underwater: 10
  /// Two-link arm and underwater vehicle: model_theta[p][r], the true theta (Property 3);
  /// mass, inertia, head_offset and drag are unused.
  std::vector<std::vector<double>> model_theta;

  /// initial_state[c][r]: component c of the physical state of robot r;
  /// initial_theta_hat[p][r] likewise.
  std::vector<std::vector<double>> initial_state;
  std::vector<std::vector<double>> initial_theta_hat;

  double delta = 0.6;  ///< threshold of (22), > 0; 0: the ideal bearing (2) (below)
  /// delta = 0 only (sensing.coincidence, docs/simulator.md): an edge shorter than
  /// coincidence_radius (> 0) stops its team with status kCoincidence, or with
  /// coincidence_merge is latched off (the two robots merged).
  double coincidence_radius = 0.0;
  bool coincidence_merge = false;
  /// controller.timing: sampled: > 0 evaluates the law at this rate [Hz] only, at the
  /// ticks (step boundaries), and holds u and theta_hat' in between (zero-order hold);
  /// 0: the law is evaluated continuously (at every RK4 stage).
  double controller_rate_hz = 0.0;
  IsolatedPolicy isolated = IsolatedPolicy::kDampToRest;
  double step = 1e-3;               ///< RK4 step [s]
  double duration = 60.0;           ///< [s]
  double output_rate_hz = 50.0;     ///< steps are clipped to this grid, as in Simulator
  double rendezvous_hold_s = -1.0;  ///< < 0: run to the end
  double divergence_bound = 1e6;
  std::vector<FastEvent> events;   ///< sorted by time
  std::vector<std::string> names;  ///< robot names of one team (messages); may be empty
  FastVelocityPath velocity;       ///< Section V's velocity path (unicycles only)

  /// Throws InvalidArgument naming the bad field.
  void validate() const;
};

/// The kind and the number of parameters of global robot `robot` (kinds and
/// num_params_of for a mixed team, else model and num_params).
ModelKind robot_kind(const FastProblem& p, int robot);
int robot_num_params(const FastProblem& p, int robot);

/// How the engine runs. Results never depend on `threads` (bit for bit).
struct FastOptions {
  int threads = 1;  ///< worker threads inside one run (the calling thread counts as one)
  /// Renumber robots along a Morton (Z-order) curve of their initial positions so that
  /// neighbours are near in memory. Automatic (teams of >= 4096 robots) when < 0.
  /// Renumbering changes the order of the bearing sum (5) and so the last bits.
  int spatial_renumber = -1;
  /// Compute the exact final spread (largest pairwise distance). For teams larger
  /// than 4096 robots it is computed on the convex hull in 2-D and by a pruned pair
  /// search in 3-D. When false the spread is reported as 0 (not computed).
  bool final_spread = true;
  /// The lane kernel (src/fast/lane_kernel.hpp) runs a team of at most 8 robots and 16
  /// edges in vector registers, robot r in lane r. -1: used when the team fits; 0: never
  /// (the general kernels); 1: required (the constructor throws when the team does not
  /// fit). Both kernels give the same bits.
  int lane_kernel = -1;
  /// The build of the lane kernel, of the general kernels (src/fast/fast_kernels.hpp)
  /// and of the velocity path's kernels (src/fast/velocity_path_kernel.hpp), to run: -1
  /// the best the processor supports; 0 baseline x86-64 (2 doubles per vector, FMA in
  /// software: slow); 1 x86-64-v3 (AVX2 and FMA, 4 doubles); 2 AVX-512F (8 doubles; the
  /// general kernels' edge pass 4). Builds 1 and 2 exist only where the
  /// compiler targets them. Every build gives the same bits (tests compare them). Asking
  /// for an instruction set the processor or the build lacks throws.
  int lane_isa = -1;
};

}  // namespace rendezvous::fast
