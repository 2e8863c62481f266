#pragma once

// Hot loops of the optimised engine (private header). Every loop runs over a
// contiguous index range of structure-of-arrays data, so GCC vectorises the
// per-robot and per-edge parts.
//
// The sums (5) are pushed, not gathered: an edge adds its terms to both ends' sums
// when it is computed, in edge order. Edges inside a thread's block are ordered by
// (lower end, upper end), so every robot receives its terms in increasing neighbour
// order, starting from 0, exactly as a gather in neighbour order would (and as the
// lane kernel does). An edge between two threads' blocks (a cross edge) is
// computed before the pass and stored; its terms reach the upper end before anything
// else (its lower end is in an earlier block: a smaller neighbour) and the lower end
// after everything else (a larger neighbour).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

#include "rendezvous/fast/fast_problem.hpp"

namespace rendezvous::fast {

/// Allocator of cache-line-aligned arrays (the per-robot records below).
template <class T>
struct LineAllocator {
  using value_type = T;
  static constexpr std::align_val_t kAlign{64};
  LineAllocator() = default;
  template <class U>
  LineAllocator(const LineAllocator<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kAlign)); }
  void deallocate(T* p, std::size_t) { ::operator delete(p, kAlign); }
  template <class U>
  bool operator==(const LineAllocator<U>&) const {
    return true;
  }
};

/// All run data, structure-of-arrays: component c of robot i lives at [c * R + i].
struct Soa {
  int R = 0, E = 0, S = 0, D = 0;
  double delta = 0.0, bound = 1e6, gravity = 0.0, estimate_b = 0.0;
  bool zero_force = false;
  /// The kernels' build to run (isa.hpp): 0 baseline, 1 x86-64-v3, 2 AVX-512F.
  int isa = 0;
  /// Every robot has the same m, I, l, k_c, gamma: the kernels read entry 0..3 of those
  /// arrays only (one stream instead of five).
  bool uniform_params = false;
  std::vector<double> y, yn, ys0, ys1, acc;  // S * R: start of step, end, two stage buffers, RK sum
  /// Array-of-structures where access is random (neighbours): robot i's record
  /// node[i * 4D ...] holds its kinematics kin (q_i, c < D, then qd_i of the current
  /// stage state) and then its sums (5) of the current stage (qd_r, then qdd_r), pushed
  /// by the edges and reset to 0 when the node pass reads them. A planar robot's record
  /// is one cache line: an edge touches one line per end.
  std::vector<double, LineAllocator<double>> node;
  double* kin_at(int i) { return node.data() + static_cast<std::size_t>(i) * 4 * D; }
  const double* kin_at(int i) const { return node.data() + static_cast<std::size_t>(i) * 4 * D; }
  double* sum_at(int i) { return kin_at(i) + 2 * D; }
  std::vector<double> trig;              // 2 * R: sin, cos of the unicycle's stage heading
  std::vector<double> base;              // 2 * R: sin, cos of its heading in y
  std::vector<double> m, I, l, kc, gam;  // R (I holds b for a point mass)
  std::vector<double> inv_m, inv_I;      // R: 1 / m, 1 / I
  std::vector<double> theta;             // P * R: an arm's or underwater vehicle's true theta
  std::vector<double> eb_of;             // R: a mixed team's point mass estimates b (1) or not (0)
  std::vector<double> peak, thmax;       // R: max |qd|^2, max |theta_hat|^2
  std::vector<double> peak_v, peak_w;    // R: max |v|, max |omega| (unicycle)
  /// R: |tau_i|^2 of the law at y, written by every stage 0 that evaluates it (the
  /// continuous law's control effort, FastEngine::Impl::track_effort)
  std::vector<double> tau2;
  std::vector<int> ei, ej;  // E: edge ends, ei < ej
  std::vector<double> w;    // E: a_ij
  /// Cross edges only (ids >= cross0): eg[(e - cross0) * 2D + c] holds a_ij g_ij
  /// (c < D) then a_ij gd_ij of edge e, from its lower to its upper end.
  std::vector<double> eg;
  int cross0 = 0;
  std::vector<int> nact;  // R: active edges at i (kZeroForce only)
  /// E: bit 0 active now, bit 1 active last step, bit 2 merged (delta = 0 with
  /// sensing.coincidence: merge: latched off once shorter than the radius)
  std::vector<std::uint8_t> mode;
  bool merge = false;  // edges latch bit 2 when they decide "off" (delta is then below the radius)
  /// Zero-order hold (controller.timing: sampled): the stages read the law's terms
  /// from `held` ([c * R + i]; unicycle: v', omega' of (10) and theta_hat' (4); point
  /// mass: tau (D) and theta_hat' (2); arm and underwater vehicle: tau (D) and
  /// theta_hat' (num_params)) instead of evaluating it; `tick`: this step's
  /// stage 0 evaluates the law at y and writes them (a controller tick).
  bool sampled = false, tick = false;
  std::vector<double> held;

