#include "rendezvous/fast/fast_engine.hpp"

#include <algorithm>
#include <atomic>
#include <barrier>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>
#include <thread>

#include "fast_kernels.hpp"
#include "isa.hpp"
#include "lane_kernel.hpp"
#include "step_clip.hpp"
#include "velocity_path_loop.hpp"
#include "rendezvous/error.hpp"
#include "rendezvous/fast/spatial.hpp"
#include "rendezvous/sim/body_grid.hpp"

namespace rendezvous::fast {

int num_states(ModelKind kind) {
  switch (kind) {
    case ModelKind::kUnicycle: return 5;
    case ModelKind::kPointMass3:
    case ModelKind::kUnderwater: return 6;
    default: return 4;  // planar point mass, two-link arm
  }
}
int num_dofs(ModelKind kind) {
  return kind == ModelKind::kPointMass3 || kind == ModelKind::kUnderwater ? 3 : 2;
}
int num_model_theta(ModelKind kind) {
  return kind == ModelKind::kTwoLinkArm ? 5 : kind == ModelKind::kUnderwater ? 10 : 0;
}

ModelKind robot_kind(const FastProblem& p, int robot) {
  return p.kinds.empty() ? p.model : p.kinds[robot % p.robots_per_team];
}
int robot_num_params(const FastProblem& p, int robot) {
  return p.num_params_of.empty() ? p.num_params : p.num_params_of[robot % p.robots_per_team];
}

void FastProblem::validate() const {
  require(robots_per_team >= 1, "fast: robots_per_team must be >= 1, got ", robots_per_team);
  require(num_teams >= 1, "fast: num_teams must be >= 1, got ", num_teams);
  const std::size_t R = static_cast<std::size_t>(robots_per_team) * num_teams;
  auto sized = [&](const std::vector<double>& v, const char* what) {
    require(v.size() == R, "fast: ", what, " must have ", R, " entries, got ", v.size());
  };
  const int nt = num_model_theta(model);
  const bool arm = nt > 0;  // a model given by its true theta (model_theta)
  if (!arm) sized(mass, "mass");
  sized(k_c, "k_c");
  sized(gamma, "gamma");
  if (arm) {
    require(num_params == nt, "fast: the model has ", nt, " parameters, got ", num_params);
    require(static_cast<int>(model_theta.size()) == nt, "fast: model_theta needs ", nt,
            " components, got ", model_theta.size());
    for (const auto& c : model_theta) sized(c, "model_theta[p]");
    for (std::size_t r = 0; r < R; ++r) {
      const auto& t = model_theta;
      const bool pd = model == ModelKind::kTwoLinkArm
                          ? t[1][r] > 0 && t[0][r] * t[1][r] > t[2][r] * t[2][r]
                          : t[0][r] > 0 && t[1][r] > 0 && t[2][r] > 0;
      require(pd, "fast: model_theta of robot ", r, " must give M positive definite");
    }
  } else if (model == ModelKind::kUnicycle) {
    sized(inertia, "inertia");
    sized(head_offset, "head_offset");
    require(num_params == 2, "fast: the unicycle has 2 parameters, got ", num_params);
    if (!kinds.empty()) {  // a mixed team of unicycles and planar point masses
      sized(drag, "drag");
      require(static_cast<int>(kinds.size()) == robots_per_team &&
                  static_cast<int>(num_params_of.size()) == robots_per_team,
              "fast: kinds and num_params_of need one entry per robot of a team");
      require(controller_rate_hz == 0.0 && !velocity.enabled,
              "fast: a mixed team runs the continuous law on the force path only");
      for (int r = 0; r < robots_per_team; ++r) {
        const bool uni = kinds[r] == ModelKind::kUnicycle;
        require(uni || kinds[r] == ModelKind::kPointMass2,
                "fast: a mixed team has unicycles and planar point masses only");
        require(uni ? num_params_of[r] == 2 : num_params_of[r] == 1 || num_params_of[r] == 2,
                "fast: robot ", r, " of the mixed team has ", num_params_of[r], " parameters");
      }
    }
  } else {
    require(kinds.empty(), "fast: a mixed team needs model = kUnicycle (the widest layout)");
    sized(drag, "drag");
    require(num_params == 1 || num_params == 2, "fast: a point mass has 1 or 2 parameters, got ",
            num_params);
  }
  for (std::size_t r = 0; r < R; ++r) {
    require(arm || (mass[r] > 0 && std::isfinite(mass[r])), "fast: mass[", r, "] must be > 0");
    require(k_c[r] > 0 && gamma[r] > 0, "fast: gains of robot ", r, " must be > 0");
    if (robot_kind(*this, static_cast<int>(r)) == ModelKind::kUnicycle)
      require(inertia[r] > 0 && head_offset[r] != 0, "fast: robot ", r, " needs I > 0 and l != 0");
  }
  require(static_cast<int>(initial_state.size()) == num_states(model), "fast: initial_state needs ",
          num_states(model), " components, got ", initial_state.size());
  for (const auto& c : initial_state) sized(c, "initial_state[c]");
  require(static_cast<int>(initial_theta_hat.size()) == num_params, "fast: initial_theta_hat needs ",
          num_params, " components, got ", initial_theta_hat.size());
  for (const auto& c : initial_theta_hat) sized(c, "initial_theta_hat[p]");
  for (const TeamEdge& e : edges) {
    require(e.i >= 0 && e.j >= 0 && e.i < robots_per_team && e.j < robots_per_team && e.i != e.j,
            "fast: bad edge (", e.i, ", ", e.j, ")");
    require(e.a_ij > 0 && std::isfinite(e.a_ij), "fast: edge weight must be > 0");
  }
  require(std::isfinite(delta) && delta >= 0.0, "fast: delta must be >= 0, got ", delta);
  require(delta > 0.0 || (std::isfinite(coincidence_radius) && coincidence_radius > 0.0),
          "fast: delta = 0 needs a coincidence_radius > 0, got ", coincidence_radius);
  require(controller_rate_hz >= 0.0 && std::isfinite(controller_rate_hz),
          "fast: controller_rate_hz must be >= 0, got ", controller_rate_hz);
  require(step > 0 && std::isfinite(step), "fast: step must be > 0, got ", step);
  require(duration > 0 && std::isfinite(duration), "fast: duration must be > 0");
  require(output_rate_hz > 0, "fast: output_rate_hz must be > 0");
  require(divergence_bound > 0, "fast: divergence_bound must be > 0");
  double last = 0.0;
  for (const FastEvent& e : events) {
    require(e.time >= last && e.time <= duration, "fast: events must be sorted, in [0, duration]");
    last = e.time;
    require(e.robot >= 0 && e.robot < robots_per_team, "fast: event robot out of range");
    require(e.team < num_teams, "fast: event team out of range");
    const ModelKind k = robot_kind(*this, e.robot);
    require(static_cast<int>(e.pose.size()) == (k == ModelKind::kUnicycle ? 3 : num_dofs(k)),
            "fast: event pose has the wrong size");
  }
  require(names.empty() || static_cast<int>(names.size()) == robots_per_team,
          "fast: names must be empty or one per robot of a team");
}

namespace {

constexpr int kChunk = 64;
constexpr int kNone = std::numeric_limits<int>::max();

/// A fixed set of worker threads running one function at a time; the calling
/// thread is worker 0. Barriers only: no allocation after construction.
class Pool {
 public:
  explicit Pool(int n) : n_(n), start_(n), done_(n), mid_(n) {
    for (int t = 1; t < n; ++t) workers_.emplace_back([this, t] { loop(t); });
  }
  ~Pool() {
    stop_ = true;
    if (n_ > 1) start_.arrive_and_wait();
    for (auto& w : workers_) w.join();
  }
  int size() const { return n_; }
  template <class F>
  void run(F& f) {
    if (n_ == 1) {
      f(0);
      return;
    }
    fn_ = [](void* ctx, int t) { (*static_cast<F*>(ctx))(t); };
    ctx_ = &f;
    start_.arrive_and_wait();
    f(0);
    done_.arrive_and_wait();
  }
  void sync() {
    if (n_ > 1) mid_.arrive_and_wait();
  }

