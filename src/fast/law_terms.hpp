#pragma once

// The arithmetic of the closed loop shared by the engine's kernels (private header):
// fast_kernels.cpp (robots of a large team across lanes) and lane_kernel_impl.hpp
// (one small team per vector) call these same functions, so they do the same IEEE
// operations in the same order and give the same bits. V is double or a GCC vector
// of doubles; constants broadcast as V{} + c.

// Every function here is always inlined, so no vector crosses a call boundary.
#pragma GCC diagnostic ignored "-Wpsabi"

#include "mul_add.hpp"
#include "sincos_poly.hpp"

namespace rendezvous::fast::law {
// Internal linkage, for the reason given in sincos_poly.hpp.
namespace {

#define RDV_LAW_INLINE [[gnu::always_inline]] inline

/// Practical bearing (22) and bearing rate of an edge from its lower end i to its
/// upper end j: dx = q_j - q_i, rel = qd_j - qd_i, d2 = |dx|^2, dist = |dx|, on = 1 when
/// the edge is active (|dx| > delta) else 0, weight = a_ij. Writes the products of (5):
/// ag = a_ij g_ij = a_ij dx / |dx| and
/// agd = a_ij (I - g g^T) rel / |dx| = a_ij (rel - dx (dx . rel) / |dx|^2) / |dx|.
/// The second form leaves only one multiply after 1 / |dx| on the path from rel.
/// An inactive edge divides by 1 and is multiplied by 0, so coincident robots give
/// zeros, not NaN.
template <class V, int D>
RDV_LAW_INLINE void edge_terms(const V* dx, const V* rel, V d2, V dist, V on, V weight, V* ag, V* agd) {
  const V one = V{} + 1.0;
  const V inv = 1.0 / (on != 0.0 ? dist : one);
  const V inv2 = 1.0 / (on != 0.0 ? d2 : one);
  V dr = V{};
  for (int c = 0; c < D; ++c) dr = mul_add(dx[c], rel[c], dr);  // dx . rel
  const V t = dr * inv2;
  const V ai = (weight * on) * inv;
  for (int c = 0; c < D; ++c) {
    ag[c] = dx[c] * ai;                        // (22)
    agd[c] = mul_add(-dx[c], t, rel[c]) * ai;  // d/dt of (22)
  }
}

/// (12): the head-point velocity qd = [c v - l s omega, s v + l c omega].
template <class V>
RDV_LAW_INLINE void unicycle_qd(V sn, V cs, V v, V w, V l, V& qd0, V& qd1) {
  qd0 = mul_add(cs, v, (-l * sn) * w);
  qd1 = mul_add(sn, v, (l * cs) * w);
}

/// Section IV under law (4)-(5): the derivative kx = [x_o', y_o', phi', v', omega',
/// theta_hat'] of one unicycle from its state (v, w, theta_hat t0, t1, heading sin and
/// cos), its head offset l, the sums (5) r = qd_r, a = qdd_r, keep (0 freezes it) and
/// its gains and 1/m, 1/I.
///
/// The regressor (20) (a = qdd_r, b = qd_r, a3 = phi, b3 = omega; NOTES items 2 and 4)
/// factors as Y = R(phi) diag(alpha, beta) with [alpha, beta] = R(phi)^T e and
/// e = qdd_r + omega [qd_r,y, -qd_r,x]. With J^{-T} = diag(1, l) R(phi)^T (NOTES item 5)
/// the law is computed in the robot's frame:
///   u = diag(1, l) keep (R^T (-k_c s + qd_r) + diag(alpha, beta) theta_hat)      (4)
///   theta_hat' = -gamma keep diag(alpha, beta) R^T s,  s = qd - qd_r              (4)-(5)
/// which is (4) term by term, with fewer operations on the path from qd_r to u.
/// tau2 = |tau|^2 of the head-point force tau = J^T u (18) = R(phi) [u_1, u_2 / l] (17), so
/// |tau|^2 = u_1^2 + (u_2 / l)^2 in the robot's frame (the control effort's integrand).
template <class V>
RDV_LAW_INLINE void unicycle_rhs(V v, V w, V t0, V t1, V sn, V cs, V l, V qd0, V qd1, const V* r,
                                 const V* a, V keep, V k_c, V gamma, V inv_m, V inv_I, V* kx, V& tau2) {
  const V s0 = qd0 - r[0], s1 = qd1 - r[1];  // (5)
  const V e1 = mul_add(r[1], w, a[0]), e2 = mul_add(-r[0], w, a[1]);
  const V al = mul_add(e1, cs, e2 * sn), be = mul_add(e2, cs, -(e1 * sn));
  const V nk = -k_c;
  const V A0 = mul_add(nk, s0, r[0]), A1 = mul_add(nk, s1, r[1]);
  const V B0 = mul_add(cs, A0, sn * A1), B1 = mul_add(cs, A1, -(sn * A0));
  const V sr0 = mul_add(cs, s0, sn * s1), sr1 = mul_add(cs, s1, -(sn * s0));
  const V kg = keep * -gamma;
  kx[0] = v * cs;
  kx[1] = v * sn;
  kx[2] = w;
  const V f0 = mul_add(al, t0, B0), f1 = mul_add(be, t1, B1);  // u_1 and u_2 / l without keep
  kx[3] = f0 * (keep * inv_m);                                 // (9)
  kx[4] = f1 * (keep * (l * inv_I));                           // (10)
  kx[5] = (al * sr0) * kg;
  kx[6] = (be * sr1) * kg;
  const V u0 = keep * f0, u1 = keep * f1;
  tau2 = u0 * u0 + u1 * u1;
}
template <class V>
RDV_LAW_INLINE void unicycle_rhs(V v, V w, V t0, V t1, V sn, V cs, V l, V qd0, V qd1, const V* r,
                                 const V* a, V keep, V k_c, V gamma, V inv_m, V inv_I, V* kx) {
  V tau2;
  unicycle_rhs(v, w, t0, t1, sn, cs, l, qd0, qd1, r, a, keep, k_c, gamma, inv_m, inv_I, kx, tau2);
}

/// |tau|^2 of a force in R^D, summed in component order as Eigen's squaredNorm() sums a
/// vector of 2 or 3 (the reference's control effort, Run::track).
template <int D, class V>
RDV_LAW_INLINE V squared_norm(const V* tau) {
  V s = tau[0] * tau[0];
  for (int c = 1; c < D; ++c) s = s + tau[c] * tau[c];
  return s;
}

/// (11)-(12): head point q and its velocity qd of a unicycle state x (sn, cs of x[2]).
template <class V>
RDV_LAW_INLINE void unicycle_kinematics(const V* x, V sn, V cs, V l, V* kin) {
  kin[0] = mul_add(l, cs, x[0]);
  kin[1] = mul_add(l, sn, x[1]);
  unicycle_qd(sn, cs, x[3], x[4], l, kin[2], kin[3]);
}

/// The largest lane of x (no NaN lanes), by halving shuffles and one extraction.
template <class V>
RDV_LAW_INLINE double lane_max(V x) {
  constexpr int W = static_cast<int>(sizeof(V) / sizeof(double));
  if constexpr (W == 1) {
    return x;
  } else {
    V y;
    if constexpr (W == 8) {
      y = __builtin_shufflevector(x, x, 4, 5, 6, 7, 0, 1, 2, 3);
      x = x < y ? y : x;
    }
    if constexpr (W >= 4) {
      if constexpr (W == 8) y = __builtin_shufflevector(x, x, 2, 3, 0, 1, 6, 7, 4, 5);
      else y = __builtin_shufflevector(x, x, 2, 3, 0, 1);
      x = x < y ? y : x;
    }
    if constexpr (W == 8) y = __builtin_shufflevector(x, x, 1, 0, 3, 2, 5, 4, 7, 6);
    else if constexpr (W == 4) y = __builtin_shufflevector(x, x, 1, 0, 3, 2);
    else y = __builtin_shufflevector(x, x, 1, 0);
    x = x < y ? y : x;
    return x[0];
  }
}

/// sin and cos of a unicycle's stage heading phi = phi_n + delta from those of its
/// heading phi_n at the step's start (bs, bc): by angle addition where |delta| <= 1/16,
/// lane by lane, else by sincos_poly(phi). The angle addition is off the step's
/// dependency chain: delta = c omega is known when the stage starts.
template <class V>
RDV_LAW_INLINE void stage_trig(V bs, V bc, V delta, V phi, V& sn, V& cs) {
  sincos_add(bs, bc, delta, sn, cs);
  constexpr double kSmall = 0.0625;
  // Lane by lane, so a lane's result does not depend on the lanes beside it (a NaN
  // lane keeps the angle addition's NaN).
  const auto big = (delta < 0.0 ? -delta : delta) > kSmall;
  if (lane_max(big ? V{} + 1.0 : V{}) > 0.0) [[unlikely]] {
    V fs, fc;
    sincos_poly(phi, fs, fc);
    sn = big ? fs : sn;
    cs = big ? fc : cs;
  }
}

/// Law (4)-(5) for a point mass in R^D (Y = [qdd_r + g e_D, qd] for theta = [m, b]):
/// tau and theta_hat' = [thd0, thd1]; eb = 1 when b is estimated, else 0.
template <class V, int D>
RDV_LAW_INLINE void point_mass_law(const V* v, V t0, V t1, const V* r, const V* a, V keep, V k_c,
                                   V gamma, double gravity, double eb, V* tau, V& thd0, V& thd1) {
  const V nk = -k_c, ng = -gamma;
  V dot0 = V{}, dot1 = V{};
  for (int c = 0; c < D; ++c) {
    const V sc = v[c] - r[c];                                            // (5)
    const V y0 = a[c] + (c == D - 1 ? gravity : 0.0);                    // Y column of m
    const V y1 = eb * v[c];                                              // Y column of b
    tau[c] = keep * (mul_add(nk, sc, r[c]) + mul_add(y0, t0, y1 * t1));  // (4)
    dot0 = mul_add(y0, sc, dot0);
    dot1 = mul_add(y1, sc, dot1);
  }
  thd0 = keep * (ng * dot0);
  thd1 = keep * (ng * dot1);
}

/// (1) for a point mass (M = m I, C = 0, G = m g e_D + b qd) under the input tau:
/// kx = [qd, qdd].
template <class V, int D>
RDV_LAW_INLINE void point_mass_plant(const V* v, const V* tau, V m, V b, double gravity, V* kx) {
  for (int c = 0; c < D; ++c) {
    const V G = c == D - 1 ? mul_add(b, v[c], m * gravity) : b * v[c];
    kx[c] = v[c];
    kx[D + c] = (tau[c] - G) / m;  // (1)
  }
}

/// A point mass in R^D under law (4)-(5): kx = [qd, qdd, theta_hat'] with theta = [m, b],
/// and tau2 = |tau|^2 (u = tau).
template <class V, int D>
RDV_LAW_INLINE void point_mass_rhs(const V* v, V t0, V t1, const V* r, const V* a, V keep, V k_c,
                                   V gamma, V m, V b, double gravity, double eb, V* kx, V& tau2) {
  V tau[D];
  point_mass_law<V, D>(v, t0, t1, r, a, keep, k_c, gamma, gravity, eb, tau, kx[2 * D], kx[2 * D + 1]);
  point_mass_plant<V, D>(v, tau, m, b, gravity, kx);
  tau2 = squared_norm<D>(tau);
}

/// Law (4)-(5) for a fully actuated robot given its regressor Y(x; qdd_r, qd_r) (D x P,
/// row-major): s = qd - qd_r, tau = keep (-k_c s + qd_r + Y theta_hat) and
/// theta_hat' = -gamma keep Y^T s, as AdaptiveRendezvousController::compute writes it
/// (keep = 0: IsolatedPolicy::kZeroForce with no active bearing). Models whose
/// regressor factors (the unicycle, the point mass) use their own forms above.
template <class V, int D, int P>
RDV_LAW_INLINE void regressor_law(const V (*Y)[P], const V* theta_hat, const V* qd, const V* r, V keep,
                                  V k_c, V gamma, V* tau, V* theta_hat_dot) {
  V s[D];
  for (int c = 0; c < D; ++c) {
    s[c] = qd[c] - r[c];  // (5)
    V yt = V{};
    for (int p = 0; p < P; ++p) yt = mul_add(Y[c][p], theta_hat[p], yt);
    tau[c] = keep * (mul_add(-k_c, s[c], r[c]) + yt);  // (4)
  }
  for (int p = 0; p < P; ++p) {
    V ys = V{};
    for (int c = 0; c < D; ++c) ys = mul_add(Y[c][p], s[c], ys);
    theta_hat_dot[p] = keep * (-gamma * ys);  // (4)
  }
}

/// Classical RK4, stage `Stage` for one component: acc carries the weighted sum of
/// the stage derivatives; returns the next stage state (or the step's end at stage 3).
/// c is h/2, h/2, h, h/6 (stage_coef).
template <int Stage, class V>
RDV_LAW_INLINE V rk4_stage(V y0, V& acc, V k, double c) {
  const V cv = V{} + c;
  if constexpr (Stage == 0) {
    acc = k;
    return mul_add(cv, k, y0);
  } else if constexpr (Stage < 3) {
    acc = mul_add(V{} + 2.0, k, acc);
    return mul_add(cv, k, y0);
  } else {
    return mul_add(cv, acc + k, y0);
  }
}

/// The increment over the step's start that rk4_stage adds (before its rounding):
/// c k, or c (acc + k) at stage 3, with acc the sum before this stage.
template <int Stage, class V>
RDV_LAW_INLINE V rk4_delta(V acc, V k, double c) {
  if constexpr (Stage < 3) return (V{} + c) * k;
  else return (V{} + c) * (acc + k);
}

#undef RDV_LAW_INLINE

}  // namespace

}  // namespace rendezvous::fast::law
