#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "rendezvous/fast/fast_problem.hpp"
#include "rendezvous/sim/run_result.hpp"

namespace rendezvous::fast {

/// The optimised closed loop: structure-of-arrays state, CSR adjacency (each edge once,
/// in rows by its lower end), each edge's bearing computed once per stage and its terms
/// pushed to both ends' sums (5) in neighbour order, optional Morton renumbering,
/// a deterministic static partition over `threads` workers (bit-identical results for
/// any thread count), and no allocation inside the step loop. Teams of at most 8 robots
/// and 16 edges run on the lane kernel (one team per vector, FastOptions::lane_kernel),
/// which gives the same bits as the general kernels.
///
/// It reproduces rendezvous::Simulator's loop (src/sim/simulator.cpp) for the subset of
/// FastProblem: RK4 steps clipped to the output grid, controller ticks (sampled timing:
/// the law evaluated at the stage 0 of a step that starts at a tick and held until the
/// next), events and the end; an edge is active iff |q_i - q_j| > delta (delta = 0: iff
/// not shorter than the coincidence radius, with the stop or merge policy), frozen
/// within a step and re-evaluated after it.
/// The Lyapunov fields of RunSummary are not computed (left at their defaults).
/// Not for concurrent calls, const ones included: on the lane kernel a read of the state
/// may first bring the engine's copy of it up to date (src/fast/lane_kernel.hpp, LaneKeep).
///
/// With FastProblem::velocity.enabled it runs Section V's velocity path instead
/// (src/fast/velocity_path_loop.hpp): law (21) on a virtual unicycle (10) whose saturated
/// (v, omega) a lagging robot tracks, with exact or sampled bearings; the same
/// interface, and team_inputs() for the recording.
class VelocityPathLoop;
class FastEngine {
 public:
  /// Validates the problem (throws InvalidArgument) and allocates everything. Pass an
  /// rvalue for large swarms: the per-robot arrays are moved in and released after setup.
  explicit FastEngine(FastProblem problem, const FastOptions& options = {});
  ~FastEngine();
  FastEngine(const FastEngine&) = delete;
  FastEngine& operator=(const FastEngine&) = delete;

  /// Runs the step loop until simulated time t_stop (or the end, or every team has
  /// stopped). Allocation-free unless a team diverges (its message is formatted).
  /// Returns true while some team is still running.
  bool advance(double t_stop);
  /// advance() to the end.
  void run();
  /// One pass of the step loop: one step, or on the lane kernel a burst of steps as
  /// run() takes them (up to a mode change, or to the next output time or event, the
  /// step clipped to it included; see burst_steps in src/fast/fast_engine.cpp), of at
  /// most kLaneLogSteps (64) steps with
  /// watch_centres(). The times after the steps before the last one are
  /// inner_step_times(); time() is after the last.
  /// Returns true while some team is still running.
  bool advance_pass();
  /// Components [first, first + dim) of a running team's physical state are its body
  /// centres (dim 1 to 3): in every inner step of a burst of advance_pass() the lane
  /// kernel logs them when that step changed them, for inner_steps_moved() and
  /// inner_centres() (the collision report of docs/bodies.md needs every step's centres). Results are
  /// unchanged (a burst gives the same bits as its steps one by one).
  void watch_centres(int first, int dim);
  /// The times after the steps before the last one of the last advance_pass() (empty
  /// after a single step, on the velocity path or the general kernels, and without
  /// watch_centres()).
  std::span<const double> inner_step_times() const;
  /// After advance_pass() (not advance() or run(), whose passes each clear the bits)
  /// with watch_centres(): bit s is set when inner step s (the
  /// step ending at inner_step_times()[s]) changed the bits of team `team`'s centres;
  /// a clear bit: they are bit for bit the centres after the step before (or after the
  /// pass before). 0 for a team that was not running in the pass.
  std::uint64_t inner_steps_moved(int team) const;
  /// The centres of team `team` after inner step `step`, a step whose bit
  /// inner_steps_moved() sets (else InvalidArgument), into out (dim per robot, original
  /// numbering).
  void inner_centres(int team, std::size_t step, double* out) const;

  double time() const;
  long steps() const;
  int num_robots() const;  ///< robots_per_team * num_teams

  /// One summary per team (finalises the teams still running at the current time).
  std::vector<RunSummary> summaries() const;
  /// Physical state then theta_hat of global robot r (original numbering), now.
  std::vector<double> state(int robot) const;
  /// Edges of team `team` active (|q_i - q_j| > delta) at the start of the last step
  /// taken, or after the last event or the end (the modes the engine last decided).
  long active_edges(int team) const;
  /// Whether team `team` is still stepping (it has not diverged, stopped after
  /// rendezvous, or reached the end).
  bool team_running(int team) const;
  /// The state of every robot of team `team`, robot by robot in original numbering
  /// (rendezvous::Simulator's layout [x_0; theta_hat_0; x_1; ...]), into y, which
  /// holds robots_per_team * (num_states + num_params) doubles (a mixed team: the sum of
  /// its robots' own widths, 7 per unicycle, 5 or 6 per planar point mass). No allocation.
  void team_state(int team, double* y) const;
  /// Components [first, first + count) of the physical state of every robot of team
  /// `team`, robot by robot in original numbering, into out (robots_per_team * count
  /// doubles): e.g. the body centres for CollisionMonitor::observe_centres(), read from
  /// the engine's arrays. No allocation.
  void team_components(int team, int first, int count, double* out) const;

  /// Whether every pair of robots of team `team` certainly has a gap >= skip (>= 0)
  /// between their bodies: discs (dim 2) or spheres (dim 3) of radii[r] (original
  /// numbering) about components [first, first + dim) of each robot's physical state,
  /// tested with gap_at_least (body_grid.hpp) on the engine's own arrays, no copy and
  /// no allocation: the test behind CollisionMonitor::observe_quiet (docs/bodies.md).
  /// A non-finite centre is never apart.
  bool team_bodies_apart(int team, int first, int dim, const double* radii, double skip) const;

  /// Whether components [first, first + dim) of every robot's physical state of team
  /// `team` (its body centres) are bit for bit the same at the end of the last step as
  /// at its start (the state the caller saw after the advance() before, events
  /// included), compared in the engine's own arrays, no copy: the test behind
  /// CollisionMonitor::observe_same_centres when the caller advances one step at a time.
  /// The velocity path: false after an advance() that took no step.
  bool team_centres_unchanged(int team, int first, int dim) const;
  /// !team_centres_unchanged(team, first, dim), and then (only then) team_components(team,
  /// first, dim, out) too, in one call (the collision report after every step of every
  /// running team, src/fast/fast_simulator.cpp).
  bool team_centres_moved(int team, int first, int dim, double* out) const;

  /// Whether this engine runs the velocity path (FastProblem::velocity.enabled).
  bool velocity_path() const;
  /// Velocity path only: the virtual velocity eta and the held input u of every robot
  /// of team `team` (2 doubles per robot, original numbering), and, with the sampled
  /// sensor, the held measurements its law reads (g_ij and gd_ij, 2 doubles per directed
  /// measurement: robot by robot, neighbours by increasing index). No allocation.
  void team_inputs(int team, double* eta, double* u, double* g, double* gd) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::unique_ptr<VelocityPathLoop> velocity_;
};

}  // namespace rendezvous::fast
