// The general kernels' bodies (private, included once per instruction set by
// fast_kernels_base.cpp, fast_kernels_v3.cpp and fast_kernels_avx512.cpp with
// RDV_KERNEL_NS naming the namespace and RDV_NODE_WIDTH the widest vector of the node
// pass, 4 or 8 doubles; fast_kernels.cpp picks one at run time). Everything here has
// internal linkage, for the reason given in lane_kernel.hpp.

#include <algorithm>
#include <cmath>
#include <limits>

#include "fast_kernels.hpp"
#include "law_terms.hpp"
#include "rendezvous/model/two_link_arm_terms.hpp"
#include "rendezvous/model/underwater_vehicle_terms.hpp"
#include "sincos_poly.hpp"

namespace rendezvous::fast::RDV_KERNEL_NS {
namespace {

constexpr int kChunk = 64;

// The V4 helpers are always inlined: no vector crosses a call boundary.
#pragma GCC diagnostic ignored "-Wpsabi"

// Explicit SIMD with GCC vector extensions: 4 doubles per lane group. Lowered to two
// SSE2 operations on baseline x86-64, to one AVX2 operation in the x86-64-v3 build
// (fast_kernels_v3.cpp). The only FMAs are the explicit mul_add calls (src/fast is
// compiled with -ffp-contract=off), so every lane does exactly the IEEE operations
// of the scalar code (W = 1) and results do not depend on which robots share a
// vector (hence on the thread partition) or on the instruction set.
using V4 = double __attribute__((vector_size(32)));
using M4 = long long __attribute__((vector_size(32)));
constexpr int kW = 4;
// The node pass also runs 8 robots per vector in the AVX-512 build
// (fast_kernels_avx512.cpp): the same operations lane by lane, so the same bits.
using V8 = double __attribute__((vector_size(64)));
#if !defined(RDV_NODE_WIDTH)
#define RDV_NODE_WIDTH 4
#endif
constexpr int kNodeW = RDV_NODE_WIDTH;
static_assert(kNodeW == 4 || kNodeW == 8);

#define RDV_INLINE [[gnu::always_inline]] inline

template <class V>
RDV_INLINE V load(const double* p);
template <>
RDV_INLINE double load<double>(const double* p) {
  return *p;
}
template <>
RDV_INLINE V4 load<V4>(const double* p) {
  V4 v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
template <>
RDV_INLINE V8 load<V8>(const double* p) {
  V8 v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
RDV_INLINE void store(double* p, double v) { *p = v; }
RDV_INLINE void store(double* p, V4 v) { __builtin_memcpy(p, &v, sizeof v); }
RDV_INLINE void store(double* p, V8 v) { __builtin_memcpy(p, &v, sizeof v); }
RDV_INLINE double vsqrt(double x) { return std::sqrt(x); }
using V2 = double __attribute__((vector_size(16)));
RDV_INLINE V4 vsqrt(V4 x) {
  // two SSE2 sqrtpd (no errno, so no branch); IEEE sqrt, the same bits as std::sqrt
  const V2 lo = __builtin_ia32_sqrtpd(__builtin_shufflevector(x, x, 0, 1));
  const V2 hi = __builtin_ia32_sqrtpd(__builtin_shufflevector(x, x, 2, 3));
  return __builtin_shufflevector(lo, hi, 0, 1, 2, 3);
}
RDV_INLINE double vabs(double x) { return std::abs(x); }
RDV_INLINE V4 vabs(V4 x) {
  const M4 sign = {~(1LL << 63), ~(1LL << 63), ~(1LL << 63), ~(1LL << 63)};
  return reinterpret_cast<V4>(reinterpret_cast<M4>(x) & sign);
}
RDV_INLINE V8 vabs(V8 x) {
  using M8 = long long __attribute__((vector_size(64)));
  constexpr long long m = ~(1LL << 63);
  const M8 sign = {m, m, m, m, m, m, m, m};
  return reinterpret_cast<V8>(reinterpret_cast<M8>(x) & sign);
}
/// x in every lane (bit for bit: V{} + x would turn -0 into +0).
template <class V>
RDV_INLINE V splat(double x) {
  if constexpr (sizeof(V) == sizeof(double)) return x;
  else if constexpr (sizeof(V) == sizeof(V4)) return V{x, x, x, x};
  else return V{x, x, x, x, x, x, x, x};
}
RDV_INLINE double vmax(double a, double b) { return std::max(a, b); }
template <class V>
RDV_INLINE V vmax(V a, V b) {
  return a < b ? b : a;
}
/// 1 where |x| <= bound (false for NaN), else 0.
RDV_INLINE double within(double x, double bound) { return vabs(x) <= bound ? 0.0 : 1.0; }
template <class V>
RDV_INLINE V within(V x, double bound) {
  return vabs(x) <= splat<V>(bound) ? splat<V>(0.0) : splat<V>(1.0);
}
/// base[idx[0]], ..., base[idx[W-1]]
template <class V>
RDV_INLINE V pick(const double* base, const int* idx) {
  if constexpr (sizeof(V) == sizeof(double)) return base[idx[0]];
  else return V{base[idx[0]], base[idx[1]], base[idx[2]], base[idx[3]]};
}
/// In-register 4 x 4 transpose: afterwards a holds element 0 of a, b, c, d (in that
/// order), b element 1, c element 2 and d element 3.
RDV_INLINE void transpose4(V4& a, V4& b, V4& c, V4& d) {
  const V4 t0 = __builtin_shufflevector(a, b, 0, 4, 2, 6);
  const V4 t1 = __builtin_shufflevector(a, b, 1, 5, 3, 7);
  const V4 t2 = __builtin_shufflevector(c, d, 0, 4, 2, 6);
  const V4 t3 = __builtin_shufflevector(c, d, 1, 5, 3, 7);
  a = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
  b = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
  c = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
  d = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
}

/// Transposed store of K values for W robots into their records (stride 2K).
template <class V, int K>
RDV_INLINE void store_kin(double* dst, const V* v) {
  if constexpr (sizeof(V) == sizeof(double)) {
    for (int c = 0; c < K; ++c) dst[c] = v[c];
  } else if constexpr (sizeof(V) == sizeof(V8)) {  // as two vectors of 4 robots
    V4 lo[K], hi[K];
    for (int c = 0; c < K; ++c) {
      lo[c] = __builtin_shufflevector(v[c], v[c], 0, 1, 2, 3);
      hi[c] = __builtin_shufflevector(v[c], v[c], 4, 5, 6, 7);
    }
    store_kin<V4, K>(dst, lo);
    store_kin<V4, K>(dst + 4 * 2 * K, hi);
  } else if constexpr (K == 4) {
    V4 t[4] = {v[0], v[1], v[2], v[3]};
    transpose4(t[0], t[1], t[2], t[3]);
    for (int w = 0; w < 4; ++w) store(dst + w * 2 * K, t[w]);
  } else {
    for (int w = 0; w < 4; ++w)
      for (int c = 0; c < K; ++c) dst[w * 2 * K + c] = v[c][w];
  }
}
RDV_INLINE double hsum(double x) { return x; }
RDV_INLINE double hsum(V4 x) { return (x[0] + x[1]) + (x[2] + x[3]); }
RDV_INLINE double hsum(V8 x) {
  return ((x[0] + x[1]) + (x[2] + x[3])) + ((x[4] + x[5]) + (x[6] + x[7]));
}

/// body.template operator()<V>(i) over robots [a, b): kNodeW robots per vector, then 4
/// (in the 8-wide build), then one by one; returns the sum of hsum of what body
/// returns (the count of components beyond the divergence bound at stage 3).
template <class F>
RDV_INLINE double for_robots(int a, int b, F&& body) {
  double bad = 0.0;
  int i = a;
  if constexpr (kNodeW == 8)
    for (; i + 8 <= b; i += 8) bad += hsum(body.template operator()<V8>(i));
  for (; i + kW <= b; i += kW) bad += hsum(body.template operator()<V4>(i));
  for (; i < b; ++i) bad += body.template operator()<double>(i);
  return bad;
}

/// Bearing and rate of the W edges starting at e (W = 1 or 4 lanes).
struct EPtrs {
  const double* kin;
  const int *ei, *ej;
  const double* w;
  double* eg;
  double* sum;
  int* nact;
  std::uint8_t* mode;
  double delta;
  int cross0;
  bool merge;
};

/// sum_i += t and sum_j -= t for edge (i, j), with si and sj the offsets of the ends'
/// sums and t the edge's D + D terms: the lane kernel's mul_add(+-1, t, sum)
/// (g_ji = -g_ij) with the same bits (one rounding of the exact sum or difference in
/// both forms). Planar robots take t as one V4.
RDV_INLINE void push_terms(double* sum, int si, int sj, V4 t) {
  store(sum + si, load<V4>(sum + si) + t);
  store(sum + sj, load<V4>(sum + sj) - t);
}
template <int D>
RDV_INLINE void push_terms(double* __restrict sum, int si, int sj, const double* t) {
  for (int c = 0; c < 2 * D; ++c) {
    sum[si + c] = sum[si + c] + t[c];
    sum[sj + c] = sum[sj + c] - t[c];
  }
}

template <class V, int D, bool Decide, bool Cross, bool ZeroForce>
RDV_INLINE void edge_lanes(const EPtrs& s, int e) {
  constexpr int W = sizeof(V) / sizeof(double);
  constexpr int KS = 2 * D;  // terms per edge
  constexpr int NR = 4 * D;  // record stride
  // Planar robots, 4 edges: a robot's kin entry and its sums are one V4 each, so the
  // ends are read and the terms pushed a vector per edge, through 4 x 4 transposes.
  constexpr bool kQuad = W == 4 && D == 2;
  const double* __restrict kin = s.kin;
  int I[W], J[W];
  for (int w = 0; w < W; ++w) {
    I[w] = s.ei[e + w] * NR;
    J[w] = s.ej[e + w] * NR;
  }
  V dx[D], rel[D];
  V d2 = splat<V>(0.0);
  if constexpr (kQuad) {
    V q[4];  // edge w: q_j - q_i, qd_j - qd_i
    for (int w = 0; w < 4; ++w) q[w] = load<V>(kin + J[w]) - load<V>(kin + I[w]);
    transpose4(q[0], q[1], q[2], q[3]);
    dx[0] = q[0];
    dx[1] = q[1];
    rel[0] = q[2];
    rel[1] = q[3];
    for (int c = 0; c < D; ++c) d2 = mul_add(dx[c], dx[c], d2);
  } else {
    for (int c = 0; c < D; ++c) {
      dx[c] = pick<V>(kin + c, J) - pick<V>(kin + c, I);
      rel[c] = pick<V>(kin + D + c, J) - pick<V>(kin + D + c, I);
      d2 = mul_add(dx[c], dx[c], d2);
    }
  }
  const V dist = vsqrt(d2);
  V on;
  if constexpr (Decide) {
    on = dist > splat<V>(s.delta) ? splat<V>(1.0) : splat<V>(0.0);  // (22): |q_j - q_i| > delta
    for (int w = 0; w < W; ++w) {
      const std::uint8_t m = s.mode[e + w];
      double onw;
      if constexpr (W == 1) onw = on;
      else onw = on[w];
      // sensing.coincidence: merge: an edge that decides "off" stays off (bit 2)
      const int merged = s.merge && ((m & 4) || onw == 0.0) ? 4 : 0;
      if (merged) {
        onw = 0.0;
        if constexpr (W == 1) on = 0.0;
        else on[w] = 0.0;
      }
      s.mode[e + w] = static_cast<std::uint8_t>((onw != 0.0 ? 1 : 0) | ((m & 1) << 1) | merged);
    }
  } else {
    if constexpr (W == 1) {
      on = (s.mode[e] & 1) ? 1.0 : 0.0;
    } else {
      // all-ones lanes where bit 0 is set, masked to the bits of 1.0
      const long long one = 0x3FF0000000000000LL;
      const M4 m = {-static_cast<long long>(s.mode[e] & 1), -static_cast<long long>(s.mode[e + 1] & 1),
                    -static_cast<long long>(s.mode[e + 2] & 1),
                    -static_cast<long long>(s.mode[e + 3] & 1)};
      on = reinterpret_cast<V>(m & M4{one, one, one, one});
    }
  }
  V ag[D], agd[D];
  law::edge_terms<V, D>(dx, rel, d2, dist, on, load<V>(s.w + e), ag, agd);
  if constexpr (kQuad) {
    V t[4] = {ag[0], ag[1], agd[0], agd[1]};
    transpose4(t[0], t[1], t[2], t[3]);  // t[w]: the terms of edge e + w
    for (int w = 0; w < 4; ++w) {
      if constexpr (Cross) {
        store(s.eg + static_cast<std::size_t>(e + w - s.cross0) * KS, t[w]);
      } else {
        push_terms(s.sum, I[w], J[w], t[w]);
      }
    }
  } else {
    for (int w = 0; w < W; ++w) {
      double t[KS];
      for (int c = 0; c < D; ++c) {
        if constexpr (W == 1) {
          t[c] = ag[c];
          t[D + c] = agd[c];
        } else {
          t[c] = ag[c][w];
          t[D + c] = agd[c][w];
        }
      }
      if constexpr (Cross) {
        double* __restrict eg = s.eg + static_cast<std::size_t>(e + w - s.cross0) * KS;
        for (int c = 0; c < KS; ++c) eg[c] = t[c];
      } else {
        push_terms<D>(s.sum, I[w], J[w], t);
      }
    }
  }
  if constexpr (ZeroForce && !Cross)
    for (int w = 0; w < W; ++w) {
      const int a = s.mode[e + w] & 1;
      s.nact[s.ei[e + w]] += a;
      s.nact[s.ej[e + w]] += a;
    }
}

template <int D, bool Decide, bool Cross, bool ZeroForce>
RDV_INLINE void edges_d(Soa& soa, int e0, int e1) {
  const EPtrs s{soa.node.data(), soa.ei.data(),   soa.ej.data(),
                soa.w.data(),    soa.eg.data(),   soa.node.data() + 2 * D,
                soa.nact.data(), soa.mode.data(), soa.delta,
                soa.cross0,      soa.merge};
  int e = e0;
  // The upper ends' kinematics (and sums) are the irregular accesses of the edge pass:
  // prefetch them kPrefetchEdges edges ahead (the lower ends advance in order).
  constexpr int kPrefetchEdges = 48;
  const int* __restrict ej = s.ej;
  for (; e + kW <= e1; e += kW) {
    if (e + kPrefetchEdges + kW <= e1)
      for (int w = 0; w < kW; ++w) {
        // one line: kin and sums of a planar robot (its whole record)
        const std::size_t j = static_cast<std::size_t>(ej[e + kPrefetchEdges + w]) * 4 * D;
        __builtin_prefetch(s.kin + j, Cross ? 0 : 1, 3);
      }
    edge_lanes<V4, D, Decide, Cross, ZeroForce>(s, e);
  }
  for (; e < e1; ++e) edge_lanes<double, D, Decide, Cross, ZeroForce>(s, e);
}

/// (5): the sums of robots [a, b) into the chunk's arrays, resetting them for the
/// next stage; keep = 0 (IsolatedPolicy::kZeroForce: tau = 0 and theta_hat frozen)
/// when no bearing of the robot is active.
template <int D>
RDV_INLINE void take_sums(Soa& s, int a, int b, double (*qr)[kChunk], double (*qdr)[kChunk],
                          double* keep) {
  int i = a;
  if constexpr (D == 2)
    for (; i + kW <= b; i += kW) {
      const int k = i - a;
      double* x = s.sum_at(i);
      V4 t[4];
      for (int w = 0; w < 4; ++w) {
        t[w] = load<V4>(x + 8 * w);
        store(x + 8 * w, splat<V4>(0.0));
      }
      transpose4(t[0], t[1], t[2], t[3]);
      store(&qr[0][k], t[0]);
      store(&qr[1][k], t[1]);
      store(&qdr[0][k], t[2]);
      store(&qdr[1][k], t[3]);
      store(&keep[k], splat<V4>(1.0));
    }
  for (; i < b; ++i) {
    const int k = i - a;
    double* __restrict x = s.sum_at(i);
    for (int c = 0; c < D; ++c) {
      qr[c][k] = x[c];
      qdr[c][k] = x[D + c];
    }
    for (int c = 0; c < 2 * D; ++c) x[c] = 0.0;
    keep[k] = 1.0;
  }
  if (s.zero_force)
    for (int r = a; r < b; ++r) {
      keep[r - a] = s.nact[r] == 0 ? 0.0 : 1.0;
      s.nact[r] = 0;
    }
}

struct Bufs {
  const double* src;
  double* dst;
};
inline Bufs bufs(Soa& s, int stage) {
  switch (stage) {
    case 0: return {s.y.data(), s.ys0.data()};
    case 1: return {s.ys0.data(), s.ys1.data()};
    case 2: return {s.ys1.data(), s.ys0.data()};
    default: return {s.ys0.data(), s.yn.data()};
  }
}

/// Raw pointers of one node pass, held by value so that stores through them cannot
/// make GCC reload the std::vector internals.
struct Ptrs {
  const double* src;
  double* dst;
  const double* y;
  double* acc;
  double* kin;
  double* trig;
  double* base;
  const double *m, *I, *l, *kc, *gam, *inv_m, *inv_I;
  double *peak, *thmax, *peak_v, *peak_w;
  int R;
  int pmask;  // parameter index mask: -1, or 0 when every robot has the same ones
  double bound, gravity, eb;
  /// Soa::eb_of when the point masses of this pass differ in eb (a mixed team), else null.
  const double* ebv = nullptr;
  double* held = nullptr;  // the zero-order hold's terms (Soa::held), or null (continuous law)
  bool hold = false;       // this stage reads them: sampled, and not stage 0 of a tick
  double* tau2 = nullptr;  // Soa::tau2: stage 0 stores |tau_i|^2 where it evaluates the law
};
inline Ptrs ptrs(Soa& s, int stage) {
  const Bufs b = bufs(s, stage);
  return {b.src,           b.dst,           s.y.data(),    s.acc.data(),
          s.node.data(),   s.trig.data(),   s.base.data(), s.m.data(),
          s.I.data(),      s.l.data(),      s.kc.data(),   s.gam.data(),
          s.inv_m.data(),  s.inv_I.data(),  s.peak.data(), s.thmax.data(),
          s.peak_v.data(), s.peak_w.data(), s.R,           s.uniform_params ? 0 : -1,
          s.bound,         s.gravity,       s.estimate_b};
}
/// ptrs() with the zero-order hold's terms (controller.timing: sampled) and Soa::tau2.
inline Ptrs held_ptrs(Soa& s, int stage) {
  Ptrs p = ptrs(s, stage);
  p.held = s.sampled ? s.held.data() : nullptr;
  p.hold = s.sampled && !(stage == 0 && s.tick);
  p.tau2 = s.tau2.data();
  return p;
}

/// The RK4 stage update (law::rk4_stage) for the W lanes at robot i and each of the N
/// state components: the running sum in acc and the next stage state into dst and out.
/// Components below Read of a stage state (the configuration) are not stored: the next
/// stage reads them through kin and trig only; the step's end (Stage 3) is stored whole.
template <class V, int Stage, int N, int Read>
RDV_INLINE void rk_lanes(const Ptrs& s, int i, const V* kx, double c, double* __restrict dst, V* out) {
  const int R = s.R;
  for (int cc = 0; cc < N; ++cc) {
    V acc = Stage == 0 ? V{} : load<V>(&s.acc[cc * R + i]);
    out[cc] = law::rk4_stage<Stage>(load<V>(&s.y[cc * R + i]), acc, kx[cc], c);
    if constexpr (Stage < 3) store(&s.acc[cc * R + i], acc);
    if (Stage == 3 || cc >= Read) store(&dst[cc * R + i], out[cc]);
  }
}

/// Law (4)-(5), (9)-(10) and one RK4 stage for the W robots starting at i.
template <class V, int Stage>
RDV_INLINE V unicycle_lanes(const Ptrs& s, int i, int k, const double (*qr)[kChunk],
                            const double (*qdr)[kChunk], const double* keep, double c) {
  const int R = s.R;
  const double* __restrict src = s.src;
  double* __restrict dst = s.dst;
  const V v = load<V>(&src[3 * R + i]), w = load<V>(&src[4 * R + i]);
  const V t0 = load<V>(&src[5 * R + i]), t1 = load<V>(&src[6 * R + i]);
  // sin, cos of phi, computed when this stage state was written (the same function of
  // the same value: bit-identical to computing them here)
  const V sn = load<V>(&s.trig[i]), cs = load<V>(&s.trig[R + i]);
  const V li = load<V>(&s.l[i & s.pmask]);
  V qd0, qd1;  // (12), as when the kinematics were stored
  law::unicycle_qd(sn, cs, v, w, li, qd0, qd1);
  if constexpr (Stage == 0) {
    // squared: sqrt is monotone and correctly rounded, so sqrt(max) = max(sqrt)
    store(&s.peak[i], vmax(load<V>(&s.peak[i]), qd0 * qd0 + qd1 * qd1));
    store(&s.thmax[i], vmax(load<V>(&s.thmax[i]), t0 * t0 + t1 * t1));
    store(&s.peak_v[i], vmax(load<V>(&s.peak_v[i]), vabs(v)));
    store(&s.peak_w[i], vmax(load<V>(&s.peak_w[i]), vabs(w)));
  }
  const V r[2] = {load<V>(&qr[0][k]), load<V>(&qr[1][k])};
  const V a[2] = {load<V>(&qdr[0][k]), load<V>(&qdr[1][k])};
  V kx[7];
  if (s.hold) {
    // Zero-order hold: (9) of the stage state, (10) and theta_hat' as at the last tick.
    kx[0] = v * cs;
    kx[1] = v * sn;
    kx[2] = w;
    for (int cc = 0; cc < 4; ++cc) kx[3 + cc] = load<V>(&s.held[cc * R + i]);
  } else {
    V tau2;
    law::unicycle_rhs(v, w, t0, t1, sn, cs, li, qd0, qd1, r, a, load<V>(&keep[k]),
                      load<V>(&s.kc[i & s.pmask]), load<V>(&s.gam[i & s.pmask]),
                      load<V>(&s.inv_m[i & s.pmask]), load<V>(&s.inv_I[i & s.pmask]), kx, tau2);
    if constexpr (Stage == 0) store(&s.tau2[i], tau2);
    if (s.held)  // a controller tick: the law's terms at y are held until the next one
      for (int cc = 0; cc < 4; ++cc) store(&s.held[cc * R + i], kx[3 + cc]);
  }
  const V dphi = law::rk4_delta<Stage>(Stage == 0 ? V{} : load<V>(&s.acc[2 * R + i]), kx[2], c);
  V out[7];
  rk_lanes<V, Stage, 7, 3>(s, i, kx, c, dst, out);
  // kinematics (11)-(12) of the new state
  V sn2, cs2, kn[4];
  law::stage_trig(load<V>(&s.base[i]), load<V>(&s.base[R + i]), dphi, out[2], sn2, cs2);
  if constexpr (Stage == 3) {
    V bs, bc;
    sincos_poly(out[2], bs, bc);
    store(&s.base[i], bs);
    store(&s.base[R + i], bc);
  }
  store(&s.trig[i], sn2);
  store(&s.trig[R + i], cs2);
  law::unicycle_kinematics(out, sn2, cs2, li, kn);
  store_kin<V, 4>(s.kin + static_cast<std::size_t>(i) * 8, kn);
  V viol = splat<V>(0.0);
  if constexpr (Stage == 3)
    for (int cc = 0; cc < 7; ++cc) viol += within(out[cc], s.bound);
  return viol;
}

template <class V, int D, int Stage>
RDV_INLINE V point_mass_lanes(const Ptrs& s, int i, int k, const double (*qr)[kChunk],
                              const double (*qdr)[kChunk], const double* keep, double c) {
  constexpr int S = 2 * D + 2;
  const int R = s.R;
  const double* __restrict src = s.src;
  double* __restrict dst = s.dst;
  V v[D];
  for (int cc = 0; cc < D; ++cc) v[cc] = load<V>(&src[(D + cc) * R + i]);
  const V t0 = load<V>(&src[2 * D * R + i]), t1 = load<V>(&src[(2 * D + 1) * R + i]);
  if constexpr (Stage == 0) {
    V sp = splat<V>(0.0);
    for (int cc = 0; cc < D; ++cc) sp += v[cc] * v[cc];
    store(&s.peak[i], vmax(load<V>(&s.peak[i]), sp));
    store(&s.thmax[i], vmax(load<V>(&s.thmax[i]), t0 * t0 + t1 * t1));
  }
  V r[D], a[D];
  for (int cc = 0; cc < D; ++cc) {
    r[cc] = load<V>(&qr[cc][k]);
    a[cc] = load<V>(&qdr[cc][k]);
  }
  V kx[S];
  const V m = load<V>(&s.m[i & s.pmask]), b = load<V>(&s.I[i & s.pmask]);
  if (s.hold) {  // zero-order hold: (1) under the tau and theta_hat' of the last tick
    V tau[D];
    for (int cc = 0; cc < D; ++cc) tau[cc] = load<V>(&s.held[cc * R + i]);
    law::point_mass_plant<V, D>(v, tau, m, b, s.gravity, kx);
    kx[2 * D] = load<V>(&s.held[D * R + i]);
    kx[2 * D + 1] = load<V>(&s.held[(D + 1) * R + i]);
  } else if (s.held) {  // a controller tick: tau and theta_hat' at y, held until the next one
    V tau[D];
    law::point_mass_law<V, D>(v, t0, t1, r, a, load<V>(&keep[k]), load<V>(&s.kc[i & s.pmask]),
                              load<V>(&s.gam[i & s.pmask]), s.gravity, s.eb, tau, kx[2 * D],
                              kx[2 * D + 1]);
    law::point_mass_plant<V, D>(v, tau, m, b, s.gravity, kx);
    if constexpr (Stage == 0) store(&s.tau2[i], law::squared_norm<D>(tau));
    for (int cc = 0; cc < D; ++cc) store(&s.held[cc * R + i], tau[cc]);
    store(&s.held[D * R + i], kx[2 * D]);
    store(&s.held[(D + 1) * R + i], kx[2 * D + 1]);
  } else if (s.ebv) {
    // Robots that estimate b (eb = 1) beside robots that do not (eb = 0): the law under
    // both, each lane keeping its own (the operations its eb gives, so its bits), then (1).
    V tau[2][D], thd0[2], thd1[2];
    for (int e = 0; e < 2; ++e)
      law::point_mass_law<V, D>(v, t0, t1, r, a, load<V>(&keep[k]), load<V>(&s.kc[i & s.pmask]),
                                load<V>(&s.gam[i & s.pmask]), s.gravity, e, tau[e], thd0[e], thd1[e]);
    const auto on = load<V>(&s.ebv[i]) != 0.0;
    V tau_i[D];
    for (int cc = 0; cc < D; ++cc) tau_i[cc] = on ? tau[1][cc] : tau[0][cc];
    kx[2 * D] = on ? thd0[1] : thd0[0];
    kx[2 * D + 1] = on ? thd1[1] : thd1[0];
    law::point_mass_plant<V, D>(v, tau_i, m, b, s.gravity, kx);
    if constexpr (Stage == 0) store(&s.tau2[i], law::squared_norm<D>(tau_i));
  } else {
    V tau2;
    law::point_mass_rhs<V, D>(v, t0, t1, r, a, load<V>(&keep[k]), load<V>(&s.kc[i & s.pmask]),
                              load<V>(&s.gam[i & s.pmask]), m, b, s.gravity, s.eb, kx, tau2);
    if constexpr (Stage == 0) store(&s.tau2[i], tau2);
  }
  V out[S];
  rk_lanes<V, Stage, S, D>(s, i, kx, c, dst, out);
  store_kin<V, 2 * D>(s.kin + static_cast<std::size_t>(i) * 4 * D, out);
  V viol = splat<V>(0.0);
  if constexpr (Stage == 3)
    for (int cc = 0; cc < S; ++cc) viol += within(out[cc], s.bound);
  return viol;
}

template <int Stage>
RDV_INLINE bool unicycle_local(Soa& soa, int a, int b, const double (*qr)[kChunk],
                               const double (*qdr)[kChunk], const double* keep, double c) {
  const Ptrs s = held_ptrs(soa, Stage);
  return for_robots(a, b, [&]<class V>(int i) {
           return unicycle_lanes<V, Stage>(s, i, i - a, qr, qdr, keep, c);
         }) > 0.0;
}

template <int D, int Stage>
RDV_INLINE bool point_mass_local(Soa& soa, int a, int b, const double (*qr)[kChunk],
                                 const double (*qdr)[kChunk], const double* keep, double c, double eb) {
  Ptrs s = held_ptrs(soa, Stage);
  s.eb = eb;
  if (eb < 0.0) s.ebv = soa.eb_of.data();  // per robot (node_pass)
  return for_robots(a, b, [&]<class V>(int i) {
           return point_mass_lanes<V, D, Stage>(s, i, i - a, qr, qdr, keep, c);
         }) > 0.0;
}

/// A fully actuated robot's RK4 stage from its derivative kx (S components, every one
/// stored), its kinematics (q, qd: the first 2D components) into its record, and at stage
/// 3 the count of components beyond the divergence bound.
template <class V, int Stage, int S, int D>
RDV_INLINE V stage_end(const Ptrs& s, int i, const V* kx, double c) {
  V out[S];
  rk_lanes<V, Stage, S, 0>(s, i, kx, c, s.dst, out);
  store_kin<V, 2 * D>(s.kin + static_cast<std::size_t>(i) * 4 * D, out);
  V viol = splat<V>(0.0);
  if constexpr (Stage == 3)
    for (int cc = 0; cc < S; ++cc) viol += within(out[cc], s.bound);
  return viol;
}

/// Sampled controller timing for the models of law::regressor_law: at a tick the law's
/// tau (D) and theta_hat' (P) go to Soa::held ([c * R + i], tau first), and the other
/// stages until the next tick read them back, as the reference holds its input.
template <class V, int D, int P>
RDV_INLINE void hold_terms(const Ptrs& s, int i, const V* tau, const V* theta_rate) {
  for (int c = 0; c < D; ++c) store(&s.held[c * s.R + i], tau[c]);
  for (int p = 0; p < P; ++p) store(&s.held[(D + p) * s.R + i], theta_rate[p]);
}
template <class V, int D, int P>
RDV_INLINE void held_terms(const Ptrs& s, int i, V* tau, V* theta_rate) {
  for (int c = 0; c < D; ++c) tau[c] = load<V>(&s.held[c * s.R + i]);
  for (int p = 0; p < P; ++p) theta_rate[p] = load<V>(&s.held[(D + p) * s.R + i]);
}

/// The two-link arm (model/two_link_arm.hpp) under law (4)-(5) and (1) for the W robots
/// starting at i: the regressor, M, C and G are the model's own (two_link_arm_terms.hpp,
/// here on vectors), the law is law::regressor_law. The angles' cos and sin come from
/// sincos_poly (within 2 ulp of libm's, which the model calls).
template <class V, int Stage>
RDV_INLINE V arm_lanes(const Ptrs& s, const double* __restrict th, int i, int k,
                       const double (*qr)[kChunk], const double (*qdr)[kChunk], const double* keep,
                       double c) {
  constexpr int S = 9;  // q1, q2, qd1, qd2, theta_hat (5)
  const int R = s.R;
  V x[S];
  for (int cc = 0; cc < S; ++cc) x[cc] = load<V>(&s.src[cc * R + i]);
  if constexpr (Stage == 0) {
    store(&s.peak[i], vmax(load<V>(&s.peak[i]), x[2] * x[2] + x[3] * x[3]));
    V t2 = splat<V>(0.0);
    for (int cc = 4; cc < S; ++cc) t2 += x[cc] * x[cc];
    store(&s.thmax[i], vmax(load<V>(&s.thmax[i]), t2));
  }
  two_link_arm::Trig<V> tr;
  V sn;
  sincos_poly(x[0], sn, tr.c1);
  sincos_poly(x[1], tr.s2, tr.c2);
  sincos_poly(x[0] + x[1], sn, tr.c12);
  const V r[2] = {load<V>(&qr[0][k]), load<V>(&qr[1][k])};
  const V ar[2] = {load<V>(&qdr[0][k]), load<V>(&qdr[1][k])};
  V tau[2], kx[S];
  if (s.hold) {
    held_terms<V, 2, 5>(s, i, tau, kx + 4);  // zero-order hold: the last tick's tau, theta_hat'
  } else {
    V Y[2][5];
    two_link_arm::regressor<V>(tr, x[2], x[3], ar, r, s.gravity, Y);  // Y(x; qdd_r, qd_r)
    law::regressor_law<V, 2, 5>(Y, x + 4, x + 2, r, load<V>(&keep[k]), load<V>(&s.kc[i]),
                                load<V>(&s.gam[i]), tau, kx + 4);
    if constexpr (Stage == 0) store(&s.tau2[i], law::squared_norm<2>(tau));
    if (s.held) hold_terms<V, 2, 5>(s, i, tau, kx + 4);  // a tick: held until the next one
  }
  V theta[5];
  for (int p = 0; p < 5; ++p) theta[p] = load<V>(&th[p * R + i]);
  kx[0] = x[2];
  kx[1] = x[3];
  two_link_arm::acceleration<V>(theta, s.gravity, tr, x[2], x[3], tau, kx + 2);  // (1)
  return stage_end<V, Stage, S, 2>(s, i, kx, c);
}

/// The underwater vehicle (model/underwater_vehicle.hpp) under law (4)-(5) and (1) for
/// the W robots starting at i: its regressor and (1) are the model's own
/// (underwater_vehicle_terms.hpp), the law is law::regressor_law.
template <class V, int Stage>
RDV_INLINE V underwater_lanes(const Ptrs& s, const double* __restrict th, int i, int k,
                              const double (*qr)[kChunk], const double (*qdr)[kChunk],
                              const double* keep, double c) {
  constexpr int S = 16;  // q (3), qd (3), theta_hat (10)
  const int R = s.R;
  V x[S];
  for (int cc = 0; cc < S; ++cc) x[cc] = load<V>(&s.src[cc * R + i]);
  if constexpr (Stage == 0) {
    store(&s.peak[i], vmax(load<V>(&s.peak[i]), x[3] * x[3] + x[4] * x[4] + x[5] * x[5]));
    V t2 = splat<V>(0.0);
    for (int cc = 6; cc < S; ++cc) t2 += x[cc] * x[cc];
    store(&s.thmax[i], vmax(load<V>(&s.thmax[i]), t2));
  }
  V r[3], ar[3];
  for (int cc = 0; cc < 3; ++cc) {
    r[cc] = load<V>(&qr[cc][k]);
    ar[cc] = load<V>(&qdr[cc][k]);
  }
  V tau[3], kx[S];
  if (s.hold) {
    held_terms<V, 3, 10>(s, i, tau, kx + 6);  // zero-order hold: the last tick's tau, theta_hat'
  } else {
    V Y[3][10];
    underwater_vehicle::regressor<V>(x + 3, ar, Y);  // Y(x; qdd_r, qd_r)
    law::regressor_law<V, 3, 10>(Y, x + 6, x + 3, r, load<V>(&keep[k]), load<V>(&s.kc[i]),
                                 load<V>(&s.gam[i]), tau, kx + 6);
    if constexpr (Stage == 0) store(&s.tau2[i], law::squared_norm<3>(tau));
    if (s.held) hold_terms<V, 3, 10>(s, i, tau, kx + 6);  // a tick: held until the next one
  }
  V theta[10];
  for (int p = 0; p < 10; ++p) theta[p] = load<V>(&th[p * R + i]);
  for (int cc = 0; cc < 3; ++cc) kx[cc] = x[3 + cc];
  underwater_vehicle::acceleration<V>(theta, x + 3, tau, kx + 3);  // (1)
  return stage_end<V, Stage, S, 3>(s, i, kx, c);
}

/// The models given by their true theta (FastProblem::model_theta), by for_robots.
template <ModelKind Kind, int Stage>
RDV_INLINE bool theta_model_local(Soa& soa, int a, int b, const double (*qr)[kChunk],
                                  const double (*qdr)[kChunk], const double* keep, double c) {
  const Ptrs s = held_ptrs(soa, Stage);
  const double* th = soa.theta.data();
  auto lanes = [&]<class V>(int i) {
    if constexpr (Kind == ModelKind::kTwoLinkArm)
      return arm_lanes<V, Stage>(s, th, i, i - a, qr, qdr, keep, c);
    else return underwater_lanes<V, Stage>(s, th, i, i - a, qr, qdr, keep, c);
  };
  return for_robots(a, b, lanes) > 0.0;
}

template <int Stage>
RDV_INLINE bool local(ModelKind kind, Soa& s, int a, int b, const double (*qr)[kChunk],
                      const double (*qdr)[kChunk], const double* keep, double c, double eb) {
  switch (kind) {
    case ModelKind::kUnicycle: return unicycle_local<Stage>(s, a, b, qr, qdr, keep, c);
    case ModelKind::kPointMass2: return point_mass_local<2, Stage>(s, a, b, qr, qdr, keep, c, eb);
    case ModelKind::kTwoLinkArm:
      return theta_model_local<ModelKind::kTwoLinkArm, Stage>(s, a, b, qr, qdr, keep, c);
    case ModelKind::kUnderwater:
      return theta_model_local<ModelKind::kUnderwater, Stage>(s, a, b, qr, qdr, keep, c);
    default: return point_mass_local<3, Stage>(s, a, b, qr, qdr, keep, c, eb);
  }
}

}  // namespace

namespace {
template <int D, bool Cross>
void edges_policy(Soa& s, int e0, int e1, bool decide) {
  if (s.zero_force) {
    if (decide) edges_d<D, true, Cross, true>(s, e0, e1);
    else edges_d<D, false, Cross, true>(s, e0, e1);
  } else {
    if (decide) edges_d<D, true, Cross, false>(s, e0, e1);
    else edges_d<D, false, Cross, false>(s, e0, e1);
  }
}
template <int D>
void edges_dim(Soa& s, int e0, int e1, bool decide, bool cross) {
  if (cross) edges_policy<D, true>(s, e0, e1, decide);
  else edges_policy<D, false>(s, e0, e1, decide);
}
}  // namespace

void compute_edges(ModelKind kind, Soa& s, int e0, int e1, bool decide, bool cross) {
  if (e1 <= e0) return;
  if (num_dofs(kind) == 3) edges_dim<3>(s, e0, e1, decide, cross);
  else edges_dim<2>(s, e0, e1, decide, cross);
}

bool node_pass(ModelKind kind, Soa& s, int a, int b, int stage, const StageCoef& c, double eb) {
  double qr[3][kChunk], qdr[3][kChunk];
  double keep[kChunk];
  if (num_dofs(kind) == 3) take_sums<3>(s, a, b, qr, qdr, keep);
  else take_sums<2>(s, a, b, qr, qdr, keep);
  switch (stage) {
    case 0: return local<0>(kind, s, a, b, qr, qdr, keep, c.c_next, eb);
    case 1: return local<1>(kind, s, a, b, qr, qdr, keep, c.c_next, eb);
    case 2: return local<2>(kind, s, a, b, qr, qdr, keep, c.c_next, eb);
    default: return local<3>(kind, s, a, b, qr, qdr, keep, c.c_next, eb);
  }
}

}  // namespace rendezvous::fast::RDV_KERNEL_NS
