#pragma once

// The run loop of the optimised engine on Section V's velocity path (private header;
// FastEngine runs it when FastProblem::velocity.enabled).

#include <map>
#include <string>
#include <vector>

#include "rendezvous/fast/fast_problem.hpp"
#include "rendezvous/sim/run_result.hpp"
#include "velocity_path_kernel.hpp"
#include "velocity_path_sensor.hpp"

namespace rendezvous::fast {

/// The reference's loop (Run::execute in src/sim/simulator.cpp) for velocity-commanded
/// unicycle teams, step for step: RK4 steps clipped to the output, sensor and event
/// grid with the reference's time arithmetic; at the start of every step the command
/// update (law (21) on the virtual unicycle (10), ClosedLoop::velocity_update) over the
/// coming step, held during it; the robot tracks the saturated command with its lag
/// (or moves with it, time_constant = 0); the bearings are exact at the update, or the
/// sampled sensor's (SampledBearings, with range and field of view), held between samples. Edge modes of
/// (22) are decided after every step. Every team of a batch steps on one time grid; a team that stops
/// (divergence, rendezvous hold) is left as it is. Structure-of-arrays over the robots of every team, no
/// allocation per step.
class VelocityPathLoop {
 public:
  /// isa: the kernels' build, as FastOptions::lane_isa (-1: the best available).
  explicit VelocityPathLoop(FastProblem problem, int isa = -1);

  bool advance(double t_stop);
  double time() const { return t_; }
  long steps() const { return total_steps_; }
  int num_robots() const { return nreal_; }
  int num_teams() const { return T_; }
  std::vector<RunSummary> summaries() const;
  /// [x; theta_hat] of global robot r.
  std::vector<double> state(int robot) const;
  long active_edges(int team) const;
  bool team_running(int team) const { return !teams_[team].done; }
  void team_state(int team, double* y) const;
  void team_components(int team, int first, int count, double* out) const;
  /// FastEngine::team_centres_unchanged: components [first, first + dim) of team
  /// `team` equal at the end of the last step and at its start (x_prev_, the state
  /// seen after the step before, its events included). False when the last call of
  /// advance() took no step.
  bool team_centres_unchanged(int team, int first, int dim) const;
  /// FastEngine::team_bodies_apart on this loop's arrays.
  bool team_bodies_apart(int team, int first, int dim, const double* radii, double skip) const;
  /// The virtual velocity eta and the held input u of every robot of team `team`
  /// (2 per robot), and the measurements its law reads (g_ij, gd_ij: 2 each per
  /// directed measurement, robot by robot, neighbours by increasing index).
  void team_inputs(int team, double* eta, double* u, double* g, double* gd) const;

 private:
  struct Team {
    bool done = false;
    bool flag = false;
    double flag_since = -1.0, last_event_time = -1.0;
    long steps = 0, switches = 0, sensor_samples = 0;
    double first_off = -1.0, rendezvous_time = -1.0;
    RunStatus status = RunStatus::kOk;
    std::string message;
    int failed_robot = -1;
    double failed_time = 0.0, end_time = -1.0;  // end_time >= 0 once stopped
    double effort = 0.0, effort_t = 0.0;
    int max_components = 1;  // of the sensed graph (range, field of view)
    double first_disconnected = -1.0, disconnected_duration = 0.0;
    std::vector<EventOutcome> events;
    RunSummary final;  ///< set when the team stops
  };

  double* col(std::vector<double>& a, int c) { return a.data() + static_cast<std::size_t>(c) * R_; }
  const double* col(const std::vector<double>& a, int c) const {
    return a.data() + static_cast<std::size_t>(c) * R_;
  }
  void kinematics();
  /// The sums (5) of every running team from the held (sampled) or exact bearings.
  void sums();
  void command(double dt);
  void sample_sensor();
  /// Edge modes of team k at its current kinematics into mode_; returns Delta of (23).
  bool modes(int k, char* out) const;
  void track(int k, double t);
  void apply_events();
  /// Whether team k's state is finite and within the bound (else it stops, diverged).
  bool check(int k, double t_new);
  void step_once();
  /// The rendezvous-hold stop of every team whose flag (23) has held long enough.
  void stop_held();
  /// Team k stops at end_time: its summary is taken and its state frozen.
  void finish(int k, double end_time);
  /// Puts the stopped teams' frozen values back after a kernel ran over them.
  void restore_stopped();
  RunSummary summary(int k) const;

  FastProblem P_;
  const FastVelocityPath& V_;
  int n_ = 0, T_ = 0, nreal_ = 0, R_ = 0, E_ = 0;
  // Robot arrays [c * R + r]: x (5), theta_hat (2), eta (2), u (2), theta_hat' (2), kinematics.
  std::vector<double> x_, th_, eta_, u_, thd_, sn_, cs_, q_, qd_, r_, a_, keep_;
  std::vector<double> l_, kc_, gam_, mv_, Iv_;
  std::vector<double> x_prev_, th_prev_;  // the state at the step's start (divergence)
  // Per-robot tracking (RunSummary's peaks).
  std::vector<double> peak2_, peak_v_, peak_w_, thmax2_, peak_u0_, peak_u1_;
  VelocityArrays arr_{};
  // Graph: the team's edges and every robot's neighbour list (channels).
  SampledBearings::TeamGraph graph_;
  std::vector<double> sign_;           // per channel: +1 when the robot is the edge's lower end
  std::vector<char> mode_, new_mode_;  // [team * E + e]
  std::vector<double> ag_, agd_;       // exact bearings: a_ij g, a_ij gd per team edge, 2 each
  SampledBearings sensor_;
  std::vector<Team> teams_;
  std::vector<char> touched_;                                         // per team, by apply_events()
  std::map<const std::vector<double>*, std::vector<double>> frozen_;  // stopped teams' values
  int running_ = 0;
  double t_ = 0.0, h_ = 0.0, out_period_ = 0.0, sense_period_ = 0.0;
  double segment_start_ = 0.0;
  long iterations_ = 0;
  long segment_steps_ = 0, next_out_ = 1, next_sense_ = 1, total_steps_ = 0;
  std::size_t next_event_ = 0;
  bool fresh_ = false;           // the command for the coming step is already computed
  bool stepped_ = false;         // the last step_once() took a step: x_prev_ is its start
  bool sums_of_sample_ = false;  // r_, a_, keep_ are the sums of the sensor's last sample
};

}  // namespace rendezvous::fast
