#include "rendezvous/sensing/bearing_rate_estimator.hpp"

#include <cmath>
#include <numbers>

#include "rendezvous/error.hpp"

namespace rendezvous {

BearingRateEstimator::BearingRateEstimator(double period, double cutoff_hz)
    : period_(period), cutoff_hz_(cutoff_hz) {
  require(std::isfinite(period) && period > 0.0, "BearingRateEstimator: period must be > 0, got ",
          period);
  require(std::isfinite(cutoff_hz) && cutoff_hz >= 0.0,
          "BearingRateEstimator: cutoff_hz must be >= 0, got ", cutoff_hz);
  a_ = cutoff_hz == 0.0 ? 1.0 : period / (period + 1.0 / (2.0 * std::numbers::pi * cutoff_hz));
}

const Eigen::VectorXd& BearingRateEstimator::update(BearingRateState& state,
                                                    const Eigen::Ref<const Eigen::VectorXd>& g) const {
  if (state.gd.size() != g.size()) state.gd = Eigen::VectorXd::Zero(g.size());
  if (g.squaredNorm() == 0.0) {  // no bearing: reset
    state.has_prev = false;
    state.gd.setZero();
    return state.gd;
  }
  if (!state.has_prev) {
    state.gd.setZero();
  } else {
    const Eigen::VectorXd raw = (g - state.g_prev) / period_;
    state.gd += a_ * (raw - state.gd);
  }
  state.g_prev = g;
  state.has_prev = true;
  return state.gd;
}

}  // namespace rendezvous
