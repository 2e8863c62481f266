#pragma once

#include <Eigen/Dense>

namespace rendezvous {

/// State of one bearing-rate estimate, owned by the caller (one per directed
/// measurement i -> j).
struct BearingRateState {
  Eigen::VectorXd g_prev;  ///< last bearing received
  Eigen::VectorXd gd;      ///< current filtered estimate
  bool has_prev = false;
};

/// gd_ij estimated from a robot's own sampled bearings, which is what a camera
/// gives (NOTES item 3, docs/realism.md):
///
///   raw_k = (g_k - g_{k-1}) / T_s                  backward difference
///   gd_k  = gd_{k-1} + a (raw_k - gd_{k-1}),  a = T_s / (T_s + 1 / (2 pi f_c))
///
/// a first-order low-pass (discretised RC filter) with cut-off f_c. f_c = 0 means
/// no filter (a = 1). The first sample after a reset gives gd = 0. A zero bearing
/// (no measurement, or the edge within delta) resets the state and gives gd = 0.
/// Immutable; the state is passed in.
class BearingRateEstimator {
 public:
  /// period = T_s > 0 [s], cutoff_hz >= 0. Throws InvalidArgument otherwise.
  BearingRateEstimator(double period, double cutoff_hz);

  double period() const { return period_; }
  double cutoff_hz() const { return cutoff_hz_; }
  /// The filter coefficient a.
  double smoothing() const { return a_; }

  /// Feeds the bearing received at this sample; returns the new estimate (also
  /// stored in state.gd).
  const Eigen::VectorXd& update(BearingRateState& state,
                                const Eigen::Ref<const Eigen::VectorXd>& g) const;

 private:
  double period_;
  double cutoff_hz_;
  double a_;
};

}  // namespace rendezvous
