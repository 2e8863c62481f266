#pragma once

// Fused multiply-add for the engine's kernels (private header): a * b + c rounded
// once, as IEEE 754 fusedMultiplyAdd. Every kernel writes its FMAs with this
// function and is compiled with -ffp-contract=off, so the compiler fuses nothing
// else: the result is the same on every instruction set. With FMA hardware
// (x86-64-v3, AVX-512) a vector call is one vfmadd; without it each lane calls libm's
// correctly rounded fma, which gives the same bits, slowly.

#pragma GCC diagnostic ignored "-Wpsabi"

namespace rendezvous::fast {
// Internal linkage, for the reason given in sincos_poly.hpp.
namespace {

/// a * b + c with one rounding, lane by lane. V is double or a GCC vector of 2, 4 or 8
/// doubles. Where the translation unit targets FMA (__FMA__) vectors map straight to
/// vfmadd; otherwise each lane calls __builtin_fma (the vectoriser does not always
/// regroup those lanes, hence the explicit form).
template <class V>
[[gnu::always_inline]] inline V mul_add(V a, V b, V c) {
  constexpr int W = static_cast<int>(sizeof(V) / sizeof(double));
  if constexpr (W == 1) {
    return __builtin_fma(a, b, c);
  } else {
#if defined(__FMA__)
    if constexpr (W == 2) {
      return __builtin_ia32_vfmaddpd(a, b, c);
    } else if constexpr (W == 4) {
      return __builtin_ia32_vfmaddpd256(a, b, c);
    } else {
      static_assert(W == 8);
#if defined(__AVX512F__)
      return __builtin_ia32_vfmaddpd512_mask(a, b, c, static_cast<unsigned char>(-1), 4);
#else
      using H = double __attribute__((vector_size(32)));
      const H lo = __builtin_ia32_vfmaddpd256(__builtin_shufflevector(a, a, 0, 1, 2, 3),
                                              __builtin_shufflevector(b, b, 0, 1, 2, 3),
                                              __builtin_shufflevector(c, c, 0, 1, 2, 3));
      const H hi = __builtin_ia32_vfmaddpd256(__builtin_shufflevector(a, a, 4, 5, 6, 7),
                                              __builtin_shufflevector(b, b, 4, 5, 6, 7),
                                              __builtin_shufflevector(c, c, 4, 5, 6, 7));
      return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7);
#endif
    }
#else
    V r;
    for (int w = 0; w < W; ++w) r[w] = __builtin_fma(a[w], b[w], c[w]);
    return r;
#endif
  }
}

}  // namespace
}  // namespace rendezvous::fast
