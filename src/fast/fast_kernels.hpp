#pragma once

// Hot loops of the optimised engine (private header). Every loop runs over a
// contiguous index range of structure-of-arrays data, so GCC vectorises the
// per-robot and per-edge parts; the CSR gather of the bearing sums is scalar.

#include <cmath>
#include <cstdint>
#include <vector>

#include "rendezvous/fast/fast_problem.hpp"

namespace rendezvous::fast {

/// All run data, structure-of-arrays: component c of robot i lives at [c * R + i].
struct Soa {
  int R = 0, E = 0, S = 0, D = 0;
  double delta = 0.0, bound = 1e6, gravity = 0.0, estimate_b = 0.0;
  bool zero_force = false;
  std::vector<double> y, yn, ys0, ys1, acc;  // S * R: start of step, end, two stage buffers, RK sum
  /// Array-of-structures where access is random (neighbours): kin[i * 2D + c] holds
  /// q_i (c < D) then qd_i of the current stage state; eg[e * 2D + c] holds
  /// a_ij g_ij (c < D) then a_ij gd_ij of edge e, from its lower to its upper end.
  std::vector<double> kin;
  std::vector<double> trig;                  // 2 * R: sin, cos of the unicycle's stage heading
  std::vector<double> base;                  // 2 * R: sin, cos of its heading in y
  std::vector<double> m, I, l, kc, gam;      // R (I holds b for a point mass)
  std::vector<double> inv_m, inv_I;          // R: 1 / m, 1 / I
  std::vector<double> peak, thmax;           // R: max |qd|^2, max |theta_hat|^2
  std::vector<double> peak_v, peak_w;        // R: max |v|, max |omega| (unicycle)
  std::vector<int> ei, ej;                   // E: edge ends, ei < ej
  std::vector<double> w;                     // E: a_ij
  std::vector<double> eg;
  std::vector<std::uint8_t> mode;            // E: bit 0 active now, bit 1 active last step
  std::vector<int> row, ent;                 // CSR: row R + 1, ent 2E (2 * edge + upper)

  void allocate(int r, int e, int s, int d) {
    R = r; E = e; S = s; D = d;
    for (auto* v : {&y, &yn, &ys0, &ys1, &acc}) v->assign(static_cast<std::size_t>(S) * R, 0.0);
    kin.assign(static_cast<std::size_t>(2 * D) * R, 0.0);
    trig.assign(static_cast<std::size_t>(2) * R, 0.0);
    base.assign(static_cast<std::size_t>(2) * R, 0.0);
    for (auto* v : {&m, &I, &l, &kc, &gam, &inv_m, &inv_I, &peak, &thmax, &peak_v, &peak_w})
      v->assign(R, 0.0);
    ei.assign(E, 0); ej.assign(E, 0); w.assign(E, 0.0);
    eg.assign(static_cast<std::size_t>(2 * D) * E, 0.0);
    mode.assign(E, 0);
    row.assign(R + 1, 0);
    ent.assign(2 * static_cast<std::size_t>(E), 0);
  }
  std::size_t bytes() const;
};

struct StageCoef {
  double h = 0.0;
  double c_next = 0.0;  // stage 0, 1: h/2; stage 2: h; stage 3: h/6
};
inline StageCoef stage_coef(int s, double h) {
  return {h, s < 2 ? 0.5 * h : s == 2 ? h : h / 6.0};
}

/// Bearings of edges [e0, e1). With `decide`, the mode is re-evaluated
/// (|q_j - q_i| > delta) and the previous one kept in bit 1.
void compute_edges(ModelKind kind, Soa& s, int e0, int e1, bool decide);
/// Law (4)-(5), the dynamics and RK4 stage `stage` for robots [a, b) (at most 64).
/// Returns true when stage 3 produced a non-finite or out-of-bound state.
bool node_pass(ModelKind kind, Soa& s, int a, int b, int stage, const StageCoef& c);
bool state_ok(const Soa& s, int S, int i);
/// q, qd of y for every robot; peak speeds (|qd|, and |v|, |omega| of a unicycle) and
/// |theta_hat| tracking at y.
void kinematics_all(ModelKind kind, Soa& s);
void track_all(ModelKind kind, Soa& s);
void kinematics_one(ModelKind kind, const Soa& s, int i, double* q);
/// Largest pairwise distance of n points (column c at q[c * n + r]).
double team_spread(const std::vector<double>& q, int n, int d);

}  // namespace rendezvous::fast
