#pragma once

// Branch-free sin and cos shared by the engine's kernels (private header). V is
// double or a GCC vector of doubles; every lane does the same IEEE operations, so
// the result does not depend on the vector width or the instruction set.

#include "mul_add.hpp"

namespace rendezvous::fast {
// Internal linkage: the lane kernel's AVX-512 translation unit instantiates these too,
// and a shared (COMDAT) copy could then carry AVX-512 code into callers built for the
// baseline (see lane_kernel.hpp).
namespace {

/// sin and cos without branches (so loops over robots vectorise): Cody-Waite
/// reduction by pi/2 in three parts, then the fdlibm kernels on [-pi/4, pi/4].
/// Within 2 ulp of libm for |x| < 1e4 (measured on 200 000 points in
/// tests/fast/sincos_poly_test.cpp); headings stay far below that.
template <class V>
[[gnu::always_inline]] inline void sincos_poly(V x, V& s_out, V& c_out) {
  constexpr double kTwoOverPi = 6.36619772367581382433e-01;
  constexpr double kMagic = 6755399441055744.0;  // 1.5 * 2^52: round to nearest integer
  constexpr double kPio2_1 = 1.57079632673412561417e+00;
  constexpr double kPio2_2 = 6.07710050630396597660e-11;
  constexpr double kPio2_3 = 2.02226624871116645580e-21;
  const V k = (x * kTwoOverPi + kMagic) - kMagic;
  const V r = ((x - k * kPio2_1) - k * kPio2_2) - k * kPio2_3;
  const V kq = k - 4.0 * ((k * 0.25 + kMagic) - kMagic);  // k mod 4 in {-2..2}
  const V z = r * r;
  // fdlibm __kernel_sin
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const V rs = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
  const V sp = r + (z * r) * (S1 + z * rs);
  // fdlibm __kernel_cos
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const V rc = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
  const V hz = 0.5 * z;
  const V wv = 1.0 - hz;
  const V cp = wv + (((1.0 - wv) - hz) + z * rc);
  const V one = V{} + 1.0, mone = V{} - 1.0, zero = V{};
  const auto odd = (kq == one) | (kq == mone);
  const V ss = odd ? cp : sp;
  const V cc = odd ? sp : cp;
  const auto neg_s = (kq < zero) | (kq > zero + 1.5);
  const auto neg_c = (kq > zero + 0.5) | (kq < zero - 1.5);
  s_out = neg_s ? -ss : ss;
  c_out = neg_c ? -cc : cc;
}

/// sin and cos of x + d from s = sin x and c = cos x, for |d| <= 1/16: Taylor
/// polynomials of d to degree 9 (sin) and 8 (cos), whose truncation is below 3e-19,
/// then the angle-addition formulas arranged as s + (s (cos d - 1) + c sin d).
template <class V>
[[gnu::always_inline]] inline void sincos_add(V s, V c, V d, V& s_out, V& c_out) {
  const V z = d * d;
  const V sd = mul_add(
      d * z,
      mul_add(z, mul_add(z, mul_add(z, V{} + 1.0 / 362880.0, V{} - 1.0 / 5040.0), V{} + 1.0 / 120.0),
              V{} - 1.0 / 6.0),
      d);  // sin d
  const V cm =
      z * mul_add(z, mul_add(z, mul_add(z, V{} + 1.0 / 40320.0, V{} - 1.0 / 720.0), V{} + 1.0 / 24.0),
                  V{} - 0.5);  // cos d - 1
  s_out = s + mul_add(s, cm, c * sd);
  c_out = c + mul_add(c, cm, -(s * sd));
}

}  // namespace
}  // namespace rendezvous::fast
