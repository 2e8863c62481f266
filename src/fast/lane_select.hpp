#pragma once

// Lane-wise comparisons and selections for the engine's kernels (private header).
// V is double or a GCC vector of 2, 4 or 8 doubles. GCC lowers arithmetic on a vector
// wider than the target's registers piece by piece, but a comparison or a ?: on it
// element by element, through memory: on x86-64-v3 (256-bit registers) that made the
// lane kernel's 8-lane vectors about 12 times slower than on AVX-512 (bench/README.md,
// session 5). These functions split such a vector into halves until it fits, so every
// build compiles them to vector compares and blends. Each lane's result is the ?: of
// that lane alone, on every build.

#pragma GCC diagnostic ignored "-Wpsabi"

namespace rendezvous::fast {
// Internal linkage, for the reason given in sincos_poly.hpp.
namespace {

/// Doubles in one register of the translation unit's target.
#if defined(__AVX512F__)
constexpr int kRegisterLanes = 8;
#elif defined(__AVX__)
constexpr int kRegisterLanes = 4;
#else
constexpr int kRegisterLanes = 2;
#endif

template <class V>
constexpr int lanes_of() {
  return static_cast<int>(sizeof(V) / sizeof(double));
}

/// The mask type of V: bool for double, a vector of 64-bit integers otherwise.
template <class V>
using MaskOf = decltype(V{} < V{});

template <class X>
[[gnu::always_inline]] inline auto low_half(X x) {
  if constexpr (sizeof(X) == 64) return __builtin_shufflevector(x, x, 0, 1, 2, 3);
  else if constexpr (sizeof(X) == 32) return __builtin_shufflevector(x, x, 0, 1);
  else return __builtin_shufflevector(x, x, 0);
}
template <class X>
[[gnu::always_inline]] inline auto high_half(X x) {
  if constexpr (sizeof(X) == 64) return __builtin_shufflevector(x, x, 4, 5, 6, 7);
  else if constexpr (sizeof(X) == 32) return __builtin_shufflevector(x, x, 2, 3);
  else return __builtin_shufflevector(x, x, 1);
}
template <class X>
[[gnu::always_inline]] inline auto join_halves(X lo, X hi) {
  if constexpr (sizeof(X) == 32) return __builtin_shufflevector(lo, hi, 0, 1, 2, 3, 4, 5, 6, 7);
  else if constexpr (sizeof(X) == 16) return __builtin_shufflevector(lo, hi, 0, 1, 2, 3);
  else return __builtin_shufflevector(lo, hi, 0, 1);
}

template <class V>
constexpr bool split_v() {
  return lanes_of<V>() > kRegisterLanes && lanes_of<V>() > 1;
}

enum class Cmp { kLt, kLe, kGt, kEq, kNe };

template <Cmp C, class V>
[[gnu::always_inline]] inline MaskOf<V> compare(V a, V b) {
  if constexpr (split_v<V>()) {
    return join_halves(compare<C>(low_half(a), low_half(b)), compare<C>(high_half(a), high_half(b)));
  } else if constexpr (C == Cmp::kLt) {
    return a < b;
  } else if constexpr (C == Cmp::kLe) {
    return a <= b;
  } else if constexpr (C == Cmp::kGt) {
    return a > b;
  } else if constexpr (C == Cmp::kEq) {
    return a == b;
  } else {
    return a != b;
  }
}

/// Lane by lane: a < b, a <= b, a > b, a == b, a != b.
template <class V>
[[gnu::always_inline]] inline MaskOf<V> lt(V a, V b) { return compare<Cmp::kLt>(a, b); }
template <class V>
[[gnu::always_inline]] inline MaskOf<V> le(V a, V b) { return compare<Cmp::kLe>(a, b); }
template <class V>
[[gnu::always_inline]] inline MaskOf<V> gt(V a, V b) { return compare<Cmp::kGt>(a, b); }
template <class V>
[[gnu::always_inline]] inline MaskOf<V> eq(V a, V b) { return compare<Cmp::kEq>(a, b); }
template <class V>
[[gnu::always_inline]] inline MaskOf<V> ne(V a, V b) { return compare<Cmp::kNe>(a, b); }

/// Lane by lane: m ? x : y (m from the functions above; combined with | and & freely).
template <class V>
[[gnu::always_inline]] inline V select(MaskOf<V> m, V x, V y) {
  if constexpr (split_v<V>()) {
    // Bits, half by half: GCC does not expand a ?: whose mask is not a comparison.
    using I = MaskOf<V>;
    const auto pick = [](auto mi, auto xi, auto yi) { return (mi & xi) | (~mi & yi); };
    const I xi = reinterpret_cast<I>(x), yi = reinterpret_cast<I>(y);
    const I r = join_halves(pick(low_half(m), low_half(xi), low_half(yi)),
                            pick(high_half(m), high_half(xi), high_half(yi)));
    return reinterpret_cast<V>(r);
  } else {
    return m ? x : y;
  }
}

/// max(a, b) as a < b ? b : a, and |x| as x < 0 ? -x : x, lane by lane.
template <class V>
[[gnu::always_inline]] inline V lane_maximum(V a, V b) { return select(lt(a, b), b, a); }
template <class V>
[[gnu::always_inline]] inline V lane_abs(V x) { return select(lt(x, V{}), -x, x); }

}  // namespace
}  // namespace rendezvous::fast
