#pragma once

// The engine's kernel for small teams (private header): one team of at most
// kLanes robots lives in a few vectors per state component, robot r in lane r, so a
// whole RK4 step runs on a handful of registers with no gather through memory.
// The bearings of the team's edges fill a few more vectors (each edge once, used by
// both ends); the sums (5) over N_i are permutes of those vectors.
// A call with at least W teams (a sweep's chunk, a batch) also runs whole groups of W
// teams as Blocks (lane_kernel_impl.hpp): team w of a group in lane w of every vector,
// each robot's quantity a vector of its own, so no lane is padding and the sums (5)
// index their edges' vectors instead of permuting. The caller's LaneKeep holds the
// Blocks between calls. A Block's lane does a LaneTeam lane's operations.
//
// It performs, lane by lane, exactly the IEEE operations of the general kernels in
// fast_kernels.cpp (same formulas, same order, neighbours summed in increasing order
// from 0), so its results are bit-identical to theirs. One source
// (lane_kernel_impl.hpp) is compiled three times, each at its registers' width
// (kLaneWidth): baseline x86-64 (2 doubles per vector), x86-64-v3 (4) and AVX-512F
// (8), all without FMA contraction (the only FMAs are mul_add's, correctly rounded in
// hardware and in software alike), and picked at run time; every build gives the same
// bits. The v3 and AVX-512 objects must not
// share any inline function with other objects (the linker keeps one copy of each,
// which could then run on a processor without those instructions): what they use is
// in unnamed namespaces, and `nm` lists only their lane_step and lane_sync as defined.

#include <cstddef>
#include <cstdint>

#include "rendezvous/fast/fast_problem.hpp"

