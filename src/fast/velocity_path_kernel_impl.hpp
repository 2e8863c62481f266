// The velocity path kernels' bodies (private, included once per instruction set by
// velocity_path_kernel_base.cpp, velocity_path_kernel_v3.cpp and
// velocity_path_kernel_avx512.cpp, with RDV_KERNEL_NS naming the namespace and
// RDV_KERNEL_WIDTH the doubles per vector; velocity_path_kernel.cpp picks one at run
// time). Internal linkage, for the reason given in lane_kernel.hpp.

#include <type_traits>

#include "law_terms.hpp"
#include "sincos_poly.hpp"
#include "velocity_path_kernel.hpp"

namespace rendezvous::fast::RDV_KERNEL_NS {
namespace {

#pragma GCC diagnostic ignored "-Wpsabi"

// 4 doubles per vector (two SSE2 operations on baseline x86-64, one AVX2 operation in
// the x86-64-v3 build) or 8 (one AVX-512F operation), the 8-wide build finishing a
// range with one vector of 4 where it holds 4 robots more than a multiple of 8. Lanes
// never interact and every lane does the same operations at either width, so a
// robot's result depends neither on the robots beside it nor on the build.
using V4 = double __attribute__((vector_size(32)));
using V8 = double __attribute__((vector_size(64)));
constexpr int kW = RDV_KERNEL_WIDTH;
static_assert(kW == 4 || kW == 8);
using VW = std::conditional_t<kW == 8, V8, V4>;

#define RDV_INLINE [[gnu::always_inline]] inline

template <class V>
RDV_INLINE V ld(const double* p) {
  V v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
template <class V>
RDV_INLINE void st(double* p, V v) {
  __builtin_memcpy(p, &v, sizeof v);
}
template <class V>
RDV_INLINE V bc(double x) {
  return V{} + x;
}
/// std::clamp(x, -m, m) lane by lane.
template <class V>
RDV_INLINE V clamp(V x, double m) {
  const V hi = bc<V>(m), lo = bc<V>(-m);
  const V y = x < lo ? lo : x;
  return hi < y ? hi : y;
}

/// Robots [b, e) (e - b a multiple of 4) by `body<V>(i)` on vectors of kW from i = b,
/// then, for kW = 8, one vector of 4 for what is left.
template <class Body>
RDV_INLINE void each(int b, int e, Body&& body) {
  int i = b;
  for (; i + kW <= e; i += kW) body(VW{}, i);
  if constexpr (kW == 8)
    if (i < e) body(V4{}, i);
}

void kinematics(const VelocityArrays& s, int b, int e) {
  each(b, e, [&](auto tag, int i) {
    using V = decltype(tag);
    V x[5], sn, cs, kin[4];
    for (int c = 0; c < 5; ++c) x[c] = ld<V>(s.x[c] + i);
    sincos_poly(x[2], sn, cs);
    law::unicycle_kinematics(x, sn, cs, ld<V>(s.l + i), kin);  // (11)-(12)
    st(s.sn + i, sn);
    st(s.cs + i, cs);
    st(s.q[0] + i, kin[0]);
    st(s.q[1] + i, kin[1]);
    st(s.qd[0] + i, kin[2]);
    st(s.qd[1] + i, kin[3]);
  });
}

void command(const VelocityArrays& s, int b, int e, double dt) {
  each(b, e, [&](auto tag, int i) {
    using V = decltype(tag);
    const V sn = ld<V>(s.sn + i), cs = ld<V>(s.cs + i), l = ld<V>(s.l + i);
    const V ev = ld<V>(s.eta[0] + i), ew = ld<V>(s.eta[1] + i);
    // Section V: the law runs on the robot's pose and the virtual velocity eta, so its
    // qd is (12) of eta.
    V qd0, qd1;
    law::unicycle_qd(sn, cs, ev, ew, l, qd0, qd1);
    const V r[2] = {ld<V>(s.r[0] + i), ld<V>(s.r[1] + i)};
    const V a[2] = {ld<V>(s.a[0] + i), ld<V>(s.a[1] + i)};
    // (21) through the shared law: with 1/m = 1 and l/I = l (inv_I = 1) its
    // accelerations are the input u = J^{-T} tau itself.
    V kx[7];
    law::unicycle_rhs(ev, ew, ld<V>(s.th[0] + i), ld<V>(s.th[1] + i), sn, cs, l, qd0, qd1, r, a,
                      ld<V>(s.keep + i), ld<V>(s.kc + i), ld<V>(s.gam + i), bc<V>(1.0), bc<V>(1.0), kx);
    // (10) on the virtual unicycle, one Euler step, then the hardware limits
    // (VirtualUnicycle::step).
    st(s.eta[0] + i, clamp(ev + dt * (kx[3] / ld<V>(s.mv + i)), s.max_speed));
    st(s.eta[1] + i, clamp(ew + dt * (kx[4] / ld<V>(s.Iv + i)), s.max_turn_rate));
    st(s.u[0] + i, kx[3]);
    st(s.u[1] + i, kx[4]);
    st(s.thd[0] + i, kx[5]);
    st(s.thd[1] + i, kx[6]);
  });
}

void apply_exact(const VelocityArrays& s, int b, int e) {
  each(b, e, [&](auto tag, int i) {
    using V = decltype(tag);
    st(s.x[3] + i, clamp(ld<V>(s.eta[0] + i), s.max_speed));
    st(s.x[4] + i, clamp(ld<V>(s.eta[1] + i), s.max_turn_rate));
  });
}

/// The robot's derivative (VelocityTrackingUnicycle::derivative): (9) and the lag.
template <class V>
RDV_INLINE void plant_rhs(const V* x, V sn, V cs, V tv, V tw, double tc, V* k) {
  k[0] = x[3] * cs;
  k[1] = x[3] * sn;
  k[2] = x[4];
  if (tc > 0.0) {
    k[3] = (tv - x[3]) / tc;
    k[4] = (tw - x[4]) / tc;
  } else {
    k[3] = k[4] = V{};
  }
}

template <int Stage, class V>
RDV_INLINE void rk4_all(const V* y0, V* acc, const V* k, double c, V* ys) {
  for (int n = 0; n < 7; ++n) ys[n] = law::rk4_stage<Stage>(y0[n], acc[n], k[n], c);
}

void plant_step(const VelocityArrays& s, int b, int e, double h) {
  const double tc = s.time_constant;
  const double c01 = 0.5 * h, c3 = h / 6.0;
  each(b, e, [&](auto tag, int i) {
    using V = decltype(tag);
    V y0[7], ys[7], acc[7], k[7];
    for (int c = 0; c < 5; ++c) y0[c] = ld<V>(s.x[c] + i);
    y0[5] = ld<V>(s.th[0] + i);
    y0[6] = ld<V>(s.th[1] + i);
    const V tv = clamp(ld<V>(s.eta[0] + i), s.max_speed),
            tw = clamp(ld<V>(s.eta[1] + i), s.max_turn_rate);
    k[5] = ld<V>(s.thd[0] + i);  // held over the step
    k[6] = ld<V>(s.thd[1] + i);
    const V bs = ld<V>(s.sn + i), bcs = ld<V>(s.cs + i);
    V sn = bs, cs = bcs;
    plant_rhs(y0, sn, cs, tv, tw, tc, k);
    rk4_all<0>(y0, acc, k, c01, ys);
    law::stage_trig(bs, bcs, bc<V>(c01) * k[2], ys[2], sn, cs);
    plant_rhs(ys, sn, cs, tv, tw, tc, k);
    rk4_all<1>(y0, acc, k, c01, ys);
    law::stage_trig(bs, bcs, bc<V>(c01) * k[2], ys[2], sn, cs);
    plant_rhs(ys, sn, cs, tv, tw, tc, k);
    rk4_all<2>(y0, acc, k, h, ys);
    law::stage_trig(bs, bcs, bc<V>(h) * k[2], ys[2], sn, cs);
    plant_rhs(ys, sn, cs, tv, tw, tc, k);
    rk4_all<3>(y0, acc, k, c3, ys);
    for (int c = 0; c < 5; ++c) st(s.x[c] + i, ys[c]);
    st(s.th[0] + i, ys[5]);
    st(s.th[1] + i, ys[6]);
    // kinematics() of the new state, while its values are in registers.
    V kin[4];
    sincos_poly(ys[2], sn, cs);
    law::unicycle_kinematics(ys, sn, cs, ld<V>(s.l + i), kin);  // (11)-(12)
    st(s.sn + i, sn);
    st(s.cs + i, cs);
    for (int c = 0; c < 2; ++c) {
      st(s.q[c] + i, kin[c]);
      st(s.qd[c] + i, kin[2 + c]);
    }
  });
}

#undef RDV_INLINE

}  // namespace

void velocity_kinematics(const VelocityArrays& s, int b, int e) { kinematics(s, b, e); }
void velocity_command(const VelocityArrays& s, int b, int e, double dt) { command(s, b, e, dt); }
void velocity_apply_exact(const VelocityArrays& s, int b, int e) { apply_exact(s, b, e); }
void velocity_plant_step(const VelocityArrays& s, int b, int e, double h) { plant_step(s, b, e, h); }

}  // namespace rendezvous::fast::RDV_KERNEL_NS
