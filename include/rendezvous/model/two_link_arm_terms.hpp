#pragma once

#include <cmath>

namespace rendezvous::two_link_arm {

// The closed-form terms of the planar two-link arm (model/two_link_arm.hpp):
// TwoLinkArmModel computes its regressor, M, C and G with these functions (T = double),
// and the optimised engine's arm kernel (src/fast/fast_kernels_impl.hpp) calls the same
// ones on vectors of 4 robots (T a GCC vector of doubles), so both evaluate the same
// expressions. theta = [t1, ..., t5] as in Property 3.

/// The angles' trigonometry every term reads: cos q1, cos q2, sin q2, cos(q1 + q2).
template <class T>
struct Trig {
  T c1, c2, s2, c12;
};
inline Trig<double> trig(double q1, double q2) {
  return {std::cos(q1), std::cos(q2), std::sin(q2), std::cos(q1 + q2)};
}

/// Property 3, expanded by hand from M a + C b + G (g known): Y (row-major, 2 x 5) with
/// Y theta = M a + C(q, qd) b + G.
///   row 1: t1 a1 + t2 (a1 + a2) + t3 (c2 (2 a1 + a2) - s2 (qd2 b1 + (qd1 + qd2) b2))
///          + t4 g c1 + t5 g c12
///   row 2: t2 (a1 + a2) + t3 (c2 a1 + s2 qd1 b1) + t5 g c12
template <class T>
inline void regressor(const Trig<T>& t, T qd1, T qd2, const T* a, const T* b, double g, T (*Y)[5]) {
  Y[0][0] = a[0];
  Y[0][1] = a[0] + a[1];
  Y[0][2] = t.c2 * (2.0 * a[0] + a[1]) - t.s2 * (qd2 * b[0] + (qd1 + qd2) * b[1]);
  Y[0][3] = g * t.c1;
  Y[0][4] = g * t.c12;
  Y[1][0] = T{};
  Y[1][1] = a[0] + a[1];
  Y[1][2] = t.c2 * a[0] + t.s2 * qd1 * b[0];
  Y[1][3] = T{};
  Y[1][4] = g * t.c12;
}

/// M(q) of (1), Property 1: [t1 + t2 + 2 t3 c2, t2 + t3 c2; t2 + t3 c2, t2].
template <class T>
inline void inertia(const T* theta, T c2, T (*M)[2]) {
  const T m12 = theta[1] + theta[2] * c2;
  M[0][0] = theta[0] + theta[1] + 2.0 * theta[2] * c2;
  M[0][1] = m12;
  M[1][0] = m12;
  M[1][1] = theta[1];
}

/// C(q, qd) in the Christoffel-symbol form (Property 2: Mdot - 2C skew), h = -t3 s2:
/// [h qd2, h (qd1 + qd2); -h qd1, 0].
template <class T>
inline void coriolis(const T* theta, T s2, T qd1, T qd2, T (*C)[2]) {
  const T h = -theta[2] * s2;
  C[0][0] = h * qd2;
  C[0][1] = h * (qd1 + qd2);
  C[1][0] = -h * qd1;
  C[1][1] = T{};
}

/// G(q): [t4 g c1 + t5 g c12, t5 g c12].
template <class T>
inline void gravity(const T* theta, double g, T c1, T c12, T* G) {
  const T g5 = theta[4] * g * c12;
  G[0] = theta[3] * g * c1 + g5;
  G[1] = g5;
}

/// (1): qdd = M^{-1} (tau - C qd - G), the 2 x 2 system solved in closed form (the model's
/// state_derivative uses an LDLT factorisation of the same M: the results agree to
/// rounding, tests/fast/theta_model_kernels_test.cpp).
template <class T>
inline void acceleration(const T* theta, double g, const Trig<T>& t, T qd1, T qd2, const T* tau,
                         T* qdd) {
  T M[2][2], C[2][2], G[2];
  inertia(theta, t.c2, M);
  coriolis(theta, t.s2, qd1, qd2, C);
  gravity(theta, g, t.c1, t.c12, G);
  const T r0 = tau[0] - (C[0][0] * qd1 + C[0][1] * qd2) - G[0];
  const T r1 = tau[1] - (C[1][0] * qd1 + C[1][1] * qd2) - G[1];
  const T inv_det = 1.0 / (M[0][0] * M[1][1] - M[0][1] * M[1][0]);
  qdd[0] = (M[1][1] * r0 - M[0][1] * r1) * inv_det;
  qdd[1] = (M[0][0] * r1 - M[1][0] * r0) * inv_det;
}

}  // namespace rendezvous::two_link_arm
