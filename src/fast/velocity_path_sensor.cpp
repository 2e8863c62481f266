#include "velocity_path_sensor.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "rendezvous/error.hpp"

namespace rendezvous::fast {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// The reference's stream kinds (src/sim/sensor_pipeline.cpp).
enum StreamKind : std::uint64_t { kBiasStream = 1, kNoiseStream = 2, kDropStream = 3 };

}  // namespace

SampledBearings::SampledBearings(const TeamGraph& graph, int n, const Settings& settings,
                                 const std::vector<std::uint64_t>& seeds)
    : graph_(graph), s_(settings), n_(n) {
  require(static_cast<int>(graph.offset.size()) == n + 1, "SampledBearings: bad graph");
  require(s_.period > 0.0 && s_.latency_samples >= 0, "SampledBearings: bad settings");
  C_ = graph.offset[n];
  L_ = s_.latency_samples;
  const int T = static_cast<int>(seeds.size());
  const std::size_t NC = static_cast<std::size_t>(T) * C_;
  sigma_rad_ = s_.noise_std_deg * kDeg;
  // BearingRateEstimator's coefficient a.
  a_ = s_.rate_cutoff_hz == 0.0
           ? 1.0
           : s_.period / (s_.period + 1.0 / (2.0 * std::numbers::pi * s_.rate_cutoff_hz));
  bias_.assign(static_cast<std::size_t>(T) * n, 0.0);
  bias_c_.assign(bias_.size(), 1.0);
  bias_s_.assign(bias_.size(), 0.0);
  if (sigma_rad_ != 0.0) noise_.reserve(NC);
  if (s_.dropout_probability > 0.0) drop_.reserve(NC);
  for (int k = 0; k < T; ++k)
    for (int i = 0; i < n; ++i) {
      const std::size_t r = static_cast<std::size_t>(k) * n + i;
      if (s_.bias_std_deg != 0.0) {
        NoiseStream b(derive_seed(seeds[k], kBiasStream, static_cast<std::uint64_t>(i)));
        bias_[r] = s_.bias_std_deg * kDeg * b.normal();
        bias_c_[r] = std::cos(bias_[r]);  // rotate_bearing's
        bias_s_[r] = std::sin(bias_[r]);
      }
      for (int c = graph.offset[i]; c < graph.offset[i + 1]; ++c) {
        const auto ui = static_cast<std::uint64_t>(i), uj = static_cast<std::uint64_t>(graph.j[c]);
        if (sigma_rad_ != 0.0) noise_.emplace_back(derive_seed(seeds[k], kNoiseStream, ui, uj));
        if (s_.dropout_probability > 0.0) drop_.emplace_back(derive_seed(seeds[k], kDropStream, ui, uj));
      }
    }
  for (int comp = 0; comp < 2; ++comp) {
    g_[comp].assign(NC, 0.0);
    gd_[comp].assign(NC, 0.0);
    est_prev_[comp].assign(NC, 0.0);
    est_gd_[comp].assign(NC, 0.0);
    ring_g_[comp].assign(NC * static_cast<std::size_t>(L_), 0.0);
    ring_gd_[comp].assign(NC * static_cast<std::size_t>(L_), 0.0);
  }
  has_prev_.assign(NC, 0);
  ring_valid_.assign(NC * static_cast<std::size_t>(L_), 0);
  limited_ = std::isfinite(s_.range) || s_.fov_deg < 360.0;  // SensingRealism::limits_graph
  half_fov_rad_ = 0.5 * s_.fov_deg * kDeg;
  int edges = 0;
  for (int e : graph.edge) edges = std::max(edges, e + 1);
  seen_.assign(edges, 0);
  parent_.resize(n);
  ring_pos_.assign(NC, 0);
  ring_fill_.assign(NC, 0);
}

