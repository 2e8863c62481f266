#pragma once

#include <cmath>

namespace rendezvous::underwater_vehicle {

// The closed-form terms of the underwater vehicle in translation
// (model/underwater_vehicle.hpp) with theta = [m + a (3), d (3), d_q (3), W - B]:
// UnderwaterVehicleModel computes its regressor with regressor() (T = double), and the
// optimised engine's kernel (src/fast/fast_kernels_impl.hpp) calls both functions on
// vectors of 4 robots (T a GCC vector of doubles).

/// |x|: std::abs for a double; lane by lane for a GCC vector of doubles (the sign bit
/// cleared, as std::abs does).
inline double magnitude(double x) { return std::abs(x); }
template <class T>
inline T magnitude(T x) {
  typedef long long M __attribute__((vector_size(sizeof(T))));
  return reinterpret_cast<T>(reinterpret_cast<M>(x) & (M{} + 0x7FFFFFFFFFFFFFFFLL));
}

/// Property 3: Y(x; a, b) = [diag(a), diag(qd), diag(|qd| o qd), e_z] (3 x 10, row-major);
/// C = 0, so b does not enter.
template <class T>
inline void regressor(const T* qd, const T* a, T (*Y)[10]) {
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 10; ++c) Y[r][c] = T{};
  for (int k = 0; k < 3; ++k) {
    Y[k][k] = a[k];
    Y[k][3 + k] = qd[k];
    Y[k][6 + k] = magnitude(qd[k]) * qd[k];
  }
  Y[2][9] = T{} + 1.0;
}

/// (1) with M = diag(theta[0..2]) and C = 0: qdd = M^{-1} (tau - G),
/// G = D qd + D_q (|qd| o qd) + (W - B) e_z, in the order of the model's state_derivative.
template <class T>
inline void acceleration(const T* theta, const T* qd, const T* tau, T* qdd) {
  for (int k = 0; k < 3; ++k) {
    T G = theta[3 + k] * qd[k] + theta[6 + k] * (magnitude(qd[k]) * qd[k]);
    if (k == 2) G = G + theta[9];
    qdd[k] = (tau[k] - G) / theta[k];
  }
}

}  // namespace rendezvous::underwater_vehicle