 private:
  void loop(int t) {
    for (;;) {
      start_.arrive_and_wait();
      if (stop_) return;
      fn_(ctx_, t);
      done_.arrive_and_wait();
    }
  }
  int n_;
  std::barrier<> start_, done_, mid_;
  std::vector<std::thread> workers_;
  void (*fn_)(void*, int) = nullptr;
  void* ctx_ = nullptr;
  std::atomic<bool> stop_{false};
};

void atomic_min(std::atomic<int>& a, int v) {
  int cur = a.load(std::memory_order_relaxed);
  while (v < cur && !a.compare_exchange_weak(cur, v, std::memory_order_relaxed)) {
  }
}

struct TeamState {
  bool done = false;
  bool flag = false;  // Delta of (23) at the current time
  double flag_since = -1.0;
  double last_event_time = -1.0;
  long steps = 0;
  long switches = 0;
  double first_off = -1.0;
  double rendezvous_time = -1.0;
  RunStatus status = RunStatus::kOk;
  std::string message;
  int failed_robot = -1;
  double failed_time = 0.0;
  double end_time = 0.0;
  std::vector<EventOutcome> events;
  // The control effort, the integral of sum_i |tau_i|^2 by the reference's
  // right-endpoint rule (Run::track), and the time of its last term: of the held input
  // (sampled timing, track_inputs) or of the law at each step's start (the continuous
  // law, track_effort; the lane kernel keeps them in LaneTeam between lanes_in and lanes_out).
  double effort = 0.0, effort_t = 0.0;
  /// The term of time t: sum_i |tau_i|^2 at t times the time since the last term.
  void add_effort(double t, double tau2) {
    effort += (t - effort_t) * tau2;
    effort_t = t;
  }
  RunSummary final;  // filled when the team stops
  bool finalised = false;
};

}  // namespace

struct FastEngine::Impl {
  FastProblem P;
  FastOptions O;
  int n = 0, T = 0, S = 0, NS = 0, NP = 0, D = 0;
  int nreal = 0;               // robots of all teams
  int R = 0;                   // array stride: nreal padded to whole SIMD groups with robots at rest
  std::vector<int> perm;       // internal position within a team -> original index
  std::vector<int> inv_perm;   // original -> internal
  Soa st;                      // arrays (kernels)
  std::vector<int> blk;        // node blocks per thread
  std::vector<int> eown_off;   // size R + 1
  std::vector<int> cross_off;  // size threads + 1
  /// Per thread: the cross-edge terms of its robots that come before all others (lower
  /// neighbour in an earlier block) and after all others, each sorted by robot, then
  /// by neighbour.
  std::vector<std::vector<CrossTerm>> cross_first, cross_last;
  std::vector<int> team_edge_begin;  // first edge id of a team's owned edges (batch)
  int E = 0, E_team = 0;
  std::unique_ptr<Pool> pool;
  // per-thread partial reductions (single team)
  struct alignas(64) Partial {
    long active = 0, switches = 0;
    bool off = false;
  };
  std::vector<Partial> partial;
  std::vector<long> team_active, team_switch;
  std::vector<char> team_off;
  std::vector<TeamState> teams;
  std::unique_ptr<std::atomic<int>[]> bad_node;  // per team, min internal global node
  std::atomic<bool> any_bad{false};
  double t = 0.0;
  long next_out = 1;
  std::size_t next_event = 0;
  long iteration = 0;
  long total_steps = 0;
  int running = 0;
  std::chrono::steady_clock::time_point wall_start;
  std::vector<char> before_flags;
  // The lane kernel (lanes == true): the teams' state lives in lt between the sync
  // points below; st holds it only after lanes_out().
  bool lanes = false;
  int isa = 0;  // the lane kernel's build (lane_isa_resolve)
  LaneGraph lg;
  LaneParams lp;
  std::vector<LaneTeam> lt;
  int cur = 0;                 // lt[k].x[cur] is y, x[1 - cur] is yn
  std::vector<int> lane_edge;  // [team * E_team + edge lane] -> edge id in st
  // watch_centres(): lp.watch_dim > 0; the times of the steps before the last one of
  // the last pass (advance_pass), and the lane teams' logs of their centres at those
  // steps (LaneTeam::log: kLaneLogSteps - 1 steps of watch_dim x kLanes per team).
  std::vector<double> inner_times;
  std::vector<double> centre_log;
  // Sampled controller timing (controller_rate_hz > 0): ticks at k / rate_hz.
  double tick_period = 0.0;
  long next_tick = 1;
  int NU = 0;                  // inputs per robot: unicycle (force, torque) 2, point mass D
  std::vector<double> peak_u;  // sampled: [c * R + i] component-wise max |u| of the held input
  // delta = 0 with sensing.coincidence: stop. The time whose state the coincidence
  // check has seen (before an event at a boundary), and each edge's index in P.edges.
  bool stop_at_coincidence = false;
  double coincidence_checked = -1.0;
  std::vector<int> edge_rank;

  int team_of(int node) const { return node / n; }
  int original(int node) const { return (node / n) * n + perm[node % n]; }
  int internal(int robot) const { return (robot / n) * n + inv_perm[robot % n]; }
  /// Robots [a, b) (internal numbering) of one kind, and whether a point mass among
  /// them estimates b: the node pass runs each group's kernel. A homogeneous team is
  /// one group [0, R); a mixed team (FastProblem::kinds) one per run of equal kinds.
  struct Group {
    int a, b;
    ModelKind kind;
    double eb;
  };
  std::vector<Group> groups;
  /// Kind, physical states and parameters of global robot r (original numbering).
  ModelKind kind_of(int robot) const { return robot_kind(P, robot); }
  int states_of(int robot) const { return P.kinds.empty() ? NS : num_states(kind_of(robot)); }
  int width_of(int robot) const { return states_of(robot) + robot_num_params(P, robot); }
  /// Per robot r of a team (original numbering): its internal position inv_perm[r] and
  /// width_of(r), fixed at build: team_state reads these after every step instead of
  /// asking the problem robot by robot.
  struct Slot {
    int p, width;
  };
  std::vector<Slot> slots;
  int team_width = 0;  // sum of the widths: team_state's output size
  /// Physical state then theta_hat of robot r of team k (original numbering) into x.
  void robot_state(int k, int r, double* x) const {
    const Slot sl = slots[static_cast<std::size_t>(r)];
    if (lanes) {
      lanes_sync();
      const auto& xs = lt[static_cast<std::size_t>(k)].x[cur];
      for (int c = 0; c < sl.width; ++c) x[c] = xs[c][sl.p];
    } else {
      const double* y = st.y.data() + static_cast<std::size_t>(k) * n + sl.p;
      for (int c = 0; c < sl.width; ++c) x[c] = y[static_cast<std::size_t>(c) * R];
    }
  }