namespace rendezvous::fast {

constexpr int kLanes = 8;          ///< robots per team at most
constexpr int kLaneMaxEdges = 16;  ///< edges per team at most
constexpr int kLaneStates = 8;     ///< S = physical states + 2 parameter estimates, at most
/// Doubles per vector of each build (lane_isa 0, 1, 2): its register width. A team
/// takes ceil(n / W) vectors per robot quantity and ceil(E / W) per edge quantity,
/// rounded up to powers of two.
constexpr int kLaneWidth[3] = {2, 4, 8};

/// The team graph in lane form, shared by every team of a run.
struct alignas(64) LaneGraph {
  int n = 0;  ///< robots
  int E = 0;  ///< edges (<= kLaneMaxEdges)
  int K = 0;  ///< neighbour slots: the largest degree
  /// Edge lanes 0 .. E-1 (in an order the engine picks: fast_engine.cpp, TeamLanes):
  /// lower end ei < upper end ej (lanes of robots); padding lanes are an edge (z, z) of
  /// weight 0, whose bearing terms are exactly zero.
  alignas(64) std::int64_t ei[kLaneMaxEdges] = {};
  alignas(64) std::int64_t ej[kLaneMaxEdges] = {};
  alignas(64) double w[kLaneMaxEdges] = {};  ///< a_ij, 0 on padding
  /// Slot k of robot r: its k-th neighbour in increasing order, as the edge lane
  /// slot[k][r] and the sign of (5) (+1 lower end, -1 upper end). A robot with fewer
  /// than k + 1 neighbours points at a padding edge lane (exactly zero terms) with sign
  /// +1, or, when every lane of the build's edge vectors (lane_width) holds an edge, at
  /// edge 0 with sign 0 (adds +-0 while the state is finite).
  alignas(64) std::int64_t slot[kLanes - 1][kLanes] = {};
  alignas(64) double sgn[kLanes - 1][kLanes] = {};
  alignas(64) double valid[kLanes] = {};  ///< 1 on lanes < n
  /// The lane of the setup's robot r (r < n): the control effort sums |tau|^2 in the
  /// setup's order, as the engine's general path does (FastEngine::Impl::track_effort).
  std::int8_t order[kLanes] = {};
  /// The width (lane_width) that `one` was worked out for, and for it the vector of
  /// its table that every lane of a pick reads, or -1 when they read several: the lower
  /// ends (ei) and the upper ends (ej) of edge vector v, slot k of robot vector r.
  /// The kernel then permutes that vector alone; it ignores `one` built for another width.
  int width = 0;
  std::int8_t ei_one[kLaneMaxEdges / 2] = {}, ej_one[kLaneMaxEdges / 2] = {};
  std::int8_t slot_one[kLanes - 1][kLanes / 2] = {};
};

/// What one run shares with every team besides the graph.
struct LaneParams {
  ModelKind kind = ModelKind::kUnicycle;
  double delta = 0.6, bound = 1e6, gravity = 0.0, estimate_b = 0.0;
  bool zero_force = false;
  /// watch_dim > 0: after every step of a burst but the last, each watched team
  /// (LaneTeam::watch) logs components [watch_first, watch_first + watch_dim) of its
  /// state, its body centres, when that step changed their bits (LaneTeam::log, moved),
  /// so that the collision report (docs/bodies.md) sees every inner step's centres
  /// (FastEngine::watch_centres). A burst then has at most kLaneLogSteps steps.
  int watch_first = 0, watch_dim = 0;
};

/// One team's state, structure-of-arrays over its robots (lanes).
struct alignas(64) LaneTeam {
  /// x[cur]: state at the start of the step, x[1 - cur]: at its end (the engine flips
  /// cur instead of copying).
  double x[2][kLaneStates][kLanes];
  double ys[kLaneStates][kLanes];   ///< RK4 stage state
  double acc[kLaneStates][kLanes];  ///< RK4 sum of the stage derivatives
  double kin[6][kLanes];            ///< q (D components) then qd of the current stage state
  double trig[2][kLanes];           ///< sin, cos of the unicycle's stage heading
  double base[2][kLanes];           ///< sin, cos of the unicycle's heading in x[cur]
  double eg[6][kLaneMaxEdges];      ///< a_ij g_ij (D) then a_ij gd_ij (D) per edge
  double on[kLaneMaxEdges];         ///< 1 for an active edge (22), else 0
  double m[kLanes], I[kLanes], l[kLanes], kc[kLanes], gam[kLanes];  ///< I holds b for a point mass
  double inv_m[kLanes], inv_I[kLanes];                              ///< 1 / m, 1 / I (unicycle)
  double peak[kLanes], thmax[kLanes];     ///< max |qd|^2, max |theta_hat|^2 seen at step starts
  double peak_v[kLanes], peak_w[kLanes];  ///< max |v|, max |omega| (unicycle), likewise
  double tau2[kLanes];                    ///< |tau|^2 of the law at the step's start (stage 0)
  /// The control effort so far (the integral of sum_i |tau_i|^2 by the reference's
  /// right-endpoint rule, Run::track), the time of its last term, and the time of the
  /// step's start (the engine sets it before lane_step; each step adds h to it, as the
  /// engine adds h to its time).
  double effort = 0.0, effort_t = 0.0, clock = 0.0;
  std::uint32_t mode = 0;       ///< bit e: edge e active in this step
  std::uint32_t last_mode = 0;  ///< the same, previous step
  bool bad = false;             ///< the step's end state is non-finite or out of bound
  /// Every edge is inactive in this step (on all 0, decided at its first stage): the
  /// terms of (5) are then +-0 and their sums exactly +0, so the later stages skip them.
  bool edges_off = false;
  bool watch = false;       ///< LaneParams::watch_dim applies to this team
  bool step_moved = false;  ///< a watched team's last step changed its centres' bits
  /// A watched team's centres after inner step s of the burst (s < kLaneLogSteps - 1),
  /// logged when that step changed their bits, all kLanes lanes: component
  /// watch_first + c at log + (s * watch_dim + c) * kLanes. Bit s of `moved` says that
  /// step s logged; the engine clears it before each burst. Set by the engine.
  double* log = nullptr;
  std::uint64_t moved = 0;
};

/// Steps per burst at most while LaneParams::watch_dim > 0: one bit of LaneTeam::moved
/// per inner step.
constexpr int kLaneLogSteps = 64;

/// Where lane_step keeps a caller's teams between calls, in its own team-major form
/// (Blocks of W teams: lane_kernel_impl.hpp), so that a run's steps need not move every
/// team's whole state in and out at each call. One per thread that calls lane_step, owned
/// by the caller. While `live`, the Blocks hold teams[0, count / W * W) of the last call,
/// and those LaneTeams hold only what every call writes back: mode, last_mode, bad,
/// step_moved, moved and the log, and, with LaneParams::watch_dim > 0, the watched
/// components of both halves of x. lane_sync() writes the rest back (the Blocks stay
/// live; once after the calls since the last sync, `dirty`). A caller that writes one of those LaneTeams
/// calls lane_sync() before and sets live = false after; a call for other teams or another count syncs
/// the old ones first. The caller sets LaneTeam::clock, watch and moved before each call, as without
/// one. Plain data, with functions defined in lane_kernel.cpp only: the kernel's builds for other
/// instruction sets may share no inline function (see the first comment above).
struct LaneKeep {
  LaneKeep() = default;
  LaneKeep(const LaneKeep&) = delete;
  LaneKeep& operator=(const LaneKeep&) = delete;
  ~LaneKeep();
  void* mem = nullptr;  ///< the Blocks (lane_keep_memory)
  std::size_t bytes = 0;
  bool live = false;
  bool dirty = false;         ///< a call stepped the Blocks since the last lane_sync
  LaneTeam* teams = nullptr;  ///< the last call's teams and count, and its build
  int count = 0, isa = -1;
};

/// keep.mem with room for `bytes`, 64-byte aligned: the same memory while it is large
/// enough, else new memory, zeroed.
void* lane_keep_memory(LaneKeep& keep, std::size_t bytes);

/// Writes back into keep.teams what the Blocks of a live `keep` hold (nothing when it is
/// not live). g and p as for the calls that filled it.
void lane_sync(const LaneGraph& g, const LaneParams& p, LaneKeep& keep);

/// Whether a team of this shape fits the lane kernel.
bool lane_kernel_fits(ModelKind kind, int robots, int edges);

/// RK4 steps of length h for `count` teams. One step: x[1 - cur] from x[cur], the edge
/// modes decided at y (mode, last_mode), tracking at y, the control effort's term of y at
/// `clock` (effort, effort_t), kin and trig of yn, and `bad`.
/// Up to `steps` steps run back to back: after each but the last one done, cur flips
/// (the step is committed), and the run stops early after a step in which some team's
/// modes changed or some team went bad, so that the caller sees that step as the last
/// one. Returns the number of steps done (>= 1); the last one is left uncommitted
/// (its end state in x[1 - cur] for the cur after the flips). Step number `steps`, when
/// the run gets there, has length h_last instead (the step the engine clips to an
/// output time or event: the same bits as a call of its own).
/// `isa` picks the build as FastOptions::lane_isa (-1: the best available). With `keep`
/// (see LaneKeep) whole groups of the build's width W of teams run as Blocks, which stay
/// in the keep between calls; without one every team runs one per vector. The bits are
/// the same either way.
int lane_step(const LaneGraph& g, const LaneParams& p, LaneTeam* teams, int count, int cur, double h,
              int steps, double h_last, int isa = -1, LaneKeep* keep = nullptr);

/// Doubles per vector of the build `isa` (0, 1 or 2, as lane_isa_resolve returns).
inline int lane_width(int isa) { return kLaneWidth[isa]; }

/// The build lane_step runs for `isa` (FastOptions::lane_isa) on this processor: 0, 1
/// or 2. Throws InvalidArgument when the processor lacks the instruction set (or
/// RENDEZVOUS_MAX_ISA excludes it, or is not a valid name).
int lane_isa_resolve(int isa);

namespace lane_isa_base {
int lane_step(const LaneGraph& g, const LaneParams& p, LaneTeam* teams, int count, int cur, double h,
              int steps, double h_last, LaneKeep* keep);
void lane_sync(const LaneGraph& g, const LaneParams& p, LaneKeep& keep);
}  // namespace lane_isa_base
namespace lane_isa_v3 {
int lane_step(const LaneGraph& g, const LaneParams& p, LaneTeam* teams, int count, int cur, double h,
              int steps, double h_last, LaneKeep* keep);
void lane_sync(const LaneGraph& g, const LaneParams& p, LaneKeep& keep);
}  // namespace lane_isa_v3
namespace lane_isa_avx512 {
int lane_step(const LaneGraph& g, const LaneParams& p, LaneTeam* teams, int count, int cur, double h,
              int steps, double h_last, LaneKeep* keep);
void lane_sync(const LaneGraph& g, const LaneParams& p, LaneKeep& keep);
}  // namespace lane_isa_avx512

}  // namespace rendezvous::fast