int SampledBearings::sample(int team, const double* const q[2], const double* const qd[2],
                            const double* heading, const char* modes) {
  const bool estimated = s_.estimated_rate;
  const double p_drop = s_.dropout_probability;
  std::fill(seen_.begin(), seen_.end(), 0);
  for (int i = 0; i < n_; ++i) {
    const std::size_t r = static_cast<std::size_t>(team) * n_ + i;
    for (int cl = graph_.offset[i]; cl < graph_.offset[i + 1]; ++cl) {
      const std::size_t c = static_cast<std::size_t>(team) * C_ + cl;
      const int j = graph_.j[cl];
      // 1. What the camera sees now (SensorPipeline::sample, step 1).
      double g0 = 0.0, g1 = 0.0, gd0 = 0.0, gd1 = 0.0;
      const double d0 = q[0][j] - q[0][i], d1 = q[1][j] - q[1][i];
      const double dist = std::sqrt(d0 * d0 + d1 * d1);
      bool visible = dist <= s_.range;
      if (visible && half_fov_rad_ < std::numbers::pi && dist > 0.0) {
        const double body = std::remainder(std::atan2(d1, d0) - heading[i], 2.0 * std::numbers::pi);
        visible = std::abs(body) <= half_fov_rad_;
      }
      if (visible) seen_[graph_.edge[cl]] = 1;
      if (visible && modes[graph_.edge[cl]] && dist > 0.0) {
        g0 = d0 / dist;  // (22)
        g1 = d1 / dist;
        const double r0 = qd[0][j] - qd[0][i], r1 = qd[1][j] - qd[1][i];
        const double dot = g0 * r0 + g1 * r1;
        gd0 = (r0 - g0 * dot) / dist;  // NOTES item 3
        gd1 = (r1 - g1 * dot) / dist;
        if (bias_[r] != 0.0) {  // rotate_bearing(g, b_i), rotate_bearing(gd, b_i)
          const double cb = bias_c_[r], sb = bias_s_[r];
          const double h0 = cb * g0 - sb * g1, h1 = sb * g0 + cb * g1;
          const double e0 = cb * gd0 - sb * gd1, e1 = sb * gd0 + cb * gd1;
          g0 = h0, g1 = h1, gd0 = e0, gd1 = e1;
        }
        if (sigma_rad_ != 0.0 && g0 * g0 + g1 * g1 != 0.0) {  // perturb_bearing in 2-D
          NoiseStream& ns = noise_[c];
          double w0 = sigma_rad_ * ns.normal();
          double w1 = sigma_rad_ * ns.normal();
          const double gw = g0 * w0 + g1 * w1;
          w0 -= g0 * gw;  // tangent part at g
          w1 -= g1 * gw;
          const double a = std::sqrt(w0 * w0 + w1 * w1);
          if (a != 0.0) {
            const double ca = std::cos(a), sa = std::sin(a) / a;
            const double o0 = ca * g0 + sa * w0, o1 = ca * g1 + sa * w1;
            const double norm = std::sqrt(o0 * o0 + o1 * o1);
            g0 = o0 / norm;
            g1 = o1 / norm;
          }
        }
      }
      // 2. Latency (MeasurementBuffer): the sample taken L samples ago, none while filling.
      bool got = visible;  // delivered and valid
      if (L_ > 0) {
        const std::size_t slot = c * static_cast<std::size_t>(L_) + ring_pos_[c];
        const bool filled = ring_fill_[c] == L_;
        got = filled && ring_valid_[slot];
        const double o[4] = {ring_g_[0][slot], ring_g_[1][slot], ring_gd_[0][slot], ring_gd_[1][slot]};
        ring_g_[0][slot] = g0, ring_g_[1][slot] = g1, ring_gd_[0][slot] = gd0, ring_gd_[1][slot] = gd1;
        ring_valid_[slot] = visible;
        g0 = o[0], g1 = o[1], gd0 = o[2], gd1 = o[3];
        ring_pos_[c] = (ring_pos_[c] + 1) % L_;
        if (!filled) ++ring_fill_[c];
      }
      // 3. Dropout on delivery.
      const bool dropped = p_drop > 0.0 && drop_[c].uniform() < p_drop;
      if (dropped && s_.dropout_hold) continue;  // the held (g, gd) stays
      if (!got || dropped) g0 = g1 = gd0 = gd1 = 0.0;
      // 4. Bearing rate.
      g_[0][c] = g0;
      g_[1][c] = g1;
      if (!estimated) {
        gd_[0][c] = gd0;
        gd_[1][c] = gd1;
        continue;
      }
      // BearingRateEstimator::update: a zero bearing resets; the first gives 0.
      if (g0 * g0 + g1 * g1 == 0.0) {
        has_prev_[c] = 0;
        est_gd_[0][c] = est_gd_[1][c] = 0.0;
      } else {
        if (!has_prev_[c]) {
          est_gd_[0][c] = est_gd_[1][c] = 0.0;
        } else {
          const double raw0 = (g0 - est_prev_[0][c]) / s_.period;
          const double raw1 = (g1 - est_prev_[1][c]) / s_.period;
          est_gd_[0][c] += a_ * (raw0 - est_gd_[0][c]);
          est_gd_[1][c] += a_ * (raw1 - est_gd_[1][c]);
        }
        est_prev_[0][c] = g0;
        est_prev_[1][c] = g1;
        has_prev_[c] = 1;
      }
      gd_[0][c] = est_gd_[0][c];
      gd_[1][c] = est_gd_[1][c];
    }
  }
  if (!limited_) return 1;
  // Connectivity of the sensed graph (union-find, as SensorPipeline::sample).
  for (int i = 0; i < n_; ++i) parent_[i] = i;
  auto find = [&](int a) {
    while (parent_[a] != a) a = parent_[a] = parent_[parent_[a]];
    return a;
  };
  int components = n_;
  for (int i = 0; i < n_; ++i)
    for (int cl = graph_.offset[i]; cl < graph_.offset[i + 1]; ++cl) {
      const int j = graph_.j[cl], e = graph_.edge[cl];
      if (j < i || (!seen_[e] && modes[e])) continue;  // each edge once, from its lower end
      const int a = find(i), b = find(j);
      if (a != b) {
        parent_[a] = b;
        --components;
      }
    }
  return components;
}

}  // namespace rendezvous::fast