  void build();
  void measure(bool count_switches);
  /// One RK4 stage over every robot. Stage 0 decides the edges' modes (22) unless
  /// `decide` is false: it then reads the modes measure() left, as stages 1-3 do.
  void stage(int s, double h, bool decide = true);
  void reduce_modes(int tid);
  void bookkeeping_after_stage1();
  /// Per-team switches, first switch-off, Delta of (23) and regained times from
  /// team_active/team_switch/team_off at time t.
  void update_team_flags();
  void flag_check();
  void check_divergence(double t_new);
  void apply_events();
  void finalise_team(int team);
  /// Sampled timing: the reference's Run::track for the held input at the state y of
  /// time t: peak_u, and (effort) the control effort of the running teams.
  void track_inputs(bool effort);
  /// The continuous law: the reference's control-effort term of Run::track at the state y
  /// of time t for every running team, from the |tau_i|^2 of the law at y that the last
  /// stage 0 left in st.tau2, robots in the setup's order. The law at a step's end is the
  /// one the next step's stage 0 evaluates, so the loop calls this after each stage 0.
  void track_effort();
  /// The same where no step starts from y (a boundary with an event, which changes y,
  /// and the end): a stage 0 at y for its law (its stage state is dropped, the
  /// kinematics of y and the modes measure() decided are put back), then track_effort().
  void track_effort_at_y();
  /// delta = 0, sensing.coincidence: stop: every running team with an edge off (shorter
  /// than the radius) at t, from the modes last decided, stops with status kCoincidence
  /// (the reference's coincidence_check).
  void coincidence_stop();
  /// The step loop until t_stop; one_pass: one iteration only (a step or a burst).
  bool loop(double t_stop, bool one_pass = false);
  void build_lanes(const std::vector<int>& row, const std::vector<int>& ent);
  /// Up to `steps` lane-kernel steps (lane_step), the last one of length h_last;
  /// returns how many ran.
  int lane_pass(double h, int steps, double h_last);
  /// At most `cap` steps; *h_end > 0 when the last of them is the step clipped to the
  /// boundary, of that length.
  int burst_steps(double step, double boundary, double t_stop, int cap, double* h_end) const;
  static constexpr int kMaxBurst = 1 << 16;  ///< steps per burst at most
  void lanes_commit();
  /// st <- lt (state at both ends of the step, tracking, modes) for team k / all teams.
  void lanes_out(int k);
  void lanes_out();
  /// lt <- st (y, its kinematics, tracking, modes) for every team, after measure().
  void lanes_in();
  /// Where lane_step keeps whole groups of teams between passes, one per thread
  /// (LaneKeep): while one is live, lt holds only what each pass writes back, and
  /// lanes_sync() brings lt up to date; lanes_stale() after writing lt.
  mutable std::vector<LaneKeep> keeps;
  void lanes_sync() const;
  void lanes_stale();
  /// lanes_sync() unless components [first, first + count) of x are the watched ones
  /// (LaneParams::watch_dim), which every pass writes back.
  void lanes_read(int first, int count) const;
};

void FastEngine::Impl::build() {
  n = P.robots_per_team;
  T = P.num_teams;
  nreal = n * T;
  R = (nreal + 3) / 4 * 4;
  NS = num_states(P.model);
  NP = num_model_theta(P.model) > 0 ? num_model_theta(P.model) : 2;  // point mass: b masked when unused
  S = NS + NP;
  D = num_dofs(P.model);
  const int threads = std::max(1, std::min(O.threads, std::max(1, nreal / kChunk)));

  // Spatial renumbering of one team, from team 0's initial positions.
  perm.resize(n);
  for (int p = 0; p < n; ++p) perm[p] = p;
  const bool renumber = O.spatial_renumber < 0 ? n >= 4096 : O.spatial_renumber > 0;
  if (renumber) {
    std::vector<double> xs(n), ys(n);
    for (int p = 0; p < n; ++p) {
      xs[p] = P.initial_state[0][p];
      ys[p] = P.initial_state[1][p];
    }
    perm = morton_order(xs, ys);
  }
  inv_perm.resize(n);
  for (int p = 0; p < n; ++p) inv_perm[perm[p]] = p;

  // Blocks: aligned to teams for batches, even node split for one team.
  blk.assign(threads + 1, 0);
  for (int k = 0; k <= threads; ++k) {
    if (T > 1) blk[k] = static_cast<int>(static_cast<long>(T) * k / threads) * n;
    else blk[k] = static_cast<int>(static_cast<long>(nreal) * k / threads);
  }
  blk[threads] = R;  // the padding robots go with the last block
  auto block_of = [&](int node) {
    return static_cast<int>(std::upper_bound(blk.begin(), blk.end(), node) - blk.begin()) - 1;
  };

  // Team adjacency in internal numbering, sorted by neighbour.
  struct Adj {
    int j;
    double a;
  };
  std::vector<int> toff(n + 1, 0);
  for (const auto& e : P.edges) {
    ++toff[inv_perm[e.i] + 1];
    ++toff[inv_perm[e.j] + 1];
  }
  for (int p = 0; p < n; ++p) toff[p + 1] += toff[p];
  std::vector<Adj> tadj(toff[n]);
  {
    std::vector<int> fill(toff.begin(), toff.end() - 1);
    for (const auto& e : P.edges) {
      const int a = inv_perm[e.i], b = inv_perm[e.j];
      tadj[fill[a]++] = {b, e.a_ij};
      tadj[fill[b]++] = {a, e.a_ij};
    }
    for (int p = 0; p < n; ++p)
      std::sort(tadj.begin() + toff[p], tadj.begin() + toff[p + 1],
                [](const Adj& x, const Adj& y) { return x.j < y.j; });
  }
  E_team = static_cast<int>(P.edges.size());
  E = E_team * T;

  st.allocate(R, E, S, D);
  st.R = R;
  // delta = 0: an edge is on iff |q_i - q_j| >= coincidence_radius (the reference's
  // !(dist < radius)), i.e. > the double just below the radius.
  st.delta = P.delta > 0.0 ? P.delta : std::nextafter(P.coincidence_radius, 0.0);
  st.merge = P.delta == 0.0 && P.coincidence_merge;
  stop_at_coincidence = P.delta == 0.0 && !P.coincidence_merge;
  st.sampled = P.controller_rate_hz > 0.0;
  st.tick = true;  // the reference's tick at t = 0
  if (st.sampled) {
    tick_period = 1.0 / P.controller_rate_hz;
    // Held terms per robot: the unicycle's v', omega' and theta_hat' (4); a point mass's
    // tau (D) and both theta_hat' slots; an arm's or a vehicle's tau (D) and theta_hat'.
    const bool regressor_model = P.model == ModelKind::kTwoLinkArm || P.model == ModelKind::kUnderwater;
    const int terms = P.model == ModelKind::kUnicycle ? 4 : D + (regressor_model ? P.num_params : 2);
    st.held.assign(static_cast<std::size_t>(terms) * R, 0.0);
    NU = P.model == ModelKind::kUnicycle ? 2 : D;
    peak_u.assign(static_cast<std::size_t>(NU) * R, 0.0);
  }
  st.zero_force = P.isolated == IsolatedPolicy::kZeroForce;
  // The general kernels' build: FastOptions::lane_isa when given, else the best this
  // process may run (isa.hpp; an unknown RENDEZVOUS_MAX_ISA caps it at baseline here).
  st.isa = O.lane_isa < 0 ? isa_supported() : lane_isa_resolve(O.lane_isa);
  st.bound = P.divergence_bound;
  st.gravity = P.gravity;
  st.estimate_b = P.num_params == 2 ? 1.0 : 0.0;

  // Edge ids: owned (both ends in one block), ordered by lower end; then cross edges
  // grouped by the block of the lower end.
  eown_off.assign(R + 1, 0);
  int id = 0;
  for (int i = 0; i < R; ++i) {
    eown_off[i] = id;
    if (i >= nreal) continue;
    const int base = (i / n) * n, p = i % n, bi = block_of(i);
    for (int k = toff[p]; k < toff[p + 1]; ++k) {
      const int j = base + tadj[k].j;
      if (j > i && block_of(j) == bi) {
        st.ei[id] = i;
        st.ej[id] = j;
        st.w[id] = tadj[k].a;
        ++id;
      }
    }
  }
  eown_off[R] = id;
  cross_off.assign(threads + 1, id);
  for (int b = 0; b < threads; ++b) {
    cross_off[b] = id;
    for (int i = blk[b]; i < std::min(blk[b + 1], nreal); ++i) {
      const int base = (i / n) * n, p = i % n;
      for (int k = toff[p]; k < toff[p + 1]; ++k) {
        const int j = base + tadj[k].j;
        if (j > i && block_of(j) != b) {
          st.ei[id] = i;
          st.ej[id] = j;
          st.w[id] = tadj[k].a;
          ++id;
        }
      }
    }
  }
  cross_off[threads] = id;
  st.cross0 = eown_off[R];
  st.eg.assign(static_cast<std::size_t>(2 * D) * (E - st.cross0), 0.0);
  // CSR rows: entry = 2 * edge + (node is the upper end), sorted by neighbour.
  // Edge lookup through a per-node map of (neighbour -> id) built from ei/ej.
  std::vector<int> row(R + 1, 0), ent(2 * static_cast<std::size_t>(E), 0);
  {
    std::vector<int> lookup_off(R + 1, 0);
    for (int e = 0; e < E; ++e) ++lookup_off[st.ei[e] + 1];
    for (int i = 0; i < R; ++i) lookup_off[i + 1] += lookup_off[i];
    std::vector<int> by_lower(E);
    std::vector<int> fill(lookup_off.begin(), lookup_off.end() - 1);
    for (int e = 0; e < E; ++e) by_lower[fill[st.ei[e]]++] = e;
    auto find_edge = [&](int lo, int hi) {
      for (int k = lookup_off[lo]; k < lookup_off[lo + 1]; ++k)
        if (st.ej[by_lower[k]] == hi) return by_lower[k];
      return -1;
    };
    cross_first.assign(threads, {});
    cross_last.assign(threads, {});
    int pos = 0;
    for (int i = 0; i < R; ++i) {
      row[i + 1] = pos;
      if (i >= nreal) continue;
      const int base = (i / n) * n, p = i % n;
      for (int k = toff[p]; k < toff[p + 1]; ++k) {
        const int j = base + tadj[k].j;
        const int e = j > i ? find_edge(i, j) : find_edge(j, i);
        ent[pos++] = 2 * e + (i > j ? 1 : 0);
        if (e >= st.cross0) {
          const CrossTerm ct{i, 2 * (e - st.cross0) + (i > j ? 1 : 0)};
          (j < i ? cross_first : cross_last)[block_of(i)].push_back(ct);
        }
      }
      row[i + 1] = pos;
    }
  }

  // Per-robot parameters and state, internal numbering.
  for (int i = nreal; i < R; ++i) {  // padding: at rest, no neighbours, stays at rest
    st.m[i] = st.I[i] = st.kc[i] = st.gam[i] = 1.0;
    st.l[i] = robot_kind(P, nreal - 1) == ModelKind::kUnicycle ? 0.1 : 0.0;
  }
  if (const int nt = num_model_theta(P.model); nt > 0) {
    // Padding robots stay at rest: theta = [1, 1, 0, ...] (an arm: no gravity term, M = [2,
    // 1; 1, 1]) or [1, 1, 1, 0, ...] (an underwater vehicle: M = I, no damping, no trim).
    st.theta.assign(static_cast<std::size_t>(nt) * R, 0.0);
    const int ones = P.model == ModelKind::kTwoLinkArm ? 2 : 3;
    for (int i = 0; i < R; ++i) {
      for (int c = 0; c < nt; ++c)
        st.theta[c * R + i] = i < nreal ? P.model_theta[c][original(i)] : c < ones ? 1.0 : 0.0;
    }
  }
  for (int i = 0; i < nreal; ++i) {
    const int r = original(i);
    st.m[i] = num_model_theta(P.model) > 0 ? 1.0 : P.mass[r];
    st.kc[i] = P.k_c[r];
    st.gam[i] = P.gamma[r];
    if (kind_of(r) == ModelKind::kUnicycle) {
      st.I[i] = P.inertia[r];
      st.l[i] = P.head_offset[r];
    } else if (num_model_theta(P.model) > 0) {
      st.I[i] = 1.0;  // unused: the kernel reads st.theta
      st.l[i] = 0.0;
    } else {
      st.I[i] = P.drag[r];  // the point-mass kernel reads b from here
      st.l[i] = 0.0;
    }
    const int ns = states_of(r);  // a mixed team's point mass: theta_hat from component 4
    for (int c = 0; c < ns; ++c) st.y[c * R + i] = P.initial_state[c][r];
    for (int c = 0; c < NP; ++c)
      st.y[(ns + c) * R + i] = c < robot_num_params(P, r) ? P.initial_theta_hat[c][r] : 0.0;
  }
  slots.resize(n);
  team_width = 0;
  for (int r = 0; r < n; ++r) {
    slots[r] = {inv_perm[r], width_of(r)};
    team_width += slots[r].width;
  }
  // Groups of equal kind; the padding robots join the last one. A mixed team's point
  // masses form one group whether or not they estimate b (eb = -1: each its own,
  // st.eb_of), so that they share vectors.
  groups.clear();
  if (!P.kinds.empty()) st.eb_of.assign(R, 0.0);
  for (int i = 0; i < R; ++i) {
    const int r = original(std::min(i, nreal - 1));
    const ModelKind kind = kind_of(r);
    double eb = st.estimate_b;
    if (!P.kinds.empty()) {
      st.eb_of[i] = robot_num_params(P, r) == 2 ? 1.0 : 0.0;
      eb = kind == ModelKind::kUnicycle ? 0.0 : -1.0;
    }
    if (i >= nreal || (!groups.empty() && groups.back().kind == kind && groups.back().eb == eb))
      ++groups.back().b;
    else groups.push_back({i, i + 1, kind, eb});
  }

  for (int i = 0; i < R; ++i) {
    st.inv_m[i] = 1.0 / st.m[i];
    const ModelKind kind = robot_kind(P, original(std::min(i, nreal - 1)));
    st.inv_I[i] = kind == ModelKind::kUnicycle ? 1.0 / st.I[i] : 0.0;  // I holds b otherwise
  }
  // One set of parameters for the whole run (padding robots at rest with no neighbour
  // evolve to the same zeros under any finite parameters).
  st.uniform_params = true;
  for (int i = 1; i < nreal && st.uniform_params; ++i)
    for (const auto* v : {&st.m, &st.I, &st.l, &st.kc, &st.gam, &st.inv_m, &st.inv_I})
      if (std::memcmp(&(*v)[i], &(*v)[0], sizeof(double)) != 0) st.uniform_params = false;
  st.uniform_params = st.uniform_params && R >= 4 && P.kinds.empty();

  pool = std::make_unique<Pool>(threads);
  keeps = std::vector<LaneKeep>(static_cast<std::size_t>(threads));
  partial.assign(threads, Partial{});
  team_active.assign(T, 0);
  team_switch.assign(T, 0);
  team_off.assign(T, 0);
  teams.resize(T);
  for (auto& ts : teams) ts.events.reserve(P.events.size());
  bad_node = std::make_unique<std::atomic<int>[]>(T);
  for (int k = 0; k < T; ++k) bad_node[k].store(kNone);
  team_edge_begin.assign(T + 1, 0);
  for (int k = 0; k <= T; ++k) team_edge_begin[k] = k < T ? eown_off[k * n] : eown_off[R];
  running = T;
  before_flags.assign(T, 0);

  if (stop_at_coincidence) {
    edge_rank.assign(E, 0);
    for (int e = 0; e < E; ++e) {
      const int a = perm[st.ei[e] % n], b = perm[st.ej[e] % n];
      for (int k = 0; k < E_team; ++k)
        if (std::min(P.edges[k].i, P.edges[k].j) == std::min(a, b) &&
            std::max(P.edges[k].i, P.edges[k].j) == std::max(a, b))
          edge_rank[e] = k;
    }
  }

  // The lane kernel runs the continuous law with delta > 0 only.
  const bool fits =
      lane_kernel_fits(P.model, n, E_team) && !st.sampled && P.delta > 0.0 && P.kinds.empty();
  require(O.lane_kernel != 1 || fits, "fast: lane_kernel = 1 needs a team of at most ", kLanes,
          " robots and ", kLaneMaxEdges, " edges, the continuous law and delta > 0, got ", n, " and ",
          E_team);
  lanes = fits && O.lane_kernel != 0;
  if (lanes) isa = lane_isa_resolve(O.lane_isa);
  if (lanes) build_lanes(row, ent);
}

namespace {

/// Vectors of `width` lanes the lane kernel gives `count` robots or edges: a power of
/// two (lane_kernel_impl.hpp, by_robots and by_edges).
int lane_vectors(int count, int width) {
  int v = 1;
  while (v * width < count) v *= 2;
  return v;
}

/// A team's edges as the lane kernel reads them: edge e (lower end lo[e], upper end
/// hi[e] in internal numbering, weight w[e]) in lane lane[e] (lanes 0 .. E-1); robot p's
/// k-th neighbour through edge nb[p][k] with the sign sg[p][k] of (5).
struct TeamLanes {
  std::vector<int> lo, hi;
  std::vector<double> w;
  std::vector<std::vector<int>> nb;
  std::vector<std::vector<double>> sg;

