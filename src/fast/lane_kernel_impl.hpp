// The lane kernel's body (private, included once per instruction set by
// lane_kernel_base.cpp and lane_kernel_avx512.cpp with RDV_LANE_NS naming the
// namespace). See lane_kernel.hpp. Each function mirrors a general kernel of
// fast_kernels.cpp operation for operation; keep them in step.

#include <cstring>

#include "lane_kernel.hpp"
#include "law_terms.hpp"
#include "sincos_poly.hpp"

#pragma GCC diagnostic ignored "-Wpsabi"

namespace rendezvous::fast::RDV_LANE_NS {
namespace {

using V = double __attribute__((vector_size(8 * kLanes)));
using M = std::int64_t __attribute__((vector_size(8 * kLanes)));

#define RDV_INLINE [[gnu::always_inline]] inline

RDV_INLINE V ld(const double* p) {
  V v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
RDV_INLINE M ldm(const std::int64_t* p) {
  M v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
RDV_INLINE void st(double* p, V v) { std::memcpy(p, &v, sizeof v); }
RDV_INLINE V splat(double x) { return V{} + x; }
RDV_INLINE V vsqrt(V x) {
  V r;
  for (int w = 0; w < kLanes; ++w) r[w] = __builtin_sqrt(x[w]);  // -fno-math-errno: one vsqrtpd
  return r;
}
RDV_INLINE V vmax(V a, V b) { return a < b ? b : a; }
RDV_INLINE V vabs(V x) { return x < 0.0 ? -x : x; }
/// Lane w of the result is robot idx[w]'s value.
RDV_INLINE V perm(V x, M idx) { return __builtin_shuffle(x, idx); }
/// Lane w of the result is edge idx[w]'s value in a table of EG vectors.
template <int EG>
RDV_INLINE V pick(const double (*table)[kLanes], M idx) {
  if constexpr (EG == 1) return __builtin_shuffle(ld(table[0]), idx);
  else return __builtin_shuffle(ld(table[0]), ld(table[1]), idx);
}

/// Bearings (22) and rates of every edge of one team: compute_edges().
template <int D, int EG, bool Decide>
RDV_INLINE void edges(const LaneGraph& g, LaneTeam& t, double delta) {
  V q[2 * D];
    for (int c = 0; c < 2 * D; ++c) q[c] = ld(t.kin[c]);
    for (int e = 0; e < EG; ++e) {
    const M I = ldm(g.ei[e]), J = ldm(g.ej[e]);
    V dx[D], rel[D];
    V d2 = splat(0.0);
        for (int c = 0; c < D; ++c) {
      dx[c] = perm(q[c], J) - perm(q[c], I);
      rel[c] = perm(q[D + c], J) - perm(q[D + c], I);
      d2 = mul_add(dx[c], dx[c], d2);
    }
    const V dist = vsqrt(d2);
    V on;
    if constexpr (Decide) {
      on = dist > delta ? splat(1.0) : splat(0.0);  // (22): |q_j - q_i| > delta
      st(t.on[e], on);
    } else {
      on = ld(t.on[e]);
    }
    V ag[D], agd[D];
    law::edge_terms<V, D>(dx, rel, d2, dist, on, ld(g.w[e]), ag, agd);
        for (int c = 0; c < D; ++c) {
      st(t.eg[c][e], ag[c]);
      st(t.eg[D + c][e], agd[c]);
    }
  }
}

/// (5): qd_r and qdd_r of every robot, neighbours in increasing order from 0, as the
/// general kernels' pushes add them (take_sums()).
template <int D, int EG>
RDV_INLINE void sums(const LaneGraph& g, const LaneTeam& t, bool zero_force, V* qr, V* qdr,
                     V& keep) {
    for (int c = 0; c < D; ++c) qr[c] = qdr[c] = splat(0.0);
  V na = splat(0.0);
  for (int k = 0; k < g.K; ++k) {
    const M idx = ldm(g.slot[k]);
    const V sg = ld(g.sgn[k]);
        for (int c = 0; c < D; ++c) {
      qr[c] = mul_add(sg, pick<EG>(t.eg[c], idx), qr[c]);
      qdr[c] = mul_add(sg, pick<EG>(t.eg[D + c], idx), qdr[c]);
    }
    na += pick<EG>(t.on, idx);  // (off the dependency chain: no branch)
  }
  // IsolatedPolicy::kZeroForce: tau = 0 and theta_hat frozen when no bearing is active.
  keep = zero_force ? (na == 0.0 ? splat(0.0) : splat(1.0)) : splat(1.0);
}

/// The RK4 stage update of rk_lanes(): running sum in acc, next stage state in out.
template <int Stage, int N>
RDV_INLINE void rk(LaneTeam& t, int cur, const V* kx, double c, V* out) {
    for (int cc = 0; cc < N; ++cc) {
    V acc = Stage == 0 ? V{} : ld(t.acc[cc]);
    out[cc] = law::rk4_stage<Stage>(ld(t.x[cur][cc]), acc, kx[cc], c);
    if constexpr (Stage < 3) st(t.acc[cc], acc);
    st(Stage == 3 ? t.x[1 - cur][cc] : t.ys[cc], out[cc]);
  }
}

template <int N>
RDV_INLINE void check(const LaneGraph& g, LaneTeam& t, const V* out, double bound) {
  V viol = splat(0.0);
    for (int cc = 0; cc < N; ++cc) viol += vabs(out[cc]) <= bound ? splat(0.0) : splat(1.0);
  viol *= ld(g.valid);
  double any = 0.0;
    for (int w = 0; w < kLanes; ++w) any += viol[w];
  t.bad = any > 0.0;
}

/// Law (4)-(5), (9)-(10) and RK4 stage `Stage` of the unicycle: unicycle_lanes().
template <int EG, int Stage>
RDV_INLINE void unicycle(const LaneGraph& g, const LaneParams& p, LaneTeam& t, int cur, double c) {
  const double(*src)[kLanes] = Stage == 0 ? t.x[cur] : t.ys;
  const V v = ld(src[3]), w = ld(src[4]);
  const V t0 = ld(src[5]), t1 = ld(src[6]);
  const V sn = ld(t.trig[0]), cs = ld(t.trig[1]);
  const V li = ld(t.l);
  V qd0, qd1;
  law::unicycle_qd(sn, cs, v, w, li, qd0, qd1);
  if constexpr (Stage == 0) {
    st(t.peak, vmax(ld(t.peak), qd0 * qd0 + qd1 * qd1));
    st(t.thmax, vmax(ld(t.thmax), t0 * t0 + t1 * t1));
    st(t.peak_v, vmax(ld(t.peak_v), vabs(v)));
    st(t.peak_w, vmax(ld(t.peak_w), vabs(w)));
  }
  V r[2], a[2], kp;
  sums<2, EG>(g, t, p.zero_force, r, a, kp);
  V kx[7];
  law::unicycle_rhs(v, w, t0, t1, sn, cs, li, qd0, qd1, r, a, kp, ld(t.kc), ld(t.gam),
                    ld(t.inv_m), ld(t.inv_I), kx);
  const V dphi = law::rk4_delta<Stage>(Stage == 0 ? V{} : ld(t.acc[2]), kx[2], c);
  V out[7];
  rk<Stage, 7>(t, cur, kx, c, out);
  V sn2, cs2, kin[4];
  law::stage_trig(ld(t.base[0]), ld(t.base[1]), dphi, out[2], sn2, cs2);
  if constexpr (Stage == 3) {
    V bs, bc;
    sincos_poly(out[2], bs, bc);
    st(t.base[0], bs);
    st(t.base[1], bc);
  }
  law::unicycle_kinematics(out, sn2, cs2, li, kin);
  st(t.trig[0], sn2);
  st(t.trig[1], cs2);
    for (int cc = 0; cc < 4; ++cc) st(t.kin[cc], kin[cc]);
  if constexpr (Stage == 3) check<7>(g, t, out, p.bound);
}

/// Law (4)-(5) and RK4 stage `Stage` of a point mass in R^D: point_mass_lanes().
template <int D, int EG, int Stage>
RDV_INLINE void point_mass(const LaneGraph& g, const LaneParams& p, LaneTeam& t, int cur, double c) {
  constexpr int S = 2 * D + 2;
  const double(*src)[kLanes] = Stage == 0 ? t.x[cur] : t.ys;
  V v[D];
    for (int cc = 0; cc < D; ++cc) v[cc] = ld(src[D + cc]);
  const V t0 = ld(src[2 * D]), t1 = ld(src[2 * D + 1]);
  if constexpr (Stage == 0) {
    V sp = splat(0.0);
        for (int cc = 0; cc < D; ++cc) sp += v[cc] * v[cc];
    st(t.peak, vmax(ld(t.peak), sp));
    st(t.thmax, vmax(ld(t.thmax), t0 * t0 + t1 * t1));
  }
  V r[D], a[D], kp;
  sums<D, EG>(g, t, p.zero_force, r, a, kp);
  V kx[S];
  law::point_mass_rhs<V, D>(v, t0, t1, r, a, kp, ld(t.kc), ld(t.gam), ld(t.m), ld(t.I), p.gravity,
                            p.estimate_b, kx);
  V out[S];
  rk<Stage, S>(t, cur, kx, c, out);
    for (int cc = 0; cc < 2 * D; ++cc) st(t.kin[cc], out[cc]);
  if constexpr (Stage == 3) check<S>(g, t, out, p.bound);
}

template <int EG, int Stage, ModelKind Kind>
RDV_INLINE void node(const LaneGraph& g, const LaneParams& p, LaneTeam& t, int cur, double c) {
  if constexpr (Kind == ModelKind::kUnicycle) unicycle<EG, Stage>(g, p, t, cur, c);
  else if constexpr (Kind == ModelKind::kPointMass2) point_mass<2, EG, Stage>(g, p, t, cur, c);
  else point_mass<3, EG, Stage>(g, p, t, cur, c);
}

/// One RK4 stage of `count` teams. G > 0 fixes count at compile time and the model is a
/// template argument, so the stage has no branch and the compiler keeps what one stage
/// stores and the next one loads in registers (G = 1 is a lone run, whose step is one
/// dependency chain from end to end).
template <int EG, int Stage, int G, ModelKind Kind>
RDV_INLINE void stage(const LaneGraph& g, const LaneParams& p, LaneTeam* teams, int count,
                      int cur, double c) {
  if constexpr (G > 0) count = G;
  constexpr int D = Kind == ModelKind::kPointMass3 ? 3 : 2;
  // Edges of every team, then the robots of every team: the teams' dependency chains
  // are independent, so the processor overlaps them.
  for (int k = 0; k < count; ++k) edges<D, EG, Stage == 0>(g, teams[k], p.delta);
  for (int k = 0; k < count; ++k) node<EG, Stage, Kind>(g, p, teams[k], cur, c);
}

/// One RK4 step of the teams of one group, in flight together (their data stays in L1).
template <int EG, int G, ModelKind Kind>
RDV_INLINE void group(const LaneGraph& g, const LaneParams& p, LaneTeam* grp, int cnt, int cur,
                      double h) {
  if constexpr (G > 0) cnt = G;
  stage<EG, 0, G, Kind>(g, p, grp, cnt, cur, 0.5 * h);
  stage<EG, 1, G, Kind>(g, p, grp, cnt, cur, 0.5 * h);
  stage<EG, 2, G, Kind>(g, p, grp, cnt, cur, h);
  stage<EG, 3, G, Kind>(g, p, grp, cnt, cur, h / 6.0);
  for (int k = 0; k < cnt; ++k) {
    LaneTeam& t = grp[k];
    std::uint32_t bits = 0;
    for (int e = 0; e < g.E; ++e) bits |= (t.on[e / kLanes][e % kLanes] != 0.0 ? 1u : 0u) << e;
    t.last_mode = t.mode;
    t.mode = bits;
  }
}

template <int EG, ModelKind Kind>
void step(const LaneGraph& g, const LaneParams& p, LaneTeam* teams, int count, int cur, double h) {
  constexpr int kGroup = 4;  // teams in flight together
  int k0 = 0;
  for (; k0 + kGroup <= count; k0 += kGroup)
    group<EG, kGroup, Kind>(g, p, teams + k0, kGroup, cur, h);
  const int rest = count - k0;
  if (rest == 1) group<EG, 1, Kind>(g, p, teams + k0, 1, cur, h);
  else if (rest > 1) group<EG, 0, Kind>(g, p, teams + k0, rest, cur, h);
}

/// lane_step(): steps back to back until `steps`, a mode change or a bad team.
template <int EG, ModelKind Kind>
int steps_run(const LaneGraph& g, const LaneParams& p, LaneTeam* teams, int count, int cur,
              double h, int steps) {
  for (int done = 1;; ++done) {
    step<EG, Kind>(g, p, teams, count, cur, h);
    bool stop = done >= steps;
    for (int k = 0; k < count && !stop; ++k) stop = teams[k].mode != teams[k].last_mode || teams[k].bad;
    if (stop) return done;
    cur = 1 - cur;
  }
}

template <ModelKind Kind>
int step_kind(const LaneGraph& g, const LaneParams& p, LaneTeam* teams, int count, int cur,
              double h, int steps) {
  if (g.EG == 1) return steps_run<1, Kind>(g, p, teams, count, cur, h, steps);
  return steps_run<2, Kind>(g, p, teams, count, cur, h, steps);
}

}  // namespace

int lane_step(const LaneGraph& g, const LaneParams& p, LaneTeam* teams, int count, int cur,
              double h, int steps) {
  switch (p.kind) {
    case ModelKind::kUnicycle: return step_kind<ModelKind::kUnicycle>(g, p, teams, count, cur, h, steps);
    case ModelKind::kPointMass2: return step_kind<ModelKind::kPointMass2>(g, p, teams, count, cur, h, steps);
    default: return step_kind<ModelKind::kPointMass3>(g, p, teams, count, cur, h, steps);
  }
}

}  // namespace rendezvous::fast::RDV_LANE_NS
