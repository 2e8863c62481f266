#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "rendezvous/control/neighbour_measurement.hpp"
#include "rendezvous/graph/sensing_graph.hpp"
#include "rendezvous/sensing/bearing_noise.hpp"
#include "rendezvous/sensing/bearing_rate_estimator.hpp"
#include "rendezvous/sensing/measurement_buffer.hpp"
#include "rendezvous/sim/realism.hpp"

namespace rendezvous {

/// The world at one sensor sample time, as only the simulator knows it.
struct SensorWorld {
  const std::vector<Eigen::VectorXd>& q;   ///< generalized positions (head points)
  const std::vector<Eigen::VectorXd>& qd;  ///< generalized velocities
  const std::vector<double>& heading;      ///< phi_i, NaN when the model has none
  const std::vector<char>&
      edge_active;  ///< per edge: |q_i - q_j| > delta (the practical bearing (22) is non-zero)
};

/// What one sample found out about the sensed graph.
struct SensorSampleReport {
  /// Connected components of the graph of edges that are sensed by at least one
  /// end (in range and field of view) or closed (within delta). 1 when the
  /// settings limit neither range nor field of view.
  int components = 1;
};

/// The camera side of every robot (docs/realism.md): per directed measurement
/// i -> j, at each sample: true bearing -> range / field-of-view check -> heading
/// bias -> angular noise -> fixed latency -> dropout (hold or absent) -> bearing
/// rate (exact at the sample time, or estimated from the received bearings).
/// Every random number comes from a stream seeded by (seed, kind, i, j), so a run
/// is deterministic and one robot's noise does not depend on another's.
///
/// The controller then receives, exactly as in the ideal loop, only
/// NeighbourMeasurement{a_ij, g_ij, gd_ij} per neighbour (Problem 1).
class SensorPipeline {
 public:
  /// period: time between samples [s]; latency must be a whole number of periods.
  /// Throws InvalidArgument on bad settings.
  SensorPipeline(const SensingGraph& graph, const SensingRealism& settings, double period,
                 std::uint64_t seed, int dim);

  double period() const { return period_; }
  int latency_samples() const { return latency_samples_; }
  /// The constant heading misalignment b_i of robot i [rad].
  double bias(int i) const { return bias_[i]; }

  /// Takes the sample at time t and writes what every robot has received into
  /// meas[i][k] (k in the order of graph.neighbours(i)); meas must be sized.
  SensorSampleReport sample(double t, const SensorWorld& world,
                            std::vector<std::vector<NeighbourMeasurement>>& meas);

 private:
  struct Channel {  // one directed measurement i -> j
    int j = 0;
    int edge = 0;
    double a_ij = 0.0;
    NoiseStream noise;
    NoiseStream drop;
    MeasurementBuffer buffer;
    BearingRateState rate;
    Eigen::VectorXd g_last, gd_last;  // last delivered
  };

  const SensingGraph& graph_;
  SensingRealism settings_;
  double period_;
  int latency_samples_;
  int dim_;
  double sigma_rad_;
  double half_fov_rad_;
  BearingRateEstimator estimator_;
  std::vector<double> bias_;
  std::vector<std::vector<Channel>> channels_;
  std::vector<char> seen_;  // per edge, this sample
  std::vector<int> parent_;
};

}  // namespace rendezvous