  /// The LaneGraph of this team with edge e in lane lane[e], for vectors of `width`.
  /// Lanes from E on are zero edges (ends (z, z), weight 0: exactly zero terms), z the
  /// lower end of the first edge of their vector. A missing neighbour slot points at
  /// lane E (a zero lane) with sign +1 or, when the kernel computes no lane past the
  /// edges, at the first lane of the vector of its group's other slots with sign 0 (adds
  /// +-0 while the state is finite).
  LaneGraph graph(const std::vector<int>& lane, int width) const {
    const int n = static_cast<int>(nb.size()), E = static_cast<int>(lo.size());
    LaneGraph g;
    g.n = n;
    g.E = E;
    for (int e = 0; e < E; ++e) {
      g.ei[lane[e]] = lo[e];
      g.ej[lane[e]] = hi[e];
      g.w[lane[e]] = w[e];
    }
    for (int l = E; l < kLaneMaxEdges; ++l) {
      const int first = l / width * width;
      g.ei[l] = g.ej[l] = first < E ? g.ei[first] : 0;
    }
    const int lanes = lane_vectors(E, width) * width;  // the lanes the kernel computes
    for (int p = 0; p < kLanes; ++p) {
      g.valid[p] = p < n ? 1.0 : 0.0;
      if (p < n) g.K = std::max(g.K, static_cast<int>(nb[p].size()));
    }
    for (int k = 0; k < kLanes - 1; ++k)
      for (int r0 = 0; r0 < kLanes; r0 += width) {
        int table = -1;  // the vector of the group's first slot that has a neighbour
        for (int p = r0; p < r0 + width; ++p)
          if (p < n && k < static_cast<int>(nb[p].size())) {
            g.slot[k][p] = lane[nb[p][k]];
            g.sgn[k][p] = sg[p][k];
            if (table < 0) table = lane[nb[p][k]] / width;
          }
        const bool zero_lane = E < lanes;
        const int pad = zero_lane ? E : table >= 0 ? table * width : 0;
        const double pad_sign = zero_lane ? 1.0 : 0.0;
        for (int p = r0; p < r0 + width; ++p)
          if (!(p < n && k < static_cast<int>(nb[p].size()))) {
            g.slot[k][p] = pad;
            g.sgn[k][p] = pad_sign;
          }
      }
    // The vector every lane of a pick reads (LaneGraph::ei_one and the like).
    g.width = width;
    auto one = [&](const std::int64_t* idx) {
      for (int w = 1; w < width; ++w)
        if (idx[w] / width != idx[0] / width) return std::int8_t{-1};
      return static_cast<std::int8_t>(idx[0] / width);
    };
    for (int v = 0; v < kLaneMaxEdges / width; ++v) {
      g.ei_one[v] = one(g.ei + v * width);
      g.ej_one[v] = one(g.ej + v * width);
    }
    for (int k = 0; k < kLanes - 1; ++k)
      for (int r = 0; r < kLanes / width; ++r) g.slot_one[k][r] = one(g.slot[k] + r * width);
    return g;
  }

  /// How many of the kernel's picks of g read more than one vector: the two ends of
  /// every edge vector, and every neighbour slot of every robot vector.
  static int spread_picks(const LaneGraph& g) {
    const int RG = lane_vectors(g.n, g.width), EG = lane_vectors(g.E, g.width);
    int count = 0;
    for (int v = 0; v < EG; ++v) count += (g.ei_one[v] < 0) + (g.ej_one[v] < 0);
    for (int k = 0; k < g.K; ++k)
      for (int r = 0; r < RG; ++r) count += g.slot_one[k][r] < 0;
    return count;
  }

  /// Lanes for the edges that leave few picks reading two or more vectors (each such
  /// pick costs a permute per vector and blends on x86-64-v3): pairwise swaps from the
  /// given order while they help, at most 4 passes over the pairs (at most 4 * 120
  /// graphs for 16 edges). Any order gives the same bits: the sums (5) follow the
  /// neighbour order, not the lanes.
  std::vector<int> lanes(int width) const {
    const int E = static_cast<int>(lo.size());
    std::vector<int> lane(E);
    for (int e = 0; e < E; ++e) lane[e] = e;
    int best = spread_picks(graph(lane, width));
    bool better = true;
    for (int pass = 0; pass < 4 && better && best > 0; ++pass) {
      better = false;
      for (int a = 0; a < E; ++a)
        for (int b = a + 1; b < E; ++b) {
          std::swap(lane[a], lane[b]);
          const int c = spread_picks(graph(lane, width));
          if (c < best) {
            best = c;
            better = true;
          } else {
            std::swap(lane[a], lane[b]);
          }
        }
    }
    return lane;
  }
};

/// Whether components [first, first + dim) of a lane team's n robots are the same at the
/// step's end x[cur] as at its start x[1 - cur] (the loop flips cur instead of copying).
/// This and lane_components() are inlined: they run after every step of every team.
[[gnu::always_inline]] inline bool lane_centres_same(const LaneTeam& tm, int cur, int first, int dim,
                                                     int n) {
  const auto& now = tm.x[cur];
  const auto& before = tm.x[1 - cur];
  for (int c = first; c < first + dim; ++c)
    for (int p = 0; p < n; ++p)
      if (now[c][p] != before[c][p]) return false;
  return true;
}

/// `count` rows of kLanes lanes (a component each), robot by robot (robot r from lane
/// inv[r]) into out, count per robot: a lane team's state or its log of centres.
[[gnu::always_inline]] inline void lane_rows(const double (*rows)[kLanes], const int* inv, int n,
                                             int count, double* out) {
  if (count == 2) {  // planar centres (after every step of every team): the loop unrolled
    const double *x0 = rows[0], *x1 = rows[1];
    for (int r = 0; r < n; ++r) {
      out[2 * r] = x0[inv[r]];
      out[2 * r + 1] = x1[inv[r]];
    }
    return;
  }
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < count; ++c) out[r * count + c] = rows[c][inv[r]];
}

/// Components [first, first + count) of a lane team's end state x[cur], robot by robot
/// (robot r from lane inv[r]) into out, count per robot.
[[gnu::always_inline]] inline void lane_components(const LaneTeam& tm, int cur, const int* inv, int n,
                                                   int first, int count, double* out) {
  lane_rows(tm.x[cur] + first, inv, n, count, out);
}

}  // namespace

