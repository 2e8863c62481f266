#pragma once

// The sampled bearing sensor of the optimised velocity path (private header): the
// reference's SensorPipeline (src/sim/sensor_pipeline.cpp, docs/realism.md) for planar
// teams, structure-of-arrays over every directed measurement i -> j of every team and
// allocation-free per sample.

#include <cstdint>
#include <vector>

#include "rendezvous/fast/fast_problem.hpp"
#include "rendezvous/sensing/bearing_noise.hpp"

namespace rendezvous::fast {

/// Every team's directed measurements ("channels"), robot by robot and each robot's
/// neighbours by increasing index (SensingGraph::neighbours), with per channel the last
/// delivered (g_ij, gd_ij) held between samples (zero-order hold). One sample, per
/// channel, in the reference's order: the practical bearing (22) of the true head
/// points (zero while the edge is within delta) -> heading bias b_i -> angular noise
/// (perturb_bearing) -> latency of whole samples -> dropout (hold or absent) -> bearing
/// rate, exact or estimated (BearingRateEstimator). The random draws come from the
/// reference's streams (NoiseStream seeded by derive_seed(seed, kind, i, j)), in the
/// same order, so equal inputs give the reference's measurements bit for bit
/// (tests/fast/velocity_path_sensor_test.cpp). With a range or field-of-view limit a
/// neighbour out of sight gives nothing, and each sample counts the components of the
/// sensed graph as the reference does.
class SampledBearings {
 public:
  using Settings = FastSensor;
  /// One team's graph: neighbour lists (robot i's channels, in order) and the edge and
  /// weight of each.
  struct TeamGraph {
    std::vector<int> offset;  ///< size n + 1: robot i's channels are [offset[i], offset[i+1])
    std::vector<int> j, edge;
    std::vector<double> a_ij;
  };

  SampledBearings() = default;
  /// seeds: realism.seed of each team.
  SampledBearings(const TeamGraph& graph, int n, const Settings& settings,
                  const std::vector<std::uint64_t>& seeds);

  int channels_per_team() const { return C_; }
  /// Takes team k's sample from its robots' head points q and velocities qd (2 x n,
  /// component-major: q[0][r], q[1][r]), headings phi and edge modes (1 = |q_i - q_j| >
  /// delta). Returns the connected components of the sensed graph (edges seen by an end
  /// or closed), 1 without range and field-of-view limits (SensorSampleReport).
  int sample(int team, const double* const q[2], const double* const qd[2], const double* heading,
             const char* modes);

  /// The held measurement of channel c of team k (component 0 or 1).
  double g(int team, int c, int comp) const { return g_[comp][team * C_ + c]; }
  double gd(int team, int c, int comp) const { return gd_[comp][team * C_ + c]; }
  /// Robot i's bias b_i of team k [rad].
  double bias(int team, int i) const { return bias_[team * n_ + i]; }

 private:
  TeamGraph graph_;
  Settings s_;
  int n_ = 0, C_ = 0, L_ = 0;
  double sigma_rad_ = 0.0, a_ = 1.0;
  std::vector<double> bias_, bias_c_, bias_s_;  // per global robot: b_i, cos b_i, sin b_i
  std::vector<NoiseStream> noise_, drop_;       // per global channel (empty when unused)
  // Held (delivered) measurement and the rate estimator's state, per global channel.
  std::vector<double> g_[2], gd_[2], est_prev_[2], est_gd_[2];
  std::vector<char> has_prev_;
  // Latency: per channel a ring of L samples (g, gd) and its fill count.
  std::vector<double> ring_g_[2], ring_gd_[2];
  std::vector<char> ring_valid_;
  std::vector<int> ring_pos_, ring_fill_;
  // Range and field of view.
  bool limited_ = false;
  double half_fov_rad_ = 0.0;
  std::vector<char> seen_;  // per team edge, this sample
  std::vector<int> parent_;
};

}  // namespace rendezvous::fast
