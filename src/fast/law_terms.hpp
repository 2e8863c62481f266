#pragma once

// The arithmetic of the closed loop shared by the engine's kernels (private header):
// fast_kernels.cpp (robots of a large team across lanes) and lane_kernel_impl.hpp
// (one small team per vector) call these same functions, so they do the same IEEE
// operations in the same order and give the same bits. V is double or a GCC vector
// of doubles; constants broadcast as V{} + c.

// Every function here is always inlined, so no vector crosses a call boundary.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace rendezvous::fast::law {
// Internal linkage, for the reason given in sincos_poly.hpp.
namespace {

#define RDV_LAW_INLINE [[gnu::always_inline]] inline

/// Practical bearing (22) and bearing rate of an edge from its lower end i to its
/// upper end j: dx = q_j - q_i, rel = qd_j - qd_i, dist = |dx|, on = 1 when the edge
/// is active (|dx| > delta) else 0, weight = a_ij. Writes the products of (5):
/// ag = a_ij g_ij and agd = a_ij (I - g g^T) rel / |dx|. An inactive edge divides by 1
/// and is multiplied by 0, so coincident robots give zeros, not NaN.
template <class V, int D>
RDV_LAW_INLINE void edge_terms(const V* dx, const V* rel, V dist, V on, V weight, V* ag, V* agd) {
  const V inv = 1.0 / (on != 0.0 ? dist : V{} + 1.0);
  V gg[D];
  V dot = V{};
  for (int c = 0; c < D; ++c) {
    gg[c] = dx[c] * inv;  // (22)
    dot += gg[c] * rel[c];
  }
  const V a = weight * on;
  for (int c = 0; c < D; ++c) {
    ag[c] = a * gg[c];
    agd[c] = a * ((rel[c] - gg[c] * dot) * inv);
  }
}

/// (12): the head-point velocity qd = [c v - l s omega, s v + l c omega].
template <class V>
RDV_LAW_INLINE void unicycle_qd(V sn, V cs, V v, V w, V l, V& qd0, V& qd1) {
  qd0 = cs * v - l * sn * w;
  qd1 = sn * v + l * cs * w;
}

/// Section IV under law (4)-(5): the derivative kx = [x_o', y_o', phi', v', omega',
/// theta_hat'] of one unicycle from its state (v, w, theta_hat t0, t1, heading sin and
/// cos), its head offset l, the sums (5) r = qd_r, a = qdd_r, keep (0 freezes it) and
/// its gains and 1/m, 1/I.
template <class V>
RDV_LAW_INLINE void unicycle_rhs(V v, V w, V t0, V t1, V sn, V cs, V l, V qd0, V qd1,
                                 const V* r, const V* a, V keep, V k_c, V gamma, V inv_m,
                                 V inv_I, V* kx) {
  const V s0 = qd0 - r[0], s1 = qd1 - r[1];  // (5)
  // (20) with a = qdd_r, b = qd_r, a3 = phi, b3 = omega (NOTES items 2 and 4)
  const V e1 = a[0] + r[1] * w, e2 = a[1] - r[0] * w;
  const V Y00 = e1 * cs * cs + e2 * sn * cs, Y01 = e1 * sn * sn - e2 * sn * cs;
  const V Y10 = e1 * sn * cs + e2 * sn * sn, Y11 = -e1 * sn * cs + e2 * cs * cs;
  // (4): tau = -k_c s + qd_r + Y theta_hat, theta_hat_dot = -gamma Y^T s
  const V nk = -k_c, ng = -gamma;
  const V tau0 = keep * ((nk * s0 + r[0]) + (Y00 * t0 + Y01 * t1));
  const V tau1 = keep * ((nk * s1 + r[1]) + (Y10 * t0 + Y11 * t1));
  // u = J^{-T} tau (NOTES item 5), then (9)-(10)
  const V u0 = cs * tau0 + sn * tau1, u1 = l * (-sn * tau0 + cs * tau1);
  kx[0] = v * cs;
  kx[1] = v * sn;
  kx[2] = w;
  kx[3] = u0 * inv_m;
  kx[4] = u1 * inv_I;
  kx[5] = keep * (ng * (Y00 * s0 + Y10 * s1));
  kx[6] = keep * (ng * (Y01 * s0 + Y11 * s1));
}

/// (11)-(12): head point q and its velocity qd of a unicycle state x (sn, cs of x[2]).
template <class V>
RDV_LAW_INLINE void unicycle_kinematics(const V* x, V sn, V cs, V l, V* kin) {
  kin[0] = x[0] + l * cs;
  kin[1] = x[1] + l * sn;
  unicycle_qd(sn, cs, x[3], x[4], l, kin[2], kin[3]);
}

/// A point mass in R^D (M = m I, C = 0, G = m g e_D + b qd) under law (4)-(5):
/// kx = [qd, qdd, theta_hat'] with theta = [m, b]; eb = 1 when b is estimated, else 0.
template <class V, int D>
RDV_LAW_INLINE void point_mass_rhs(const V* v, V t0, V t1, const V* r, const V* a, V keep,
                                   V k_c, V gamma, V m, V b, double gravity, double eb, V* kx) {
  const V nk = -k_c, ng = -gamma;
  V dot0 = V{}, dot1 = V{};
  for (int c = 0; c < D; ++c) {
    const V sc = v[c] - r[c];                                        // (5)
    const V y0 = a[c] + (c == D - 1 ? gravity : 0.0);                // Y column of m
    const V y1 = eb * v[c];                                          // Y column of b
    const V tau = keep * ((nk * sc + r[c]) + (y0 * t0 + y1 * t1));  // (4)
    dot0 += y0 * sc;
    dot1 += y1 * sc;
    const V G = b * v[c] + (c == D - 1 ? m * gravity : V{});
    kx[c] = v[c];
    kx[D + c] = (tau - G) / m;  // (1)
  }
  kx[2 * D] = keep * (ng * dot0);
  kx[2 * D + 1] = keep * (ng * dot1);
}

/// Classical RK4, stage `Stage` for one component: acc carries the weighted sum of
/// the stage derivatives; returns the next stage state (or the step's end at stage 3).
/// c is h/2, h/2, h, h/6 (stage_coef), in the reference's operation order
/// (src/sim/integrators.cpp).
template <int Stage, class V>
RDV_LAW_INLINE V rk4_stage(V y0, V& acc, V k, double c) {
  if constexpr (Stage == 0) {
    acc = k;
    return y0 + c * k;
  } else if constexpr (Stage < 3) {
    acc = acc + 2.0 * k;
    return y0 + c * k;
  } else {
    return y0 + c * (acc + k);
  }
}

#undef RDV_LAW_INLINE

}  // namespace

}  // namespace rendezvous::fast::law
