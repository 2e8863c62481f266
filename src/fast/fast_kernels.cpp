#include "fast_kernels.hpp"
#include "isa.hpp"
#include "lane_kernel.hpp"

#include "law_terms.hpp"
#include "sincos_poly.hpp"

#include <algorithm>
#include <limits>

namespace rendezvous::fast {

namespace kernel_isa_base {
void compute_edges(ModelKind kind, Soa& s, int e0, int e1, bool decide, bool cross);
bool node_pass(ModelKind kind, Soa& s, int a, int b, int stage, const StageCoef& c, double eb);
}  // namespace kernel_isa_base
namespace kernel_isa_v3 {
void compute_edges(ModelKind kind, Soa& s, int e0, int e1, bool decide, bool cross);
bool node_pass(ModelKind kind, Soa& s, int a, int b, int stage, const StageCoef& c, double eb);
}  // namespace kernel_isa_v3
namespace kernel_isa_avx512 {
void compute_edges(ModelKind kind, Soa& s, int e0, int e1, bool decide, bool cross);
bool node_pass(ModelKind kind, Soa& s, int a, int b, int stage, const StageCoef& c, double eb);
}  // namespace kernel_isa_avx512

// Soa::isa, resolved by the engine (isa_supported, or lane_isa_resolve of
// FastOptions::lane_isa): 2 exists only with RENDEZVOUS_FAST_AVX512, 1 only with
// RENDEZVOUS_FAST_V3. Every build gives the same bits.
#if defined(RENDEZVOUS_FAST_AVX512)
#define RDV_PICK_AVX512(call) \
  case 2:                     \
    return kernel_isa_avx512::call;
#else
#define RDV_PICK_AVX512(call)
#endif
#if defined(RENDEZVOUS_FAST_V3)
#define RDV_PICK_V3(call) \
  case 1:                 \
    return kernel_isa_v3::call;
#else
#define RDV_PICK_V3(call)
#endif
#define RDV_PICK(call)                     \
  switch (s.isa) {                         \
    RDV_PICK_AVX512(call)                  \
    RDV_PICK_V3(call)                      \
    default: return kernel_isa_base::call; \
  }

void compute_edges(ModelKind kind, Soa& s, int e0, int e1, bool decide, bool cross) {
  RDV_PICK(compute_edges(kind, s, e0, e1, decide, cross));
}

void add_cross_terms(Soa& s, const CrossTerm* first, const CrossTerm* last) {
  const int KS = 2 * s.D;
  for (const CrossTerm* t = first; t != last; ++t) {
    double* x = s.sum_at(t->robot);
    const double* g = &s.eg[static_cast<std::size_t>(t->slot >> 1) * KS];
    // the lane kernel's mul_add(+-1, g, x), as an exact-then-rounded sum or difference
    if (t->slot & 1)
      for (int c = 0; c < KS; ++c) x[c] = x[c] - g[c];
    else
      for (int c = 0; c < KS; ++c) x[c] = x[c] + g[c];
    if (s.zero_force) s.nact[t->robot] += s.mode[s.cross0 + (t->slot >> 1)] & 1;
  }
}

bool node_pass(ModelKind kind, Soa& s, int a, int b, int stage, const StageCoef& c, double eb) {
  RDV_PICK(node_pass(kind, s, a, b, stage, c, eb));
}
#undef RDV_PICK
#undef RDV_PICK_V3
#undef RDV_PICK_AVX512

std::size_t Soa::bytes() const {
  std::size_t b = 0;
  b += node.capacity() * sizeof(double);
  for (const auto* v : {&y,   &yn,    &ys0,   &ys1,  &acc,   &trig,   &base,   &m,    &I, &l,  &kc,
                        &gam, &inv_m, &inv_I, &peak, &thmax, &peak_v, &peak_w, &tau2, &w, &eg, &eb_of})
    b += v->capacity() * sizeof(double);
  b += (ei.capacity() + ej.capacity() + nact.capacity()) * sizeof(int);
  b += mode.capacity();
  return b;
}

bool state_ok(const Soa& s, int S, int i) {
  for (int c = 0; c < S; ++c)
    if (!(std::abs(s.yn[c * s.R + i]) <= s.bound)) return false;
  return true;
}

void kinematics_one(ModelKind kind, const Soa& s, int i, double* q) {
  const int R = s.R;
  if (kind == ModelKind::kUnicycle) {
    double sn, cs;
    sincos_poly(s.y[2 * R + i], sn, cs);
    q[0] = s.y[i] + s.l[i] * cs;
    q[1] = s.y[R + i] + s.l[i] * sn;
  } else {
    for (int c = 0; c < s.D; ++c) q[c] = s.y[c * R + i];
  }
}

void kinematics_all(ModelKind kind, Soa& s, int a, int b) {
  const int R = s.R;
  for (int i = a; i < b; ++i) {
    if (kind == ModelKind::kUnicycle) {
      const double x[5] = {s.y[i], s.y[R + i], s.y[2 * R + i], s.y[3 * R + i], s.y[4 * R + i]};
      double sn, cs;
      sincos_poly(x[2], sn, cs);
      s.trig[i] = s.base[i] = sn;
      s.trig[R + i] = s.base[R + i] = cs;
      law::unicycle_kinematics(x, sn, cs, s.l[i], s.kin_at(i));
    } else {
      for (int c = 0; c < s.D; ++c) {
        s.kin_at(i)[c] = s.y[c * R + i];
        s.kin_at(i)[s.D + c] = s.y[(s.D + c) * R + i];
      }
    }
  }
}

void track_all(ModelKind kind, Soa& s, int a, int b) {
  const int R = s.R;
  const int np = num_model_theta(kind) > 0 ? num_model_theta(kind) : 2;
  const int th = num_states(kind);  // theta_hat follows the physical state
  for (int i = a; i < b; ++i) {
    double sp = 0.0;
    for (int c = 0; c < s.D; ++c) {
      const double v = s.kin_at(i)[s.D + c];
      sp += v * v;
    }
    s.peak[i] = std::max(s.peak[i], sp);
    double t2 = 0.0;
    for (int c = th; c < th + np; ++c) t2 += s.y[c * R + i] * s.y[c * R + i];
    s.thmax[i] = std::max(s.thmax[i], t2);
    if (kind == ModelKind::kUnicycle) {
      s.peak_v[i] = std::max(s.peak_v[i], std::abs(s.y[3 * R + i]));
      s.peak_w[i] = std::max(s.peak_w[i], std::abs(s.y[4 * R + i]));
    }
  }
}

double team_spread(const std::vector<double>& q, int n, int d) {
  auto dist = [&](int i, int j) {
    double d2 = 0.0;
    for (int c = 0; c < d; ++c) {
      const double dd = q[c * n + i] - q[c * n + j];
      d2 += dd * dd;
    }
    return std::sqrt(d2);
  };
  std::vector<int> pts;
  if (n <= 4096) {
    pts.resize(n);
    for (int i = 0; i < n; ++i) pts[i] = i;
  } else if (d == 2) {
    // The diameter is attained between convex-hull vertices (Andrew's monotone chain).
    std::vector<int> idx(n);
    for (int i = 0; i < n; ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(),
              [&](int a, int b) { return q[a] != q[b] ? q[a] < q[b] : q[n + a] < q[n + b]; });
    auto cross = [&](int o, int a, int b) {
      return (q[a] - q[o]) * (q[n + b] - q[n + o]) - (q[n + a] - q[n + o]) * (q[b] - q[o]);
    };
    std::vector<int> h(2 * n);
    int k = 0;
    for (int i = 0; i < n; ++i) {
      while (k >= 2 && cross(h[k - 2], h[k - 1], idx[i]) <= 0) --k;
      h[k++] = idx[i];
    }
    for (int i = n - 2, lo = k + 1; i >= 0; --i) {
      while (k >= lo && cross(h[k - 2], h[k - 1], idx[i]) <= 0) --k;
      h[k++] = idx[i];
    }
    pts.assign(h.begin(), h.begin() + std::max(1, k - 1));
  } else {
    // 3-D: exact diameter by pruned pair search. With c the centroid and
    // r_i = |q_i - c|, |q_i - q_j| <= r_i + r_j, so once r_a + r_b cannot beat the
    // best distance found, no later pair can. Points are visited by decreasing r.
    std::vector<double> centre(d, 0.0), r(n);
    for (int c = 0; c < d; ++c) {
      for (int i = 0; i < n; ++i) centre[c] += q[c * n + i];
      centre[c] /= n;
    }
    for (int i = 0; i < n; ++i) {
      double r2 = 0.0;
      for (int c = 0; c < d; ++c) r2 += (q[c * n + i] - centre[c]) * (q[c * n + i] - centre[c]);
      r[i] = std::sqrt(r2);
    }
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return r[a] != r[b] ? r[a] > r[b] : a < b; });
    double best = 0.0;
    for (int a = 0; a < n && r[order[a]] + r[order[0]] > best; ++a)
      for (int b = a + 1; b < n && r[order[a]] + r[order[b]] > best; ++b)
        best = std::max(best, dist(order[a], order[b]));
    return best;
  }
  double best = 0.0;
  for (std::size_t a = 0; a < pts.size(); ++a)
    for (std::size_t b = a + 1; b < pts.size(); ++b) best = std::max(best, dist(pts[a], pts[b]));
  return best;
}

}  // namespace rendezvous::fast