void FastEngine::Impl::build_lanes(const std::vector<int>& row, const std::vector<int>& ent) {
  // Team edges in internal numbering, lower end first; each robot's neighbours in
  // increasing order, as the CSR rows of st.
  TeamLanes tl;
  int edge_of[kLanes][kLanes];
  for (int e = 0; e < E_team; ++e) {
    const int a = inv_perm[P.edges[e].i], b = inv_perm[P.edges[e].j];
    tl.lo.push_back(std::min(a, b));
    tl.hi.push_back(std::max(a, b));
    tl.w.push_back(P.edges[e].a_ij);
    edge_of[a][b] = edge_of[b][a] = e;
  }
  tl.nb.resize(n);
  tl.sg.resize(n);
  for (int p = 0; p < n; ++p)
    for (int k = row[p]; k < row[p + 1]; ++k) {
      const int en = ent[k];
      const int q = st.ei[en >> 1] == p ? st.ej[en >> 1] : st.ei[en >> 1];
      tl.nb[p].push_back(edge_of[p][q]);
      tl.sg[p].push_back((en & 1) ? -1.0 : 1.0);
    }
  const int width = lane_width(isa);
  const std::vector<int> lane = tl.lanes(width);
  lg = tl.graph(lane, width);
  for (int r = 0; r < n && r < kLanes; ++r) lg.order[r] = static_cast<std::int8_t>(inv_perm[r]);
  int lane_of[kLanes][kLanes];
  for (int e = 0; e < E_team; ++e) lane_of[tl.lo[e]][tl.hi[e]] = lane_of[tl.hi[e]][tl.lo[e]] = lane[e];
  lp.kind = P.model;
  lp.delta = st.delta;
  lp.bound = st.bound;
  lp.gravity = st.gravity;
  lp.estimate_b = st.estimate_b;
  lp.zero_force = st.zero_force;
  // The engine's edge id of every team edge.
  lane_edge.assign(static_cast<std::size_t>(T) * E_team, 0);
  for (int e = 0; e < E; ++e) {
    const int k = team_of(st.ei[e]);
    lane_edge[static_cast<std::size_t>(k) * E_team + lane_of[st.ei[e] % n][st.ej[e] % n]] = e;
  }
  // Teams: lanes >= n are robots at rest with no neighbour (as st's padding). The kernel
  // never writes a lane past its RG robot vectors, so those stay as set here in both
  // x[0] and x[1] (its test of moved centres, centres_moved, leaves them out).
  lt.assign(T, LaneTeam{});
  for (int k = 0; k < T; ++k) {
    LaneTeam& tm = lt[k];
    for (int p = 0; p < kLanes; ++p) {
      const bool real = p < n;
      const int i = k * n + p;
      tm.m[p] = real ? st.m[i] : 1.0;
      tm.I[p] = real ? st.I[i] : 1.0;
      tm.kc[p] = real ? st.kc[i] : 1.0;
      tm.gam[p] = real ? st.gam[i] : 1.0;
      tm.l[p] = real ? st.l[i] : (P.model == ModelKind::kUnicycle ? 0.1 : 0.0);
      tm.inv_m[p] = real ? st.inv_m[i] : 1.0;
      tm.inv_I[p] = real ? st.inv_I[i] : 1.0;
      for (int c = 0; c < kLaneStates; ++c) tm.x[cur][c][p] = real && c < S ? st.y[c * R + i] : 0.0;
    }
  }
}

void FastEngine::Impl::lanes_sync() const {
  for (LaneKeep& keep : keeps) lane_sync(lg, lp, keep);
}

void FastEngine::Impl::lanes_stale() {
  for (LaneKeep& keep : keeps) keep.live = false;
}

void FastEngine::Impl::lanes_read(int first, int count) const {
  if (lp.watch_dim > 0 && first >= lp.watch_first && first + count <= lp.watch_first + lp.watch_dim)
    return;
  lanes_sync();
}

void FastEngine::Impl::lanes_out(int k) {
  lanes_sync();
  LaneTeam& tm = lt[k];
  for (int p = 0; p < n; ++p) {
    const int i = k * n + p;
    for (int c = 0; c < S; ++c) {
      st.y[c * R + i] = tm.x[cur][c][p];
      st.yn[c * R + i] = tm.x[1 - cur][c][p];
    }
    st.peak[i] = tm.peak[p];
    st.thmax[i] = tm.thmax[p];
    st.peak_v[i] = tm.peak_v[p];
    st.peak_w[i] = tm.peak_w[p];
  }
  for (int e = 0; e < E_team; ++e)
    st.mode[lane_edge[static_cast<std::size_t>(k) * E_team + e]] =
        static_cast<std::uint8_t>((tm.mode >> e) & 1u);
  teams[k].effort = tm.effort;
  teams[k].effort_t = tm.effort_t;
}

void FastEngine::Impl::lanes_out() {
  for (int k = 0; k < T; ++k) lanes_out(k);
}

void FastEngine::Impl::lanes_in() {
  lanes_sync();  // (lt's fields that st does not hold)
  lanes_stale();
  for (int k = 0; k < T; ++k) {
    LaneTeam& tm = lt[k];
    for (int p = 0; p < n; ++p) {
      const int i = k * n + p;
      for (int c = 0; c < S; ++c) tm.x[cur][c][p] = st.y[c * R + i];
      for (int c = 0; c < 2 * D; ++c) tm.kin[c][p] = st.kin_at(i)[c];
      tm.trig[0][p] = st.trig[i];
      tm.trig[1][p] = st.trig[R + i];
      tm.base[0][p] = st.base[i];
      tm.base[1][p] = st.base[R + i];
      tm.peak[p] = st.peak[i];
      tm.thmax[p] = st.thmax[i];
      tm.peak_v[p] = st.peak_v[i];
      tm.peak_w[p] = st.peak_w[i];
    }
    tm.effort = teams[k].effort;
    tm.effort_t = teams[k].effort_t;
    tm.mode = 0;
    for (int e = 0; e < E_team; ++e) {
      const bool on = st.mode[lane_edge[static_cast<std::size_t>(k) * E_team + e]] & 1;
      tm.mode |= (on ? 1u : 0u) << e;
      tm.on[e] = on ? 1.0 : 0.0;
    }
  }
}

int FastEngine::Impl::lane_pass(double h, int steps, double h_last) {
  int done = 1;
  auto body = [&](int tid) {
    const int k0 = std::min(T, blk[tid] / n), k1 = std::min(T, blk[tid + 1] / n);
    for (int k = k0; k < k1; ++k) lt[k].clock = t;  // the first step's start
    const int d = lane_step(lg, lp, lt.data() + k0, k1 - k0, cur, h, steps, h_last, isa,
                            &keeps[static_cast<std::size_t>(tid)]);
    if (tid == 0) done = d;
    auto bits = [](std::uint32_t x) {
      long c = 0;
      for (; x; x &= x - 1) ++c;
      return c;
    };
    for (int k = k0; k < k1; ++k) {
      const LaneTeam& tm = lt[k];
      team_active[k] = bits(tm.mode);
      team_switch[k] = bits(tm.mode ^ tm.last_mode);
      team_off[k] = (tm.last_mode & ~tm.mode) != 0;
      if (tm.bad) {
        atomic_min(bad_node[k], k * n);
        any_bad.store(true, std::memory_order_relaxed);
      }
    }
  };
  pool->run(body);
  return done;
}

/// How many steps of length `step` the lane kernel may run back to back from t: the
/// steps that, one by one, the loop would take as full steps before `boundary` (and
/// before t_stop and the end), and then the step it would clip to the boundary, while
/// the bookkeeping after each but the last one has nothing to do but count. lane_step
/// itself stops after a mode change; here, a team with Delta of (23) set must have no
/// event regain left to record and no rendezvous stop (hold) due at the start of an
/// inner step. One thread only: threads must step in lockstep.
int FastEngine::Impl::burst_steps(double step, double boundary, double t_stop, int cap,
                                  double* h_end) const {
  *h_end = 0.0;
  if (pool->size() != 1) return 1;
  bool hold = false;
  for (const TeamState& ts : teams) {
    if (ts.done || !ts.flag) continue;
    for (const EventOutcome& ev : ts.events)
      if (!ev.regained_time) return 1;
    hold = hold || P.rendezvous_hold_s >= 0.0;
  }
  // The bookkeeping at a step starting at tt would stop a team when
  // tt - flag_since >= hold: such a step may end a burst, never be inside one.
  auto quiet = [&](double tt) {
    if (!hold) return true;
    for (const TeamState& ts : teams)
      if (!ts.done && ts.flag && tt - ts.flag_since >= P.rendezvous_hold_s) return false;
    return true;
  };
  const double limit = boundary - 1e-12 * std::max(1.0, std::abs(boundary));
  int k = 1;
  if (!quiet(t)) return 1;
  double tt = t + step;
  for (; k < cap && tt < P.duration && tt < t_stop && tt + step < limit; tt += step) {
    ++k;
    if (!quiet(tt)) return k;
  }
  // The loop's next step from tt would be clipped to the boundary: with room for it,
  // the burst ends with it (a last step need not be quiet, as above).
  if (k < cap && tt < P.duration && tt < t_stop && !(tt + step < limit)) {
    const ClippedStep c = clip_step(tt, step, boundary);  // as the loop clips it from tt
    if (c.to_boundary && c.step > 0.0) {
      *h_end = c.step;
      return k + 1;
    }
  }
  return k;
}

void FastEngine::Impl::lanes_commit() { cur = 1 - cur; }

/// Cold path: kinematics of y for every robot, then every edge's mode, the per-robot
/// tracking and the per-team flags (the reference's modes_for + track).
void FastEngine::Impl::measure(bool count_switches) {
  for (const Group& g : groups) kinematics_all(g.kind, st, g.a, g.b);
  for (int k = 0; k < T; ++k) {
    team_active[k] = 0;
    team_switch[k] = 0;
    team_off[k] = 0;
  }
  for (int e = 0; e < E; ++e) {
    const int i = st.ei[e], j = st.ej[e];
    double d2 = 0.0;
    for (int c = 0; c < D; ++c) {
      const double dd = st.kin_at(j)[c] - st.kin_at(i)[c];
      d2 += dd * dd;
    }
    bool active = std::sqrt(d2) > st.delta;
    const bool old = st.mode[e] & 1;
    const bool merged = st.merge && ((st.mode[e] & 4) || !active);
    active = active && !merged;
    const int k = team_of(i);
    if (count_switches && active != old) {
      ++team_switch[k];
      if (old) team_off[k] = 1;
    }
    team_active[k] += active;
    st.mode[e] = static_cast<std::uint8_t>(active | (merged ? 4 : 0));
  }
  for (const Group& g : groups) track_all(g.kind, st, g.a, g.b);
  update_team_flags();
}

