#pragma once

#include <deque>
#include <optional>

#include <Eigen/Dense>

namespace rendezvous {

/// One sample of one directed measurement i -> j as the sensor took it.
struct BearingSample {
  double t = 0.0;      ///< time the sample was taken [s]
  bool valid = false;  ///< false: nothing was seen (out of range or field of view)
  Eigen::VectorXd g;   ///< measured bearing (zero when the neighbour is within delta)
  Eigen::VectorXd gd;  ///< exact bearing rate at sample time (used when the rate is exact)
};

/// A fixed delay of `delay_samples` sensor samples: the latency of a camera
/// pipeline. push() takes the newest sample and returns the one taken exactly
/// delay_samples samples earlier, or nothing while the pipeline is still filling
/// (the first delay_samples samples). delay_samples = 0 passes samples through.
class MeasurementBuffer {
 public:
  /// Throws InvalidArgument when delay_samples < 0.
  explicit MeasurementBuffer(int delay_samples = 0);

  int delay_samples() const { return delay_; }
  std::optional<BearingSample> push(BearingSample sample);

 private:
  int delay_;
  std::deque<BearingSample> queue_;
};

/// Latency [s] as a whole number of sensor periods. Throws InvalidArgument, with
/// both values in the message, when latency is negative or not an integer multiple
/// of period (relative tolerance 1e-9; no silent rounding).
int latency_in_samples(double latency_s, double period_s);

}  // namespace rendezvous
