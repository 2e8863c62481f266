// The lane kernel's body (private, included once per instruction set by
// lane_kernel_base.cpp, lane_kernel_v3.cpp and lane_kernel_avx512.cpp, with RDV_LANE_NS
// naming the namespace and RDV_LANE_ISA the build, 0, 1 or 2). See lane_kernel.hpp.
// Each function mirrors a general kernel of fast_kernels.cpp operation for operation;
// keep them in step.
//
// One source for every width: W = kLaneWidth[RDV_LANE_ISA] doubles per vector, the
// build's register width. A team's robots fill RG vectors (robot r in lane r % W of
// vector r / W) and its edges EG vectors, both compile-time, so each lane does the
// same operations whatever W is; only the permutes of (5) and (22) and the check of
// the end state look across lanes.

#include <algorithm>
#include <cstring>
#include <tuple>
#include <type_traits>
#include <utility>

#include "lane_kernel.hpp"
#include "law_terms.hpp"
#include "sincos_poly.hpp"

#pragma GCC diagnostic ignored "-Wpsabi"

namespace rendezvous::fast::RDV_LANE_NS {
namespace {

constexpr int W = kLaneWidth[RDV_LANE_ISA];  ///< lanes per vector
using V = double __attribute__((vector_size(8 * W)));
using M = std::int64_t __attribute__((vector_size(8 * W)));

// The width is the register width of the build: no vector is split in halves.
#if defined(__AVX512F__)
static_assert(sizeof(V) == 64);
#elif defined(__AVX__)
static_assert(sizeof(V) == 32);
#else
static_assert(sizeof(V) == 16);
#endif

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
  for (int w = 0; w < W; ++w) r[w] = __builtin_sqrt(x[w]);  // -fno-math-errno: one vsqrtpd
  return r;
}
RDV_INLINE V vmax(V a, V b) { return a < b ? b : a; }
RDV_INLINE V vabs(V x) { return x < 0.0 ? -x : x; }
/// Lane w of the result is entry idx[w] of a table of T vectors (T * W entries): the
/// robots' values for an edge's ends, or the edges' terms for a robot's neighbours.
/// With AVX-512 one or two-vector permutes (vpermpd, vpermt2pd) of idx as it is. With
/// AVX2 each vector is permuted (vpermd on the 32-bit halves of the doubles, whose
/// indices Lookup computes once per idx and every pick from it shares) and the results
/// blended by idx / W.
/// When every lane reads the same vector of the table (the engine orders the edges to
/// make that common and says so in LaneGraph::ei_one and the like), one permute of it.
struct Lookup {
  M idx;         ///< entry in the table
  int one = -1;  ///< the vector every lane reads, or -1 when they differ
  /// W = 4: the vpermd indices 2 (idx % 4) and 2 (idx % 4) + 1 of each lane
  [[no_unique_address]] std::conditional_t<W == 4, M, std::tuple<>> in;
};

template <int Width = W>  // (a template, so that `in` is only assigned where it exists)
Lookup lookup(const std::int64_t* idx, int one) {
  Lookup l;
  l.idx = ldm(idx);
  l.one = one;
  if constexpr (Width == 4) {
    const M k = l.idx & 3;
    l.in = (k << 1) | (k << 33) | (M{} + (std::int64_t{1} << 32));
  }
  return l;
}

constexpr int kMaxRG = kLanes / W;         ///< robot vectors at most
constexpr int kMaxEG = kLaneMaxEdges / W;  ///< edge vectors at most

/// What every step of one lane_step call reads: the graph, the parameters and the
/// graph's lookups, prepared once per call for the EG edge vectors and RG robot vectors
/// the team's shape uses (the kernel reads no entry past them).
struct Run {
  const LaneGraph& g;
  const LaneParams& p;
  Lookup ei[kMaxEG], ej[kMaxEG];    ///< edge e's ends, W edges per entry
  Lookup slot[kLanes - 1][kMaxRG];  ///< slot k of robot vector r
  /// For Blocks (block_slots(), not for a call without them): robot r's neighbour slots
  /// that hold an edge (the others add +-0 in a LaneTeam, see LaneGraph::slot), in
  /// order: edge nb[r][k] with sign sg[r][k].
  int deg[kLanes];
  int nb[kLanes][kLanes - 1];
  double sg[kLanes][kLanes - 1];
  Run(const LaneGraph& graph, const LaneParams& params, int eg, int rg) : g(graph), p(params) {
    const bool known = g.width == W;  // `one` is for this width
    for (int e = 0; e < eg; ++e) {
      ei[e] = lookup(g.ei + e * W, known ? g.ei_one[e] : -1);
      ej[e] = lookup(g.ej + e * W, known ? g.ej_one[e] : -1);
    }
    for (int k = 0; k < g.K; ++k)
      for (int r = 0; r < rg; ++r) slot[k][r] = lookup(g.slot[k] + r * W, known ? g.slot_one[k][r] : -1);
  }
  void block_slots() {
    for (int r = 0; r < g.n; ++r) {
      deg[r] = 0;
      for (int k = 0; k < g.K; ++k)
        if (g.sgn[k][r] != 0.0 && g.slot[k][r] < g.E) {
          nb[r][deg[r]] = static_cast<int>(g.slot[k][r]);
          sg[r][deg[r]++] = g.sgn[k][r];
        }
    }
  }
};

/// W teams of one shape in team-major form: team w of the block in lane w of every
/// vector, robot r's quantity in the vector at offset r * W of its row and edge e's at
/// e * W. The fields are LaneTeam's, with rows W times as long, so unicycle(),
/// point_mass() and rk() read and write both with ld(row + rv * W); here each of a
/// team's robots is a vector of its own, and the sums (5) and the bearings (22) index
/// the vectors of a robot's edges and an edge's ends instead of permuting lanes. Every
/// lane does the operations a LaneTeam's lane does, so the bits are the same; what a
/// block saves is the permutes, the padding lanes and the reductions across lanes.
struct alignas(64) Block {
  static constexpr int kRow = kLanes * W, kEdgeRow = kLaneMaxEdges * W;
  double x[2][kLaneStates][kRow];
  double ys[kLaneStates][kRow];
  double acc[kLaneStates][kRow];
  double kin[6][kRow];
  double trig[2][kRow];
  double base[2][kRow];
  double eg[6][kEdgeRow];
  double on[kEdgeRow];
  double m[kRow], I[kRow], l[kRow], kc[kRow], gam[kRow], inv_m[kRow], inv_I[kRow];
  double peak[kRow], thmax[kRow], peak_v[kRow], peak_w[kRow];
  double tau2[kRow];
  double effort[W], effort_t[W], clock[W];
  double off[W];         ///< 1 where every edge of the team is inactive (LaneTeam::edges_off)
  bool all_off = false;  ///< off in every lane
  std::int64_t mode[W], last_mode[W];
  bool bad[W], moved[W];  ///< LaneTeam::bad, step_moved
};

/// The lanes a robot vector's end state is checked on: a LaneTeam's robots (not its
/// padding lanes), every lane of a Block (each a team).
RDV_INLINE V valid(const Run& x, const LaneTeam&, int o) { return ld(x.g.valid + o); }
RDV_INLINE V valid(const Run&, const Block&, int) { return splat(1.0); }

template <int T>
RDV_INLINE V pick(const double* table, const Lookup& l) {
  static_assert(T > 0 && (T & (T - 1)) == 0);
  if constexpr (W == 4) {
    using I32 = int __attribute__((vector_size(32)));
    auto within = [&](V x) {
      return reinterpret_cast<V>(
          __builtin_shuffle(reinterpret_cast<I32>(x), reinterpret_cast<I32>(l.in)));
    };
    if constexpr (T > 1)
      if (l.one >= 0) return within(ld(table + l.one * W));
    V r = within(ld(table));
    for (int p = 1; p < T; ++p) r = l.idx >= W * p ? within(ld(table + p * W)) : r;
    return r;
  } else if constexpr (T == 1) {
    return __builtin_shuffle(ld(table), l.idx);
  } else {
    if (l.one >= 0) return __builtin_shuffle(ld(table + l.one * W), l.idx);  // idx modulo W
    V r = __builtin_shuffle(ld(table), ld(table + W), l.idx);                // idx modulo 2 W
    for (int p = 1; 2 * p < T; ++p)
      r = l.idx >= 2 * W * p
              ? __builtin_shuffle(ld(table + 2 * p * W), ld(table + (2 * p + 1) * W), l.idx)
              : r;
    return r;
  }
}

/// Bearings (22) and rates of every edge of one team: compute_edges(). The first
/// stage decides the modes and, when every edge is inactive (LaneTeam::edges_off),
/// leaves the terms alone: sums() then reads none of them, in any stage of the step.
template <int D, int RG, int EG, bool Decide>
RDV_INLINE void edges(const Run& x, LaneTeam& t) {
  if constexpr (!Decide)
    if (t.edges_off) return;
  V dx[EG][D], rel[EG][D], d2[EG], dist[EG], on[EG];
  V any_on = splat(0.0);
  for (int e = 0; e < EG; ++e) {
    const Lookup &I = x.ei[e], &J = x.ej[e];
    d2[e] = splat(0.0);
    for (int c = 0; c < D; ++c) {
      dx[e][c] = pick<RG>(t.kin[c], J) - pick<RG>(t.kin[c], I);
      rel[e][c] = pick<RG>(t.kin[D + c], J) - pick<RG>(t.kin[D + c], I);
      d2[e] = mul_add(dx[e][c], dx[e][c], d2[e]);
    }
    dist[e] = vsqrt(d2[e]);
    if constexpr (Decide) {
      on[e] = dist[e] > x.p.delta ? splat(1.0) : splat(0.0);  // (22): |q_j - q_i| > delta
      st(t.on + e * W, on[e]);
      any_on += on[e];
    } else {
      on[e] = ld(t.on + e * W);
    }
  }
  if constexpr (Decide) {
    t.edges_off = law::lane_max(any_on) == 0.0;
    if (t.edges_off) return;
  }
  for (int e = 0; e < EG; ++e) {
    V ag[D], agd[D];
    law::edge_terms<V, D>(dx[e], rel[e], d2[e], dist[e], on[e], ld(x.g.w + e * W), ag, agd);
    for (int c = 0; c < D; ++c) {
      st(t.eg[c] + e * W, ag[c]);
      st(t.eg[D + c] + e * W, agd[c]);
    }
  }
}

/// (5): qd_r and qdd_r of the robots of robot vector rv, neighbours in increasing
/// order from 0, as the general kernels' pushes add them (take_sums()).
template <int D, int EG>
RDV_INLINE void sums(const Run& x, const LaneTeam& t, int rv, V* qr, V* qdr, V& keep) {
  const bool zero_force = x.p.zero_force;
  for (int c = 0; c < D; ++c) qr[c] = qdr[c] = splat(0.0);
  V na = splat(0.0);
  // Every edge inactive (LaneTeam::edges_off): each term is +-0 (a_ij g of (22) times
  // on = 0, with finite dx and rel), sgn times it +-0, and +0 plus +-0 is +0 in every
  // rounding to nearest, so the sums stay the +0 they start at, and na stays 0: the
  // loop below would give these bits. (A stage state that is not finite, only possible
  // when the step's end state is not finite either and the team stops as diverged,
  // would give NaN terms there.)
  const int K = t.edges_off ? 0 : x.g.K;
  for (int k = 0; k < K; ++k) {
    const Lookup& idx = x.slot[k][rv];
    const V sg = ld(x.g.sgn[k] + rv * W);
    for (int c = 0; c < D; ++c) {
      qr[c] = mul_add(sg, pick<EG>(t.eg[c], idx), qr[c]);
      qdr[c] = mul_add(sg, pick<EG>(t.eg[D + c], idx), qdr[c]);
    }
    // (off the dependency chain) A slot with sign 0 points at a real edge lane, whose
    // `on` is not this robot's: it counts only through |sg| (the general kernels count
    // the robot's own edges alone, fast_kernels.cpp: nact).
    if (zero_force) na += vabs(sg) * pick<EG>(t.on, idx);
  }
  // IsolatedPolicy::kZeroForce: tau = 0 and theta_hat frozen when no bearing is active.
  keep = zero_force ? (na == 0.0 ? splat(0.0) : splat(1.0)) : splat(1.0);
}

/// (5) for robot r of a Block: its edges' terms in the order of its slots, as sums()
/// adds them for a LaneTeam (the slots that hold no edge add +-0 there, which leaves a
/// finite sum's bits unchanged). A lane whose team has every edge inactive (off) gets
/// the +0 sums a LaneTeam with edges_off gets.
template <int D, int EG>
RDV_INLINE void sums(const Run& x, const Block& t, int r, V* qr, V* qdr, V& keep) {
  const bool zero_force = x.p.zero_force;
  for (int c = 0; c < D; ++c) qr[c] = qdr[c] = splat(0.0);
  V na = splat(0.0);
  if (!t.all_off) {
    for (int k = 0; k < x.deg[r]; ++k) {
      const int o = x.nb[r][k] * W;
      const V sg = splat(x.sg[r][k]);
      for (int c = 0; c < D; ++c) {
        qr[c] = mul_add(sg, ld(t.eg[c] + o), qr[c]);
        qdr[c] = mul_add(sg, ld(t.eg[D + c] + o), qdr[c]);
      }
      if (zero_force) na += ld(t.on + o);
    }
    const auto off = ld(t.off) != 0.0;
    for (int c = 0; c < D; ++c) {
      qr[c] = off ? splat(0.0) : qr[c];
      qdr[c] = off ? splat(0.0) : qdr[c];
    }
  }
  keep = zero_force ? (na == 0.0 ? splat(0.0) : splat(1.0)) : splat(1.0);
}

/// The RK4 stage update of rk_lanes() for the robots in lanes o..o+W-1: running sum
/// in acc, next stage state in out.
template <int Stage, int N, class Team>
RDV_INLINE void rk(Team& t, int o, int cur, const V* kx, double c, V* out) {
  for (int cc = 0; cc < N; ++cc) {
    V acc = Stage == 0 ? V{} : ld(t.acc[cc] + o);
    out[cc] = law::rk4_stage<Stage>(ld(t.x[cur][cc] + o), acc, kx[cc], c);
    if constexpr (Stage < 3) st(t.acc[cc] + o, acc);
    st((Stage == 3 ? t.x[1 - cur][cc] : t.ys[cc]) + o, out[cc]);
  }
}

/// Adds to viol, lane by lane, how many components of the end state `out` of the
/// robots in lanes o..o+W-1 are non-finite or beyond the bound, times `valid` (0 on a
/// LaneTeam's padding lanes, 1 on a Block's).
template <int N>
RDV_INLINE void check(V valid, const V* out, double bound, V& viol) {
  V n = splat(0.0);
  for (int cc = 0; cc < N; ++cc) n += vabs(out[cc]) <= bound ? splat(0.0) : splat(1.0);
  viol += n * valid;
}

/// Law (4)-(5), (9)-(10) and RK4 stage `Stage` of the unicycles of robot vector rv:
/// unicycle_lanes(). Team is LaneTeam (rv: robot vector) or Block (rv: robot); both
/// keep robot vector rv at offset rv * W of their rows.
template <int EG, int Stage, class Team>
RDV_INLINE void unicycle(const Run& x, Team& t, int rv, int cur, double c, V& viol) {
  const LaneParams& p = x.p;
  const int o = rv * W;  // first lane
  const auto* src = Stage == 0 ? t.x[cur] : t.ys;
  const V v = ld(src[3] + o), w = ld(src[4] + o);
  const V t0 = ld(src[5] + o), t1 = ld(src[6] + o);
  const V sn = ld(t.trig[0] + o), cs = ld(t.trig[1] + o);
  const V li = ld(t.l + o);
  V qd0, qd1;
  law::unicycle_qd(sn, cs, v, w, li, qd0, qd1);
  if constexpr (Stage == 0) {
    st(t.peak + o, vmax(ld(t.peak + o), qd0 * qd0 + qd1 * qd1));
    st(t.thmax + o, vmax(ld(t.thmax + o), t0 * t0 + t1 * t1));
    st(t.peak_v + o, vmax(ld(t.peak_v + o), vabs(v)));
    st(t.peak_w + o, vmax(ld(t.peak_w + o), vabs(w)));
  }
  V r[2], a[2], kp;
  sums<2, EG>(x, t, rv, r, a, kp);
  V kx[7], tau2;
  law::unicycle_rhs(v, w, t0, t1, sn, cs, li, qd0, qd1, r, a, kp, ld(t.kc + o), ld(t.gam + o),
                    ld(t.inv_m + o), ld(t.inv_I + o), kx, tau2);
  if constexpr (Stage == 0) st(t.tau2 + o, tau2);
  const V dphi = law::rk4_delta<Stage>(Stage == 0 ? V{} : ld(t.acc[2] + o), kx[2], c);
  V out[7];
  rk<Stage, 7>(t, o, cur, kx, c, out);
  V sn2, cs2, kin[4];
  law::stage_trig(ld(t.base[0] + o), ld(t.base[1] + o), dphi, out[2], sn2, cs2);
  if constexpr (Stage == 3) {
    V bs, bc;
    sincos_poly(out[2], bs, bc);
    st(t.base[0] + o, bs);
    st(t.base[1] + o, bc);
  }
  law::unicycle_kinematics(out, sn2, cs2, li, kin);
  st(t.trig[0] + o, sn2);
  st(t.trig[1] + o, cs2);
  for (int cc = 0; cc < 4; ++cc) st(t.kin[cc] + o, kin[cc]);
  if constexpr (Stage == 3) check<7>(valid(x, t, o), out, p.bound, viol);
}

/// Law (4)-(5) and RK4 stage `Stage` of the point masses in R^D of robot vector rv:
/// point_mass_lanes(). Team as for unicycle().
template <int D, int EG, int Stage, class Team>
RDV_INLINE void point_mass(const Run& x, Team& t, int rv, int cur, double c, V& viol) {
  const LaneParams& p = x.p;
  const int o = rv * W;  // first lane
  constexpr int S = 2 * D + 2;
  const auto* src = Stage == 0 ? t.x[cur] : t.ys;
  V v[D];
  for (int cc = 0; cc < D; ++cc) v[cc] = ld(src[D + cc] + o);
  const V t0 = ld(src[2 * D] + o), t1 = ld(src[2 * D + 1] + o);
  if constexpr (Stage == 0) {
    V sp = splat(0.0);
    for (int cc = 0; cc < D; ++cc) sp += v[cc] * v[cc];
    st(t.peak + o, vmax(ld(t.peak + o), sp));
    st(t.thmax + o, vmax(ld(t.thmax + o), t0 * t0 + t1 * t1));
  }
  V r[D], a[D], kp;
  sums<D, EG>(x, t, rv, r, a, kp);
  V kx[S], tau2;
  law::point_mass_rhs<V, D>(v, t0, t1, r, a, kp, ld(t.kc + o), ld(t.gam + o), ld(t.m + o), ld(t.I + o),
                            p.gravity, p.estimate_b, kx, tau2);
  if constexpr (Stage == 0) st(t.tau2 + o, tau2);
  V out[S];
  rk<Stage, S>(t, o, cur, kx, c, out);
  for (int cc = 0; cc < 2 * D; ++cc) st(t.kin[cc] + o, out[cc]);
  if constexpr (Stage == 3) check<S>(valid(x, t, o), out, p.bound, viol);
}

/// Whether components [watch_first, watch_first + watch_dim) of the step's end state
/// x[1 - cur] differ in their bits from those of its start x[cur], in any lane of the
/// RG robot vectors (the lanes past them are never written, so they do not differ).
/// Bits, not values: a change of +0 to -0 counts, as the log's memcmp it replaced did.
/// (The engine's lane_centres_same compares values after a burst's last step, events
/// included; this build of the kernel may share no inline function with the engine.)
template <int RG>
RDV_INLINE bool centres_moved(const LaneParams& p, const LaneTeam& t, int cur) {
  M diff = M{};
  for (int c = p.watch_first; c < p.watch_first + p.watch_dim; ++c)
    for (int r = 0; r < RG; ++r) {
      M a, b;
      std::memcpy(&a, t.x[1 - cur][c] + r * W, sizeof a);
      std::memcpy(&b, t.x[cur][c] + r * W, sizeof b);
      diff |= a ^ b;
    }
  return law::lane_max(diff != 0 ? splat(1.0) : splat(0.0)) > 0.0;
}

/// The robots of one team, RG vectors of W; after the last stage, `bad`, and for a
/// watched team `moved` (centres_moved).
template <int RG, int EG, int Stage, ModelKind Kind>
RDV_INLINE void nodes(const Run& x, LaneTeam& t, int cur, double c) {
  V viol = splat(0.0);
  for (int r = 0; r < RG; ++r) {
    if constexpr (Kind == ModelKind::kUnicycle) unicycle<EG, Stage>(x, t, r, cur, c, viol);
    else if constexpr (Kind == ModelKind::kPointMass2) point_mass<2, EG, Stage>(x, t, r, cur, c, viol);
    else point_mass<3, EG, Stage>(x, t, r, cur, c, viol);
  }
  if constexpr (Stage == 3) {
    double any = 0.0;
    for (int w = 0; w < W; ++w) any += viol[w];
    t.bad = any > 0.0;
    if (t.watch) t.step_moved = centres_moved<RG>(x.p, t, cur);
  }
}

/// edges() for a Block: edge e's ends are robot vectors g.ei[e] and g.ej[e]. The first
/// stage decides the modes and each lane's `off`; when every lane is off (all_off), the
/// terms are left alone, as a LaneTeam's.
template <int D, bool Decide>
RDV_INLINE void block_edges(const Run& x, Block& t) {
  if constexpr (!Decide)
    if (t.all_off) return;
  const int E = x.g.E;
  auto ends = [&](int e, V* dx, V* rel, V& d2) {
    const int i = static_cast<int>(x.g.ei[e]) * W, j = static_cast<int>(x.g.ej[e]) * W;
    d2 = splat(0.0);
    for (int c = 0; c < D; ++c) {
      dx[c] = ld(t.kin[c] + j) - ld(t.kin[c] + i);
      rel[c] = ld(t.kin[D + c] + j) - ld(t.kin[D + c] + i);
      d2 = mul_add(dx[c], dx[c], d2);
    }
  };
  V dist[kLaneMaxEdges];
  if constexpr (Decide) {  // the modes first: when every lane is off, no term is needed
    V any_on = splat(0.0);
    for (int e = 0; e < E; ++e) {
      V dx[D], rel[D], d2;
      ends(e, dx, rel, d2);
      dist[e] = vsqrt(d2);
      const V on = dist[e] > x.p.delta ? splat(1.0) : splat(0.0);  // (22): |q_j - q_i| > delta
      st(t.on + e * W, on);
      any_on += on;
    }
    st(t.off, any_on == 0.0 ? splat(1.0) : splat(0.0));
    t.all_off = law::lane_max(any_on) == 0.0;
    if (t.all_off) return;
  }
  for (int e = 0; e < E; ++e) {
    V dx[D], rel[D], d2;
    ends(e, dx, rel, d2);
    if constexpr (!Decide) dist[e] = vsqrt(d2);
    V ag[D], agd[D];
    law::edge_terms<V, D>(dx, rel, d2, dist[e], ld(t.on + e * W), splat(x.g.w[e]), ag, agd);
    for (int c = 0; c < D; ++c) {
      st(t.eg[c] + e * W, ag[c]);
      st(t.eg[D + c] + e * W, agd[c]);
    }
  }
}

/// One RK4 step of a Block: what group() does for the W teams of its lanes, and after
/// the last stage each lane's bad, mode and control effort, and (watched) moved.
template <ModelKind Kind>
RDV_INLINE void block_step(const Run& x, Block& t, int cur, double h) {
  constexpr int D = Kind == ModelKind::kPointMass3 ? 3 : 2;
  const int n = x.g.n;
  V viol = splat(0.0);
  auto one_stage = [&]<int Stage>(double c) {
    block_edges<D, Stage == 0>(x, t);
    for (int r = 0; r < n; ++r) {
      if constexpr (Kind == ModelKind::kUnicycle) unicycle<0, Stage>(x, t, r, cur, c, viol);
      else point_mass<D, 0, Stage>(x, t, r, cur, c, viol);
    }
  };
  one_stage.template operator()<0>(0.5 * h);
  one_stage.template operator()<1>(0.5 * h);
  one_stage.template operator()<2>(h);
  one_stage.template operator()<3>(h / 6.0);
  // bad (nodes()), the modes (group()) and the control effort (track_effort()) lane by lane.
  M bits = M{};
  for (int e = 0; e < x.g.E; ++e) bits |= (ld(t.on + e * W) != 0.0) & (M{} + (std::int64_t{1} << e));
  std::memcpy(t.last_mode, t.mode, sizeof t.mode);
  std::memcpy(t.mode, &bits, sizeof bits);
  for (int w = 0; w < W; ++w) t.bad[w] = viol[w] > 0.0;
  V tau2 = splat(0.0);
  for (int r = 0; r < n; ++r) tau2 += ld(t.tau2 + x.g.order[r] * W);
  const V clock = ld(t.clock);
  st(t.effort, ld(t.effort) + (clock - ld(t.effort_t)) * tau2);
  st(t.effort_t, clock);
  st(t.clock, clock + h);
  if (x.p.watch_dim > 0) {  // centres_moved(), lane by lane
    M diff = M{};
    for (int c = x.p.watch_first; c < x.p.watch_first + x.p.watch_dim; ++c)
      for (int r = 0; r < n; ++r) {
        M a, b;
        std::memcpy(&a, t.x[1 - cur][c] + r * W, sizeof a);
        std::memcpy(&b, t.x[cur][c] + r * W, sizeof b);
        diff |= a ^ b;
      }
    for (int w = 0; w < W; ++w) t.moved[w] = diff[w] != 0;
  }
}

/// Transposes the W x W matrix whose rows are v[0..W-1] (v[i][j] -> v[j][i]): log2(W)
/// rounds, each exchanging the off-diagonal d x d blocks of 2d x 2d tiles.
RDV_INLINE void transpose(V* v) {
  auto mask = [](int d, bool upper) {
    M m;
    for (int j = 0; j < W; ++j) m[j] = upper ? ((j & d) ? W + j : j + d) : ((j & d) ? W + j - d : j);
    return m;
  };
  for (int d = W / 2; d >= 1; d /= 2)
    for (int i = 0; i < W; ++i)
      if ((i & d) == 0) {
        const V a = v[i], b = v[i + d];
        v[i] = __builtin_shuffle(a, b, mask(d, false));
        v[i + d] = __builtin_shuffle(a, b, mask(d, true));
      }
}

/// `rows` rows of the W LaneTeams teams[0..W-1] into a Block (Out: back), `len` lanes
/// each (a multiple of W): lane q of row c of team w is lrow(teams[w], c)[q], and the
/// Block holds it at brow(c)[q * W + w], so each W x W tile of (team, lane) is a transpose.
template <bool Out, class LaneRow, class BlockRow>
RDV_INLINE void move_rows(LaneTeam* teams, int rows, int len, LaneRow lrow, BlockRow brow) {
  for (int c = 0; c < rows; ++c)
    for (int q = 0; q < len; q += W) {
      V v[W];
      double* block = brow(c) + q * W;
      for (int w = 0; w < W; ++w) v[w] = Out ? ld(block + w * W) : ld(lrow(teams[w], c) + q);
      transpose(v);
      for (int w = 0; w < W; ++w) st(Out ? lrow(teams[w], c) + q : block + w * W, v[w]);
    }
}

/// The W teams teams[0..W-1] into the lanes of a Block, or (Out) back: the fields the
/// kernel reads, or those it writes. Whole rows move, the LaneTeams' padding lanes too
/// (which no step changes).
template <bool Out, ModelKind Kind>
void block_copy(const LaneGraph& g, Block& b, LaneTeam* teams) {
  constexpr int D = Kind == ModelKind::kPointMass3 ? 3 : 2;
  constexpr bool unicycle = Kind == ModelKind::kUnicycle;
  auto rows = [&](int count, auto lmem, auto bmem) {
    move_rows<Out>(
        teams, count, kLanes, [&](LaneTeam& t, int c) { return (t.*lmem)[c]; },
        [&](int c) { return (b.*bmem)[c]; });
  };
  auto row = [&](auto lmem, auto bmem) {
    move_rows<Out>(
        teams, 1, kLanes, [&](LaneTeam& t, int) { return t.*lmem; }, [&](int) { return b.*bmem; });
  };
  // x: both halves (the committed state and the last step's end; in, so that the
  // Block's padding lanes are the LaneTeams' when they go back).
  constexpr int S = unicycle ? 7 : 2 * D + 2;
  for (int s = 0; s < 2; ++s)
    move_rows<Out>(
        teams, S, kLanes, [&](LaneTeam& t, int c) { return t.x[s][c]; },
        [&](int c) { return b.x[s][c]; });
  rows(2 * D, &LaneTeam::kin, &Block::kin);
  rows(unicycle ? 2 : 0, &LaneTeam::trig, &Block::trig);
  rows(unicycle ? 2 : 0, &LaneTeam::base, &Block::base);
  row(&LaneTeam::peak, &Block::peak);
  row(&LaneTeam::thmax, &Block::thmax);
  row(&LaneTeam::peak_v, &Block::peak_v);
  row(&LaneTeam::peak_w, &Block::peak_w);
  row(&LaneTeam::tau2, &Block::tau2);
  for (int w = 0; w < W; ++w) {
    LaneTeam& t = teams[w];
    if constexpr (Out) {
      t.effort = b.effort[w];
      t.effort_t = b.effort_t[w];
      t.clock = b.clock[w];
      t.mode = static_cast<std::uint32_t>(b.mode[w]);
      t.last_mode = static_cast<std::uint32_t>(b.last_mode[w]);
      t.edges_off = b.off[w] != 0.0;
      t.bad = b.bad[w];
      t.step_moved = b.moved[w];
    } else {
      b.effort[w] = t.effort;
      b.effort_t[w] = t.effort_t;
      b.clock[w] = t.clock;
      b.mode[w] = t.mode;
    }
  }
  if constexpr (Out) {
    // The edges' vectors up to a multiple of W: those past g.E are 0, as a LaneTeam's
    // padding edges are after a step.
    move_rows<Out>(
        teams, 1, (g.E + W - 1) / W * W, [&](LaneTeam& t, int) { return t.on; },
        [&](int) { return b.on; });
  } else {
    for (int e = g.E; e < (g.E + W - 1) / W * W; ++e) st(b.on + e * W, splat(0.0));
    row(&LaneTeam::m, &Block::m);
    row(&LaneTeam::I, &Block::I);
    row(&LaneTeam::l, &Block::l);
    row(&LaneTeam::kc, &Block::kc);
    row(&LaneTeam::gam, &Block::gam);
    row(&LaneTeam::inv_m, &Block::inv_m);
    row(&LaneTeam::inv_I, &Block::inv_I);
  }
}

/// One RK4 stage of `count` teams. G > 0 fixes count at compile time and the model is a
/// template argument, so the stage has no branch and the compiler keeps what one stage
/// stores and the next one loads in registers (G = 1 is a lone run, whose step is one
/// dependency chain from end to end).
template <int RG, int EG, int Stage, int G, ModelKind Kind>
RDV_INLINE void stage(const Run& x, LaneTeam* teams, int count, int cur, double c) {
  if constexpr (G > 0) count = G;
  constexpr int D = Kind == ModelKind::kPointMass3 ? 3 : 2;
  // Edges of every team, then the robots of every team: the teams' dependency chains
  // are independent, so the processor overlaps them.
  for (int k = 0; k < count; ++k) edges<D, RG, EG, Stage == 0>(x, teams[k]);
  for (int k = 0; k < count; ++k) nodes<RG, EG, Stage, Kind>(x, teams[k], cur, c);
}

/// The control effort's term of the step's start y at t.clock: the law at y is the one
/// the reference evaluates at the end of the step before (Run::track), sum_i |tau_i|^2
/// in the setup's order times the time since the last term; then the next step's time.
/// FastEngine::Impl::track_effort does the same operations for the general kernels.
RDV_INLINE void track_effort(const LaneGraph& g, LaneTeam& t, double h) {
  double tau2 = 0.0;
  for (int r = 0; r < g.n; ++r) tau2 += t.tau2[g.order[r]];
  t.effort += (t.clock - t.effort_t) * tau2;
  t.effort_t = t.clock;
  t.clock += h;
}

/// One RK4 step of the teams of one group, in flight together (their data stays in L1).
template <int RG, int EG, int G, ModelKind Kind>
RDV_INLINE void group(const Run& x, LaneTeam* grp, int cnt, int cur, double h) {
  if constexpr (G > 0) cnt = G;
  stage<RG, EG, 0, G, Kind>(x, grp, cnt, cur, 0.5 * h);
  stage<RG, EG, 1, G, Kind>(x, grp, cnt, cur, 0.5 * h);
  stage<RG, EG, 2, G, Kind>(x, grp, cnt, cur, h);
  stage<RG, EG, 3, G, Kind>(x, grp, cnt, cur, h / 6.0);
  for (int k = 0; k < cnt; ++k) {
    LaneTeam& t = grp[k];
    std::uint32_t bits = 0;
    for (int e = 0; e < x.g.E; ++e) bits |= (t.on[e] != 0.0 ? 1u : 0u) << e;
    t.last_mode = t.mode;
    t.mode = bits;
    track_effort(x.g, t, h);
  }
}

/// Teams in flight together: 4 in the x86-64-v3 and AVX-512 builds. The baseline build
/// (2 doubles per vector, run only by processors without AVX2) steps one team at a time:
/// its 3 x 4 team shapes are the most of any build, and grouping them made it the
/// slowest object of the project to compile, 9 minutes under the sanitizers. Each team's
/// operations are the same either way (bit-identical, LaneKernel tests).
constexpr int kGroup = RDV_LANE_ISA == 0 ? 1 : 4;

template <int RG, int EG, ModelKind Kind>
void step(const Run& x, LaneTeam* teams, int count, int cur, double h) {
  int k0 = 0;
  for (; k0 + kGroup <= count; k0 += kGroup) group<RG, EG, kGroup, Kind>(x, teams + k0, kGroup, cur, h);
  if constexpr (kGroup > 1) {
    const int rest = count - k0;
    if (rest == 1) group<RG, EG, 1, Kind>(x, teams + k0, 1, cur, h);
    else if (rest > 1) group<RG, EG, 0, Kind>(x, teams + k0, rest, cur, h);
  }
}

/// A watched team's log after inner step s of a burst (LaneParams::watch_dim): when
/// the step changed the bits of its centres (watch_first, watch_dim) in some lane
/// (LaneTeam::step_moved, which the kernel's last stage found: centres_moved), bit s of
/// `moved` is set and x[to]'s centres are logged, all kLanes lanes. A difference that
/// is not one of value (+0 and -0, or a padding lane) only costs the report a full pass
/// that finds what the unchanged centres give (a team with a non-finite state is `bad`,
/// which ends the burst anyway).
inline void log_centres(const LaneParams& p, LaneTeam& t, int to, int s) {
  if (!t.watch || !t.step_moved) return;
  const int first = p.watch_first, last = first + p.watch_dim;
  t.moved |= std::uint64_t{1} << s;
  double* log = t.log + static_cast<std::size_t>(s) * p.watch_dim * kLanes;
  for (int c = first; c < last; ++c, log += kLanes) std::memcpy(log, t.x[to][c], sizeof t.x[to][c]);
}

/// A Block's team in lane w after inner step s: log_centres() from the Block's rows.
inline void log_block_centres(const LaneParams& p, const LaneGraph& g, const Block& b, int w,
                              LaneTeam& t, int to, int s) {
  if (!t.watch || !b.moved[w]) return;
  t.moved |= std::uint64_t{1} << s;
  double* log = t.log + static_cast<std::size_t>(s) * p.watch_dim * kLanes;
  for (int c = p.watch_first; c < p.watch_first + p.watch_dim; ++c, log += kLanes)
    for (int r = 0; r < g.n; ++r) log[r] = b.x[to][c][r * W + w];
}

/// `count` Blocks in the caller's LaneKeep.
inline Block* blocks(LaneKeep& keep, int count) {
  return static_cast<Block*>(lane_keep_memory(keep, static_cast<std::size_t>(count) * sizeof(Block)));
}

/// What every call of a live LaneKeep writes back (see LaneKeep): the Block's lanes
/// into teams[0..W-1].
inline void block_call_out(const LaneParams& p, Block& b, LaneTeam* teams) {
  for (int w = 0; w < W; ++w) {
    LaneTeam& t = teams[w];
    t.mode = static_cast<std::uint32_t>(b.mode[w]);
    t.last_mode = static_cast<std::uint32_t>(b.last_mode[w]);
    t.bad = b.bad[w];
    t.step_moved = b.moved[w];
  }
  for (int s = 0; s < 2; ++s)
    move_rows<true>(
        teams, p.watch_dim, kLanes, [&](LaneTeam& t, int c) { return t.x[s][p.watch_first + c]; },
        [&](int c) { return b.x[s][p.watch_first + c]; });
}

/// Every Block of a live keep back into its teams.
template <ModelKind Kind>
void keep_out(const LaneGraph& g, LaneKeep& keep) {
  Block* blk = static_cast<Block*>(keep.mem);
  for (int b = 0; b < keep.count / W; ++b) block_copy<true, Kind>(g, blk[b], keep.teams + b * W);
}

/// The loop of lane_step() for LaneTeams alone (fewer than W teams, or no LaneKeep): steps
/// back to back until `steps` (the last of length h_last), a mode change or a bad team;
/// with LaneParams::watch_dim, each step before the last logs the watched teams' centres.
template <int RG, int EG, ModelKind Kind>
int teams_run(const Run& x, LaneTeam* teams, int count, int cur, double h, int steps, double h_last) {
  for (int done = 1;; ++done) {
    step<RG, EG, Kind>(x, teams, count, cur, done == steps ? h_last : h);
    bool stop = done >= steps;
    for (int k = 0; k < count && !stop; ++k) stop = teams[k].mode != teams[k].last_mode || teams[k].bad;
    if (stop) return done;
    if (x.p.watch_dim > 0)
      for (int k = 0; k < count; ++k) log_centres(x.p, teams[k], 1 - cur, done - 1);
    cur = 1 - cur;
  }
}

/// One step of nb Blocks: a template of the model alone, not inlined, so that each build
/// holds one copy per model whatever shapes the rest's LaneTeams take (the baseline
/// build's 3 x 4 x 4 of them already make it the slowest object to compile).
template <ModelKind Kind>
[[gnu::noinline]] void blocks_step(const Run& x, Block* blk, int nb, int cur, double h) {
  for (int b = 0; b < nb; ++b) block_step<Kind>(x, blk[b], cur, h);
}

/// The same loop with the first nb * W teams as the keep's Blocks (live after the
/// call) and the rest as LaneTeams. A function of its own, so that teams_run() compiles
/// as it would alone.
template <int RG, int EG, ModelKind Kind>
[[gnu::noinline]] int blocks_run(const Run& x, LaneTeam* teams, int count, int cur, double h, int steps,
                                 double h_last, LaneKeep& keep) {
  const LaneGraph& g = x.g;
  const int nb = count / W, rest = nb * W;  // Blocks, and the first team after them
  Block* blk = blocks(keep, nb);
  keep.dirty = true;  // (lane_sync: the LaneTeams are behind the Blocks)
  if (keep.live) {    // the same teams as the last call's
    for (int b = 0; b < nb; ++b)
      for (int w = 0; w < W; ++w) blk[b].clock[w] = teams[b * W + w].clock;
  } else {
    for (int b = 0; b < nb; ++b) block_copy<false, Kind>(g, blk[b], teams + b * W);
    keep.live = true;
    keep.teams = teams;
    keep.count = count;
  }
  for (int done = 1;; ++done) {
    const double hs = done == steps ? h_last : h;
    blocks_step<Kind>(x, blk, nb, cur, hs);
    step<RG, EG, Kind>(x, teams + rest, count - rest, cur, hs);
    bool stop = done >= steps;
    for (int b = 0; b < nb && !stop; ++b)
      for (int w = 0; w < W; ++w) stop = stop || blk[b].mode[w] != blk[b].last_mode[w] || blk[b].bad[w];
    for (int k = rest; k < count && !stop; ++k)
      stop = teams[k].mode != teams[k].last_mode || teams[k].bad;
    if (stop) {
      for (int b = 0; b < nb; ++b) block_call_out(x.p, blk[b], teams + b * W);
      return done;
    }
    if (x.p.watch_dim > 0) {
      for (int b = 0; b < nb; ++b)
        for (int w = 0; w < W; ++w)
          log_block_centres(x.p, g, blk[b], w, teams[b * W + w], 1 - cur, done - 1);
      for (int k = rest; k < count; ++k) log_centres(x.p, teams[k], 1 - cur, done - 1);
    }
    cur = 1 - cur;
  }
}

/// lane_step(): teams_run(), or with a keep and at least W teams blocks_run(). A keep
/// that holds other teams (or another count) gives them back first.
template <int RG, int EG, ModelKind Kind>
int steps_run(const LaneGraph& g, const LaneParams& p, LaneTeam* teams, int count, int cur, double h,
              int steps, double h_last, LaneKeep* keep) {
  Run x(g, p, EG, RG);
  if (p.watch_dim > 0 && steps > kLaneLogSteps) {  // one bit of `moved` per inner step
    steps = kLaneLogSteps;
    h_last = h;  // (the step cut off was the one of length h_last)
  }
  if (keep != nullptr && keep->live && (keep->teams != teams || keep->count != count)) {
    if (keep->dirty) keep_out<Kind>(g, *keep);
    keep->live = keep->dirty = false;
  }
  if (keep == nullptr || count < W)
    return teams_run<RG, EG, Kind>(x, teams, count, cur, h, steps, h_last);
  x.block_slots();
  return blocks_run<RG, EG, Kind>(x, teams, count, cur, h, steps, h_last, *keep);
}

/// The smallest power of two EG of edge vectors that holds the team's edges (lanes
/// past g.E are zero edges, see LaneGraph), up to kLaneMaxEdges / W.
template <int RG, int EG, ModelKind Kind>
int by_edges(const LaneGraph& g, const LaneParams& p, LaneTeam* teams, int count, int cur, double h,
             int steps, double h_last, LaneKeep* keep) {
  if constexpr (EG * W < kLaneMaxEdges)
    if (g.E > EG * W) return by_edges<RG, 2 * EG, Kind>(g, p, teams, count, cur, h, steps, h_last, keep);
  return steps_run<RG, EG, Kind>(g, p, teams, count, cur, h, steps, h_last, keep);
}

/// Likewise RG robot vectors, up to kLanes / W (lanes past g.n are robots at rest).
template <int RG, ModelKind Kind>
int by_robots(const LaneGraph& g, const LaneParams& p, LaneTeam* teams, int count, int cur, double h,
              int steps, double h_last, LaneKeep* keep) {
  if constexpr (RG * W < kLanes)
    if (g.n > RG * W) return by_robots<2 * RG, Kind>(g, p, teams, count, cur, h, steps, h_last, keep);
  return by_edges<RG, 1, Kind>(g, p, teams, count, cur, h, steps, h_last, keep);
}

}  // namespace

int lane_step(const LaneGraph& g, const LaneParams& p, LaneTeam* teams, int count, int cur, double h,
              int steps, double h_last, LaneKeep* keep) {
  switch (p.kind) {
    case ModelKind::kUnicycle:
      return by_robots<1, ModelKind::kUnicycle>(g, p, teams, count, cur, h, steps, h_last, keep);
    case ModelKind::kPointMass2:
      return by_robots<1, ModelKind::kPointMass2>(g, p, teams, count, cur, h, steps, h_last, keep);
    default:
      return by_robots<1, ModelKind::kPointMass3>(g, p, teams, count, cur, h, steps, h_last, keep);
  }
}

void lane_sync(const LaneGraph& g, const LaneParams& p, LaneKeep& keep) {
  switch (p.kind) {
    case ModelKind::kUnicycle: return keep_out<ModelKind::kUnicycle>(g, keep);
    case ModelKind::kPointMass2: return keep_out<ModelKind::kPointMass2>(g, keep);
    default: return keep_out<ModelKind::kPointMass3>(g, keep);
  }
}

}  // namespace rendezvous::fast::RDV_LANE_NS