void FastEngine::Impl::reduce_modes(int tid) {
  // Called by thread tid after its stage-1 pass over the edges it owns. Bit 0 of a mode
  // is the new mode, bit 1 the mode of the previous step.
  auto reduce = [&](int e0, int e1, long& act, long& sw, bool& off, bool clear) {
    for (int e = e0; e < e1; ++e) {
      const std::uint8_t m = st.mode[e];
      act += m & 1;
      sw += ((m ^ (m >> 1)) & 1);
      off |= (m & 3) == 2;
      if (clear) st.mode[e] = m & 5;  // bit 2: merged, latched
    }
  };
  if (T == 1) {
    Partial p{};
    reduce(eown_off[blk[tid]], eown_off[blk[tid + 1]], p.active, p.switches, p.off, true);
    // The cross edges' modes are only read: other threads may still be reading their
    // bit 0 (add_cross_terms, zero-force policy) in this stage, so writing them here was
    // a data race (ThreadSanitizer, docs/sanitizers.md). Bit 1 needs no clearing: the
    // next stage 0 sets every cross edge's mode from its bit 0 (compute_edges, decide).
    reduce(cross_off[tid], cross_off[tid + 1], p.active, p.switches, p.off, false);
    partial[tid] = p;
  } else {
    // The last block also holds the padding robots (R - nreal < 4 of them, which is a
    // whole team's worth or more when n <= 3): no team of its own.
    for (int k = std::min(T, blk[tid] / n); k < std::min(T, blk[tid + 1] / n); ++k) {
      long act = 0, sw = 0;
      bool off = false;
      reduce(team_edge_begin[k], team_edge_begin[k + 1], act, sw, off, true);
      team_active[k] = act;
      team_switch[k] = sw;
      team_off[k] = off;
    }
  }
}

void FastEngine::Impl::stage(int s, double h, bool decide) {
  const StageCoef coef = stage_coef(s, h);
  const bool decides = s == 0 && decide;
  // Sampled timing: stages 1-3 read the held law, so no bearing is needed (stage 0
  // decides the modes, and evaluates the law at a tick); the sums stay 0.
  const bool bearings = !(st.sampled && s > 0);
  auto body = [&](int tid) {
    if (bearings) compute_edges(P.model, st, cross_off[tid], cross_off[tid + 1], decides, true);
    pool->sync();
    const std::vector<CrossTerm>& first = cross_first[tid];
    if (bearings) add_cross_terms(st, first.data(), first.data() + first.size());
    const CrossTerm* last = cross_last[tid].data();
    const CrossTerm* const last_end = last + cross_last[tid].size();
    bool bad = false;
    for (int a = blk[tid]; a < blk[tid + 1]; a += kChunk) {
      const int b = std::min(a + kChunk, blk[tid + 1]);
      if (bearings) compute_edges(P.model, st, eown_off[a], eown_off[b], decides, false);
      const CrossTerm* const from = last;
      while (last != last_end && last->robot < b) ++last;
      if (bearings) add_cross_terms(st, from, last);
      for (const Group& g : groups) {
        const int ga = std::max(a, g.a), gb = std::min(b, g.b);
        if (ga < gb) bad |= node_pass(g.kind, st, ga, gb, s, coef, g.eb);
      }
      if (bad && s == 3) {
        for (int i = a; i < b; ++i)
          if (i < nreal && !state_ok(st, S, i)) {
            atomic_min(bad_node[team_of(i)], i);
            any_bad.store(true, std::memory_order_relaxed);
          }
        bad = false;
      }
    }
    if (decides) reduce_modes(tid);
  };
  pool->run(body);
  if (s == 0) st.tick = false;  // a tick's law is held from now on
}

void FastEngine::Impl::update_team_flags() {
  for (int k = 0; k < T; ++k) {
    TeamState& ts = teams[k];
    if (ts.done) continue;
    ts.switches += team_switch[k];
    if (team_off[k] && ts.first_off < 0) ts.first_off = t;
    ts.flag = team_active[k] == 0;
    if (ts.flag && ts.rendezvous_time < 0) ts.rendezvous_time = t;
    for (EventOutcome& ev : ts.events)
      if (ts.flag && t >= ev.time && !ev.regained_time) ev.regained_time = t;
  }
}

void FastEngine::Impl::bookkeeping_after_stage1() {
  if (T == 1 && !lanes) {
    long act = 0, sw = 0;
    bool off = false;
    for (const Partial& p : partial) {
      act += p.active;
      sw += p.switches;
      off |= p.off;
    }
    team_active[0] = act;
    team_switch[0] = sw;
    team_off[0] = off;
  }
  update_team_flags();
  if (coincidence_checked != t) coincidence_stop();
  flag_check();
}

void FastEngine::Impl::coincidence_stop() {
  if (!stop_at_coincidence) return;
  coincidence_checked = t;
  for (int k = 0; k < T; ++k) {
    TeamState& ts = teams[k];
    if (ts.done || team_active[k] == E_team) continue;
    // The first edge in the setup's order that is off.
    int first = E_team, lo = 0, hi = 0;
    for (int e = 0; e < E; ++e)
      if (team_of(st.ei[e]) == k && !(st.mode[e] & 1) && edge_rank[e] < first) {
        first = edge_rank[e];
        lo = P.edges[first].i;
        hi = P.edges[first].j;
      }
    auto name = [&](int r) { return P.names.empty() ? "#" + std::to_string(r) : P.names[r]; };
    std::ostringstream os;
    os << "robots " << name(lo) << " and " << name(hi) << " met at t = " << t << " s (|q_i - q_j| < "
       << P.coincidence_radius
       << " m), where the ideal bearing (2) is singular; stopped (sensing.coincidence: stop)";
    ts.status = RunStatus::kCoincidence;
    ts.message = os.str();
    ts.failed_robot = lo;
    ts.failed_time = t;
    ts.end_time = t;
    finalise_team(k);
  }
}

/// The reference's end-of-iteration stop test, with the flags at the current time.
void FastEngine::Impl::flag_check() {
  const bool last_events = next_event >= P.events.size();
  for (int k = 0; k < T; ++k) {
    TeamState& ts = teams[k];
    if (ts.done) continue;
    if (ts.flag && ts.flag_since < 0.0) ts.flag_since = t;
    if (!ts.flag) ts.flag_since = -1.0;
    if (iteration > 0 && P.rendezvous_hold_s >= 0.0 && ts.flag && last_events &&
        t - ts.flag_since >= P.rendezvous_hold_s && t >= ts.last_event_time) {
      ts.end_time = t;
      finalise_team(k);
    }
  }
}

void FastEngine::Impl::check_divergence(double t_new) {
  if (!any_bad.load(std::memory_order_relaxed)) return;
  any_bad.store(false);
  for (int k = 0; k < T; ++k) {
    if (bad_node[k].load() == kNone) continue;
    bad_node[k].store(kNone);
    TeamState& ts = teams[k];
    if (ts.done) continue;
    if (lanes) lanes_out(k);
    // The first robot (original numbering) whose new state is bad, as the reference.
    for (int r = 0; r < n; ++r) {
      const int i = internal(k * n + r);
      const char* why = nullptr;
      bool finite = true;
      double xmax = 0.0, thmax = 0.0;
      const int ns = states_of(k * n + r);
      for (int c = 0; c < S; ++c) {
        const double v = st.yn[c * R + i];
        finite &= std::isfinite(v);
        (c < ns ? xmax : thmax) = std::max(c < ns ? xmax : thmax, std::abs(v));
      }
      if (!finite) why = "state became non-finite";
      else if (xmax > P.divergence_bound) why = "state exceeded the divergence bound";
      else if (thmax > P.divergence_bound) why = "theta_hat exceeded the divergence bound";
      if (!why) continue;
      std::ostringstream os;
      os << "robot " << (P.names.empty() ? "#" + std::to_string(r) : P.names[r])
         << " diverged at t = " << t_new << " s: " << why;
      ts.status = RunStatus::kDiverged;
      ts.message = os.str();
      ts.failed_robot = r;
      ts.failed_time = t_new;
      break;
    }
    ts.end_time = t;
    finalise_team(k);
    // Park the team at rest so its NaNs do not keep firing the check.
    for (int rr = 0; rr < n; ++rr) {
      const int i = k * n + rr;
      for (int c = 0; c < S; ++c) st.yn[c * R + i] = st.y[c * R + i];
    }
    if (lanes) {  // (lanes_out(k) synced lt)
      std::memcpy(lt[k].x[1 - cur], lt[k].x[cur], sizeof lt[k].x[cur]);
      lanes_stale();
    }
  }
}

void FastEngine::Impl::apply_events() {
  while (next_event < P.events.size() && P.events[next_event].time <= t) {
    const FastEvent& ev = P.events[next_event];
    std::vector<char>& before = before_flags;
    for (int k = 0; k < T; ++k) before[k] = teams[k].flag;
    for (int k = 0; k < T; ++k) {
      // A team that has stopped (a coincidence found at this boundary, divergence) keeps
      // its state: the reference stops before it applies the event.
      if ((ev.team >= 0 && ev.team != k) || teams[k].done) continue;
      const int i = internal(k * n + ev.robot);
      for (int c = 0; c < S; ++c)
        if (c < states_of(k * n + ev.robot)) st.y[c * R + i] = 0.0;
      for (std::size_t c = 0; c < ev.pose.size(); ++c) st.y[c * R + i] = ev.pose[c];
    }
    measure(false);
    for (int k = 0; k < T; ++k) {
      if (ev.team >= 0 && ev.team != k) continue;
      TeamState& ts = teams[k];
      if (ts.done) continue;
      EventOutcome out;
      out.time = ev.time;
      out.robot = ev.robot;
      out.lost = before[k] && !ts.flag;
      ts.events.push_back(out);
      ts.last_event_time = ev.time;
      ts.flag_since = ts.flag ? t : -1.0;
    }
    ++next_event;
  }
}

