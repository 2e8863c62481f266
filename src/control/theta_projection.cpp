#include "rendezvous/control/theta_projection.hpp"

#include <algorithm>
#include <cmath>

#include "rendezvous/error.hpp"

namespace rendezvous {

void ThetaBounds::validate(int num_params) const {
  require(lower.size() == num_params && upper.size() == num_params,
          "theta_projection: lower and upper must have ", num_params, " entries, got ", lower.size(),
          " and ", upper.size());
  for (int k = 0; k < num_params; ++k) {
    require(!std::isnan(lower[k]) && !std::isnan(upper[k]), "theta_projection: bound ", k, " is NaN");
    require(lower[k] <= upper[k], "theta_projection: lower[", k, "] = ", lower[k], " exceeds upper[", k,
            "] = ", upper[k]);
  }
}

Eigen::VectorXd project_theta_rate(const ThetaBounds& bounds,
                                   const Eigen::Ref<const Eigen::VectorXd>& theta_hat,
                                   const Eigen::Ref<const Eigen::VectorXd>& theta_hat_dot) {
  Eigen::VectorXd out = theta_hat_dot;
  for (Eigen::Index k = 0; k < out.size(); ++k) {
    if ((theta_hat[k] >= bounds.upper[k] && out[k] > 0.0) ||
        (theta_hat[k] <= bounds.lower[k] && out[k] < 0.0)) {
      out[k] = 0.0;
    }
  }
  return out;
}

void clamp_theta(const ThetaBounds& bounds, Eigen::Ref<Eigen::VectorXd> theta_hat) {
  for (Eigen::Index k = 0; k < theta_hat.size(); ++k)
    theta_hat[k] = std::clamp(theta_hat[k], bounds.lower[k], bounds.upper[k]);
}

}  // namespace rendezvous
