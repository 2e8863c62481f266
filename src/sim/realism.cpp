#include "rendezvous/sim/realism.hpp"

#include <cmath>

namespace rendezvous {

bool SensingRealism::active() const {
  return noise_std_deg != 0.0 || bias_std_deg != 0.0 || rate != BearingRateSource::kExact ||
         sample_rate_hz != 0.0 || latency_s != 0.0 || dropout_probability != 0.0 || limits_graph();
}

bool SensingRealism::limits_graph() const { return std::isfinite(range) || fov_deg < 360.0; }

bool ActuationRealism::active() const {
  return command != CommandPath::kForce || std::isfinite(max_force) || std::isfinite(max_torque) ||
         std::isfinite(max_speed) || std::isfinite(max_turn_rate);
}

bool PlantMismatch::active() const {
  return linear_friction != 0.0 || angular_friction != 0.0 || linear_offset != 0.0 ||
         angular_offset != 0.0 || mass_scale != 1.0;
}

}  // namespace rendezvous