void FastEngine::Impl::finalise_team(int k) {
  if (lanes) lanes_out(k);
  TeamState& ts = teams[k];
  ts.done = true;
  --running;
  RunSummary& sum = ts.final;
  sum.status = ts.status;
  sum.message = ts.message;
  if (ts.failed_robot >= 0) {
    sum.failed_robot = ts.failed_robot;
    sum.failed_time = ts.failed_time;
  }
  sum.end_time = ts.end_time;
  sum.rendezvous_reached = ts.rendezvous_time >= 0;
  if (sum.rendezvous_reached) sum.rendezvous_time = ts.rendezvous_time;
  sum.events = ts.events;
  sum.edge_switches = ts.switches;
  if (ts.first_off >= 0) sum.first_switch_off_time = ts.first_off;
  sum.steps = ts.steps;
  // Final quantities at y (kinematics from y; the reference's edge_distances).
  std::vector<double> qx(static_cast<std::size_t>(n) * D);
  for (int r = 0; r < n; ++r) {
    const int i = internal(k * n + r);
    double q[3];
    kinematics_one(kind_of(k * n + r), st, i, q);
    for (int c = 0; c < D; ++c) qx[c * n + r] = q[c];
  }
  bool all_in = true;
  sum.final_total_distance = 0.0;
  for (const auto& e : P.edges) {
    double d2 = 0.0;
    for (int c = 0; c < D; ++c) {
      const double dd = qx[c * n + e.j] - qx[c * n + e.i];
      d2 += dd * dd;
    }
    const double d = std::sqrt(d2);
    sum.final_total_distance += d;
    all_in &= !(d > P.delta);
  }
  // delta = 0: Delta of (23) from the modes last decided (merged edges stay off).
  sum.rendezvous_at_end = P.delta > 0.0 ? all_in : team_active[k] == 0;
  sum.final_spread = O.final_spread ? team_spread(qx, n, D) : 0.0;
  sum.peak_speed.resize(n);
  sum.peak_linear_speed.assign(n, 0.0);  // models without v, omega: 0, as the reference
  sum.peak_angular_speed.assign(n, 0.0);
  sum.max_theta_hat_norm.resize(n);
  for (int r = 0; r < n; ++r) {
    const int i = internal(k * n + r);
    sum.peak_speed[r] = std::sqrt(st.peak[i]);
    if (kind_of(k * n + r) == ModelKind::kUnicycle) {
      sum.peak_linear_speed[r] = st.peak_v[i];
      sum.peak_angular_speed[r] = st.peak_w[i];
    }
    sum.max_theta_hat_norm[r] = std::sqrt(st.thmax[i]);
  }
  if (st.sampled) {  // the reference's peak_input of a sampled law
    sum.peak_input.assign(n, Eigen::VectorXd(NU));
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < NU; ++c) sum.peak_input[r][c] = peak_u[c * R + internal(k * n + r)];
  }
  sum.control_effort = ts.effort;
  sum.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  ts.finalised = true;
}

void FastEngine::Impl::track_inputs(bool effort) {
  for (int k = 0; k < T; ++k) {
    TeamState& ts = teams[k];
    if (ts.done) continue;
    double tau2 = 0.0;  // sum_i |tau_i|^2, robots in the setup's order as the reference
    for (int r = 0; r < n; ++r) {
      const int i = internal(k * n + r);
      double u[3];
      if (P.model == ModelKind::kUnicycle) {
        // The held v', omega' of (10) are u / m and u / I.
        u[0] = st.held[i] * st.m[i];
        u[1] = st.held[R + i] * st.I[i];
        // (18): tau = J^T u at the heading of y (UnicycleModel::force_from_input).
        const double phi = st.y[2 * R + i], c = std::cos(phi), s = std::sin(phi), l = st.l[i];
        const double tau0 = c * u[0] - s * u[1] / l, tau1 = s * u[0] + c * u[1] / l;
        tau2 += tau0 * tau0 + tau1 * tau1;
      } else {
        double sq = 0.0;  // a point mass: tau = u
        for (int c = 0; c < D; ++c) {
          u[c] = st.held[c * R + i];
          sq += u[c] * u[c];
        }
        tau2 += sq;
      }
      for (int c = 0; c < NU; ++c) peak_u[c * R + i] = std::max(peak_u[c * R + i], std::abs(u[c]));
    }
    if (effort) ts.add_effort(t, tau2);
    else ts.effort_t = t;
  }
}

void FastEngine::Impl::track_effort() {
  for (int k = 0; k < T; ++k) {
    TeamState& ts = teams[k];
    if (ts.done) continue;
    const double* tau2 = st.tau2.data() + static_cast<std::size_t>(k) * n;
    double sum = 0.0;  // as the lane kernel's track_effort (lane_kernel_impl.hpp)
    for (int r = 0; r < n; ++r) sum += tau2[slots[static_cast<std::size_t>(r)].p];
    ts.add_effort(t, sum);
  }
}

void FastEngine::Impl::track_effort_at_y() {
  // The law at y with the modes measure() decided there (the reference's modes_for(y)):
  // stage 0 does not decide them again, so the modes and the teams' active, switch and
  // off counts stay measure()'s (a distance within an ulp of delta could decide
  // otherwise through the kernels' fused sum).
  stage(0, P.step, /*decide=*/false);
  track_effort();
  for (const Group& g : groups) kinematics_all(g.kind, st, g.a, g.b);
}

bool FastEngine::Impl::loop(double t_stop, bool one_pass) {
  const double Tend = P.duration;
  const double out_period = 1.0 / P.output_rate_hz;
  const double h0 = P.step;
  inner_times.clear();
  for (bool first = true; running > 0 && t < Tend && t < t_stop && (first || !one_pass); first = false) {
    double boundary = std::min(Tend, static_cast<double>(next_out) * out_period);
    if (st.sampled) boundary = std::min(boundary, static_cast<double>(next_tick) * tick_period);
    if (next_event < P.events.size()) boundary = std::min(boundary, P.events[next_event].time);
    const ClippedStep clip = clip_step(t, h0, boundary);
    const double step = clip.step;
    bool to_boundary = clip.to_boundary;
    double last = step;  // the length of the pass's last step
    if (step > 0.0) {
      if (lanes) {
        // With watch_centres: one bit of LaneTeam::moved per inner step.
        const int cap = lp.watch_dim > 0 ? kLaneLogSteps : kMaxBurst;
        // The step clipped to the boundary after the burst's full steps joins it as its
        // last step (h_end > 0), as the loop would take it next.
        double h_end = 0.0;
        const int want = to_boundary ? 1 : burst_steps(step, boundary, t_stop, cap, &h_end);
        if (lp.watch_dim > 0) {
          for (int k = 0; k < T; ++k) {
            LaneTeam& tm = lt[static_cast<std::size_t>(k)];
            tm.watch = !teams[k].done;
            tm.moved = 0;
          }
        }
        const int done = lane_pass(step, want, h_end > 0.0 ? h_end : step);
        if (h_end > 0.0 && done == want) {  // the burst reached the boundary
          last = h_end;
          to_boundary = true;
        }
        // Steps before the last one of a burst: committed by lane_step, with no mode
        // change and no flag, so the loop's bookkeeping for them is the step count.
        for (int k = 1; k < done; ++k) {
          t = t + step;
          ++total_steps;
          for (auto& ts : teams)
            if (!ts.done) ++ts.steps;
          ++iteration;
          cur = 1 - cur;
          if (lp.watch_dim > 0) inner_times.push_back(t);
        }
        bookkeeping_after_stage1();
        if (running == 0) break;
      } else {
        stage(0, step);
        // The reference tracks the input of its tick at t = 0 before the first step.
        if (st.sampled && total_steps == 0) track_inputs(false);
        if (!st.sampled) track_effort();  // the law at y: the reference's at the last step's end
        bookkeeping_after_stage1();
        if (running == 0) break;
        stage(1, step);
        stage(2, step);
        stage(3, step);
      }
      const double t_new = to_boundary ? boundary : t + last;
      check_divergence(t + last);
      if (lanes) lanes_commit();
      else std::swap(st.y, st.yn);
      t = t_new;
      ++total_steps;
      for (auto& ts : teams)
        if (!ts.done) ++ts.steps;
      if (st.sampled) track_inputs(true);
    } else {
      t = boundary;  // (practically unreachable: the reference does the same)
      if (lanes) lanes_out();
      measure(true);
      if (lanes) lanes_in();
      ++iteration;
      flag_check();
      if (running == 0) break;
      --iteration;
    }
    ++iteration;
    if (to_boundary) {
      if (next_event < P.events.size() && P.events[next_event].time <= t) {
        if (lanes) lanes_out();
        measure(true);                         // the reference's modes_for + track after the step
        if (!st.sampled) track_effort_at_y();  // the next step starts from the event's state
        if (lanes) lanes_in();  // the tracked peaks, for a team coincidence_stop() finalises
        coincidence_stop();
        apply_events();
        if (lanes) lanes_in();
      }
      // A controller tick: the next step's stage 0 evaluates the law (held after it).
      if (st.sampled && t >= static_cast<double>(next_tick) * tick_period - 1e-12) {
        st.tick = true;
        while (static_cast<double>(next_tick) * tick_period <= t + 1e-12) ++next_tick;
      }
      if (t >= static_cast<double>(next_out) * out_period - 1e-12)
        while (static_cast<double>(next_out) * out_period <= t + 1e-12) ++next_out;
    }
  }
  if (t >= Tend && running > 0) {
    if (lanes) lanes_out();
    measure(true);  // tracks the final state's peaks and max |theta_hat| (track_all)
    if (!st.sampled) track_effort_at_y();  // and the control effort's last term
    // Back into the lane teams, which finalise_team() reads (lanes_out): else the final
    // state's peaks tracked here were lost and a lane-kernel run reported the peaks up to
    // the last step's start, where the reference's include the final state.
    if (lanes) lanes_in();
    if (coincidence_checked != t) coincidence_stop();
    for (int k = 0; k < T; ++k)
      if (!teams[k].done) {
        teams[k].end_time = t;
        finalise_team(k);
      }
  }
  return running > 0;
}

}  // namespace rendezvous::fast

