#include "rendezvous/sim/sensor_pipeline.hpp"

#include <cmath>
#include <numbers>

#include "rendezvous/error.hpp"

namespace rendezvous {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
enum StreamKind : std::uint64_t { kBiasStream = 1, kNoiseStream = 2, kDropStream = 3 };

double wrap_angle(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

}  // namespace

SensorPipeline::SensorPipeline(const SensingGraph& graph, const SensingRealism& settings, double period,
                               std::uint64_t seed, int dim)
    : graph_(graph),
      settings_(settings),
      period_(period),
      latency_samples_(latency_in_samples(settings.latency_s, period)),
      dim_(dim),
      sigma_rad_(settings.noise_std_deg * kDeg),
      half_fov_rad_(0.5 * settings.fov_deg * kDeg),
      estimator_(period, settings.rate_cutoff_hz) {
  const int n = graph.num_nodes();
  bias_.resize(n);
  channels_.resize(n);
  for (int i = 0; i < n; ++i) {
    NoiseStream b(derive_seed(seed, kBiasStream, static_cast<std::uint64_t>(i)));
    bias_[i] = settings.bias_std_deg == 0.0 ? 0.0 : settings.bias_std_deg * kDeg * b.normal();
    for (const Neighbour& nb : graph.neighbours(i)) {
      Channel c;
      c.j = nb.j;
      c.edge = nb.edge;
      c.a_ij = nb.a_ij;
      const auto ui = static_cast<std::uint64_t>(i), uj = static_cast<std::uint64_t>(nb.j);
      c.noise = NoiseStream(derive_seed(seed, kNoiseStream, ui, uj));
      c.drop = NoiseStream(derive_seed(seed, kDropStream, ui, uj));
      c.buffer = MeasurementBuffer(latency_samples_);
      c.g_last = Eigen::VectorXd::Zero(dim);
      c.gd_last = Eigen::VectorXd::Zero(dim);
      channels_[i].push_back(std::move(c));
    }
  }
  seen_.assign(graph.num_edges(), 0);
  parent_.resize(n);
}

SensorSampleReport SensorPipeline::sample(double t, const SensorWorld& world,
                                          std::vector<std::vector<NeighbourMeasurement>>& meas) {
  const int n = graph_.num_nodes();
  const bool limited = settings_.limits_graph();
  const bool estimated = settings_.rate == BearingRateSource::kEstimated;
  std::fill(seen_.begin(), seen_.end(), 0);
  for (int i = 0; i < n; ++i) {
    for (std::size_t k = 0; k < channels_[i].size(); ++k) {
      Channel& c = channels_[i][k];
      // 1. What the camera sees now.
      BearingSample s;
      s.t = t;
      s.g = Eigen::VectorXd::Zero(dim_);
      s.gd = Eigen::VectorXd::Zero(dim_);
      const Eigen::VectorXd diff = world.q[c.j] - world.q[i];
      const double dist = diff.norm();
      bool visible = dist <= settings_.range;
      if (visible && half_fov_rad_ < std::numbers::pi && dist > 0.0) {
        const double body = wrap_angle(std::atan2(diff[1], diff[0]) - world.heading[i]);
        visible = std::abs(body) <= half_fov_rad_;
      }
      s.valid = visible;
      if (visible) seen_[c.edge] = 1;
      if (visible && world.edge_active[c.edge] && dist > 0.0) {
        const Eigen::VectorXd g = diff / dist;  // (22)
        const Eigen::VectorXd rel = world.qd[c.j] - world.qd[i];
        const Eigen::VectorXd gd = (rel - g * g.dot(rel)) / dist;
        s.g = perturb_bearing(rotate_bearing(g, bias_[i]), sigma_rad_, c.noise);
        s.gd = rotate_bearing(gd, bias_[i]);
      }
      // 2. Latency, then 3. dropout on delivery.
      std::optional<BearingSample> got = c.buffer.push(std::move(s));
      const bool dropped =
          settings_.dropout_probability > 0.0 && c.drop.uniform() < settings_.dropout_probability;
      NeighbourMeasurement& m = meas[i][k];
      m.a_ij = c.a_ij;
      if (dropped && settings_.dropout == DropoutPolicy::kHold) {
        m.g_ij = c.g_last;
        m.gd_ij = c.gd_last;
        continue;
      }
      if (!got || !got->valid || dropped) {  // nothing received: absent
        got.emplace();
        got->g = Eigen::VectorXd::Zero(dim_);
        got->gd = Eigen::VectorXd::Zero(dim_);
      }
      // 4. Bearing rate.
      c.g_last = got->g;
      c.gd_last = estimated ? estimator_.update(c.rate, got->g) : got->gd;
      m.g_ij = c.g_last;
      m.gd_ij = c.gd_last;
    }
  }
  SensorSampleReport report;
  if (!limited) return report;
  // Connectivity of the sensed graph (union-find).
  for (int i = 0; i < n; ++i) parent_[i] = i;
  auto find = [&](int a) {
    while (parent_[a] != a) a = parent_[a] = parent_[parent_[a]];
    return a;
  };
  int components = n;
  const auto& edges = graph_.edges();
  for (std::size_t e = 0; e < edges.size(); ++e) {
    if (!seen_[e] && world.edge_active[e]) continue;
    const int a = find(edges[e].i), b = find(edges[e].j);
    if (a != b) {
      parent_[a] = b;
      --components;
    }
  }
  report.components = components;
  return report;
}

}  // namespace rendezvous
