#include "rendezvous/sensing/measurement_buffer.hpp"

#include <algorithm>
#include <cmath>

#include "rendezvous/error.hpp"

namespace rendezvous {

MeasurementBuffer::MeasurementBuffer(int delay_samples) : delay_(delay_samples) {
  require(delay_samples >= 0, "MeasurementBuffer: delay must be >= 0 samples, got ", delay_samples);
}

std::optional<BearingSample> MeasurementBuffer::push(BearingSample sample) {
  if (delay_ == 0) return sample;
  queue_.push_back(std::move(sample));
  if (static_cast<int>(queue_.size()) <= delay_) return std::nullopt;
  BearingSample out = std::move(queue_.front());
  queue_.pop_front();
  return out;
}

int latency_in_samples(double latency_s, double period_s) {
  require(std::isfinite(latency_s) && latency_s >= 0.0, "realism.sensing.latency_s: must be >= 0, got ",
          latency_s);
  require(std::isfinite(period_s) && period_s > 0.0,
          "realism.sensing: the sensor period must be > 0, got ", period_s);
  const double k = latency_s / period_s;
  const double r = std::round(k);
  require(std::abs(k - r) <= 1e-9 * std::max(1.0, k), "realism.sensing.latency_s: ", latency_s,
          " s is not a whole number of sensor periods (", period_s,
          " s, i.e. 1 / sample_rate_hz or the integrator step); use a multiple such as ", r * period_s,
          " s");
  return static_cast<int>(r);
}

}  // namespace rendezvous