namespace rendezvous::fast {

FastEngine::FastEngine(FastProblem problem, const FastOptions& options) {
  problem.validate();
  require(options.threads >= 1, "fast: threads must be >= 1, got ", options.threads);
  if (problem.velocity.enabled) {  // Section V's velocity path: its own loop
    velocity_ = std::make_unique<VelocityPathLoop>(std::move(problem), options.lane_isa);
    return;
  }
  impl_ = std::make_unique<Impl>();
  impl_->P = std::move(problem);
  impl_->O = options;
  impl_->build();
  // The per-robot inputs now live in the engine's arrays.
  for (auto* v : {&impl_->P.mass, &impl_->P.inertia, &impl_->P.head_offset, &impl_->P.drag,
                  &impl_->P.k_c, &impl_->P.gamma})
    std::vector<double>().swap(*v);
  std::vector<std::vector<double>>().swap(impl_->P.initial_state);
  std::vector<std::vector<double>>().swap(impl_->P.initial_theta_hat);
  impl_->wall_start = std::chrono::steady_clock::now();
  // The reference: events at t = 0 first, then modes and tracking at t = 0.
  impl_->measure(false);
  impl_->apply_events();
  if (impl_->lanes) impl_->lanes_in();
  for (TeamState& ts : impl_->teams) ts.flag_since = ts.flag ? 0.0 : -1.0;
}

FastEngine::~FastEngine() = default;

bool FastEngine::advance(double t_stop) {
  return velocity_ ? velocity_->advance(t_stop) : impl_->loop(t_stop);
}
bool FastEngine::advance_pass() {
  if (velocity_)
    return velocity_->advance(
        std::nextafter(velocity_->time(), std::numeric_limits<double>::infinity()));
  return impl_->loop(std::numeric_limits<double>::infinity(), true);
}
void FastEngine::watch_centres(int first, int dim) {
  require(first >= 0 && dim >= 1 && dim <= 3, "fast: watch_centres: components [", first, ", ",
          first + dim, ")");
  if (velocity_ || !impl_->lanes) return;  // one step per pass: nothing to watch
  require(first + dim <= impl_->NS, "fast: watch_centres: components [", first, ", ", first + dim,
          ") out of the ", impl_->NS, " physical states");
  Impl& m = *impl_;
  m.lanes_sync();  // what the passes wrote back depends on the watched components
  m.lp.watch_first = first;
  m.lp.watch_dim = dim;
  const std::size_t per_team = static_cast<std::size_t>(kLaneLogSteps - 1) * dim * kLanes;
  m.centre_log.assign(per_team * m.lt.size(), 0.0);
  for (std::size_t k = 0; k < m.lt.size(); ++k) m.lt[k].log = m.centre_log.data() + k * per_team;
}
std::uint64_t FastEngine::inner_steps_moved(int team) const {
  if (velocity_ || !impl_->lanes) return 0;  // no inner steps (and no lane teams)
  require(team >= 0 && team < impl_->T, "fast: team out of range");
  return impl_->lt[static_cast<std::size_t>(team)].moved;
}
void FastEngine::inner_centres(int team, std::size_t step, double* out) const {
  require(step < static_cast<std::size_t>(kLaneLogSteps) && (inner_steps_moved(team) >> step & 1),
          "fast: inner_centres: inner step ", step, " of team ", team, " did not move its centres");
  const Impl& m = *impl_;
  const int dim = m.lp.watch_dim;
  const double* log =
      m.lt[static_cast<std::size_t>(team)].log + step * static_cast<std::size_t>(dim) * kLanes;
  lane_rows(reinterpret_cast<const double(*)[kLanes]>(log), m.inv_perm.data(), m.n, dim, out);
}
std::span<const double> FastEngine::inner_step_times() const {
  if (velocity_) return {};
  return impl_->inner_times;
}
void FastEngine::run() { advance(std::numeric_limits<double>::infinity()); }
double FastEngine::time() const { return velocity_ ? velocity_->time() : impl_->t; }
long FastEngine::steps() const { return velocity_ ? velocity_->steps() : impl_->total_steps; }
int FastEngine::num_robots() const { return velocity_ ? velocity_->num_robots() : impl_->nreal; }
bool FastEngine::velocity_path() const { return velocity_ != nullptr; }

void FastEngine::team_inputs(int team, double* eta, double* u, double* g, double* gd) const {
  require(velocity_ != nullptr, "fast: team_inputs needs the velocity path");
  require(team >= 0 && team < velocity_->num_teams(), "fast: team out of range");
  velocity_->team_inputs(team, eta, u, g, gd);
}

std::vector<RunSummary> FastEngine::summaries() const {
  if (velocity_) return velocity_->summaries();
  Impl& m = *impl_;
  std::vector<RunSummary> out;
  for (int k = 0; k < m.T; ++k) {
    if (!m.teams[k].finalised) {
      m.teams[k].end_time = m.t;
      m.finalise_team(k);
      ++m.running;  // still running: finalising only took a snapshot
      m.teams[k].done = false;
      m.teams[k].finalised = false;
      out.push_back(m.teams[k].final);
      continue;
    }
    out.push_back(m.teams[k].final);
  }
  return out;
}

std::vector<double> FastEngine::state(int robot) const {
  if (velocity_) {
    require(robot >= 0 && robot < velocity_->num_robots(), "fast: robot out of range");
    return velocity_->state(robot);
  }
  const Impl& m = *impl_;
  require(robot >= 0 && robot < m.nreal, "fast: robot out of range");
  std::vector<double> x(static_cast<std::size_t>(m.width_of(robot)));
  m.robot_state(robot / m.n, robot % m.n, x.data());
  return x;
}

long FastEngine::active_edges(int team) const {
  if (velocity_) {
    require(team >= 0 && team < velocity_->num_teams(), "fast: team out of range");
    return velocity_->active_edges(team);
  }
  require(team >= 0 && team < impl_->T, "fast: team out of range");
  return impl_->team_active[team];
}

bool FastEngine::team_running(int team) const {
  if (velocity_) {
    require(team >= 0 && team < velocity_->num_teams(), "fast: team out of range");
    return velocity_->team_running(team);
  }
  require(team >= 0 && team < impl_->T, "fast: team out of range");
  return !impl_->teams[static_cast<std::size_t>(team)].done;
}

void FastEngine::team_state(int team, double* y) const {
  if (velocity_) {
    require(team >= 0 && team < velocity_->num_teams(), "fast: team out of range");
    return velocity_->team_state(team, y);
  }
  const Impl& m = *impl_;
  require(team >= 0 && team < m.T, "fast: team out of range");
  for (int r = 0; r < m.n; ++r) {  // [x_0; theta_hat_0; x_1; ...], each robot its own width
    m.robot_state(team, r, y);
    y += m.slots[static_cast<std::size_t>(r)].width;
  }
}

void FastEngine::team_components(int team, int first, int count, double* out) const {
  if (velocity_) {
    require(team >= 0 && team < velocity_->num_teams(), "fast: team out of range");
    require(first >= 0 && count >= 0 && first + count <= 5, "fast: components [", first, ", ",
            first + count, ") out of the 5 physical states");
    return velocity_->team_components(team, first, count, out);
  }
  const Impl& m = *impl_;
  require(team >= 0 && team < m.T, "fast: team out of range");
  require(first >= 0 && count >= 0 && first + count <= m.NS, "fast: components [", first, ", ",
          first + count, ") out of the ", m.NS, " physical states");
  // internal(team * n + r) = team * n + inv_perm[r], without internal()'s divisions
  // (this runs after every step for every team).
  if (m.lanes) {
    m.lanes_read(first, count);
    return lane_components(m.lt[static_cast<std::size_t>(team)], m.cur, m.inv_perm.data(), m.n, first,
                           count, out);
  }
  for (int r = 0; r < m.n; ++r) {
    const int p = m.inv_perm[static_cast<std::size_t>(r)];
    double* o = out + static_cast<std::size_t>(r) * count;
    for (int c = 0; c < count; ++c) o[c] = m.st.y[(first + c) * m.R + team * m.n + p];
  }
}

bool FastEngine::team_bodies_apart(int team, int first, int dim, const double* radii,
                                   double skip) const {
  if (velocity_) return velocity_->team_bodies_apart(team, first, dim, radii, skip);
  const Impl& m = *impl_;
  // Called after every step for every running team (src/fast/fast_simulator.cpp): no
  // require() here; the caller passes the monitor's own slice and dimension.
  if (m.lanes) m.lanes_read(first, dim);
  auto coord = [&](int c, int p) {
    return m.lanes ? m.lt[static_cast<std::size_t>(team)].x[m.cur][first + c][p]
                   : m.st.y[(first + c) * m.R + team * m.n + p];
  };
  for (int a = 0; a < m.n; ++a) {
    const int pa = m.inv_perm[static_cast<std::size_t>(a)];
    for (int b = a + 1; b < m.n; ++b) {
      const int pb = m.inv_perm[static_cast<std::size_t>(b)];
      double d2 = 0.0;
      for (int c = 0; c < dim; ++c) {
        const double e = coord(c, pb) - coord(c, pa);
        d2 += e * e;
      }
      if (!gap_at_least(d2, skip, radii[a], radii[b])) return false;  // NaN: false too
    }
  }
  return true;
}

bool FastEngine::team_centres_moved(int team, int first, int dim, double* out) const {
  // impl_ is empty on the velocity path: test velocity_ before binding to it.
  if (velocity_ || !impl_->lanes) {
    if (team_centres_unchanged(team, first, dim)) return false;
    team_components(team, first, dim, out);
    return true;
  }
  // The lanes: team_centres_unchanged()'s comparison, then team_components()'s copy,
  // without their checks (the caller passes the monitor's own slice and dimension).
  const Impl& m = *impl_;
  m.lanes_read(first, dim);
  const LaneTeam& tm = m.lt[static_cast<std::size_t>(team)];
  if (lane_centres_same(tm, m.cur, first, dim, m.n)) return false;
  lane_components(tm, m.cur, m.inv_perm.data(), m.n, first, dim, out);
  return true;
}

bool FastEngine::team_centres_unchanged(int team, int first, int dim) const {
  if (velocity_) return velocity_->team_centres_unchanged(team, first, dim);
  const Impl& m = *impl_;
  // After a step the end state is x[cur] (lanes) or y, its start x[1 - cur] or yn (the
  // loop flips or swaps instead of copying); an event after the step changes only the
  // former. Every robot of the team, in internal order (the order does not matter).
  if (m.lanes) {
    m.lanes_read(first, dim);
    return lane_centres_same(m.lt[static_cast<std::size_t>(team)], m.cur, first, dim, m.n);
  }
  for (int c = first; c < first + dim; ++c) {
    const std::size_t o = static_cast<std::size_t>(c) * m.R + static_cast<std::size_t>(team) * m.n;
    for (int p = 0; p < m.n; ++p)
      if (m.st.y[o + p] != m.st.yn[o + p]) return false;
  }
  return true;
}

}  // namespace rendezvous::fast