  /// Every array but eg, which is sized once the cross edges are known.
  void allocate(int r, int e, int s, int d) {
    R = r;
    E = e;
    S = s;
    D = d;
    for (auto* v : {&y, &yn, &ys0, &ys1, &acc}) v->assign(static_cast<std::size_t>(S) * R, 0.0);
    node.assign(static_cast<std::size_t>(4 * D) * R, 0.0);
    trig.assign(static_cast<std::size_t>(2) * R, 0.0);
    base.assign(static_cast<std::size_t>(2) * R, 0.0);
    for (auto* v : {&m, &I, &l, &kc, &gam, &inv_m, &inv_I, &peak, &thmax, &peak_v, &peak_w, &tau2})
      v->assign(R, 0.0);
    ei.assign(E, 0);
    ej.assign(E, 0);
    w.assign(E, 0.0);
    nact.assign(R, 0);
    mode.assign(E, 0);
  }
  std::size_t bytes() const;
};

struct StageCoef {
  double h = 0.0;
  double c_next = 0.0;  // stage 0, 1: h/2; stage 2: h; stage 3: h/6
};
inline StageCoef stage_coef(int s, double h) { return {h, s < 2 ? 0.5 * h : s == 2 ? h : h / 6.0}; }

/// Bearings of edges [e0, e1). With `decide`, the mode is re-evaluated
/// (|q_j - q_i| > delta) and the previous one kept in bit 1. Owned edges (both ends
/// in one block) push their terms to both ends' sums; cross edges store them in eg.
void compute_edges(ModelKind kind, Soa& s, int e0, int e1, bool decide, bool cross);

/// One cross edge's terms for one of its ends: slot = 2 (e - cross0) + (robot is the
/// upper end, whose sign is -1 since g_ji = -g_ij).
struct CrossTerm {
  int robot;
  int slot;
};
/// Adds the stored terms of [first, last) to their robots' sums, in that order.
void add_cross_terms(Soa& s, const CrossTerm* first, const CrossTerm* last);
/// Law (4)-(5), the dynamics and RK4 stage `stage` for robots [a, b) (at most 64), all
/// of kind `kind`; eb: a point mass estimates b (1) or not (0; Soa::estimate_b of a
/// homogeneous team), or -1: each robot's own, Soa::eb_of (a mixed team). Returns true
/// when stage 3 produced a non-finite or out-of-bound state.
bool node_pass(ModelKind kind, Soa& s, int a, int b, int stage, const StageCoef& c, double eb);
bool state_ok(const Soa& s, int S, int i);
/// q, qd of y for robots [a, b) of kind `kind`; peak speeds (|qd|, and |v|, |omega| of a
/// unicycle) and |theta_hat| tracking at y.
void kinematics_all(ModelKind kind, Soa& s, int a, int b);
void track_all(ModelKind kind, Soa& s, int a, int b);
void kinematics_one(ModelKind kind, const Soa& s, int i, double* q);
/// Entries of FastProblem::model_theta of a model: 5 (arm), 10 (underwater), else 0.
int num_model_theta(ModelKind kind);
/// Largest pairwise distance of n points (column c at q[c * n + r]).
double team_spread(const std::vector<double>& q, int n, int d);

}  // namespace rendezvous::fast
