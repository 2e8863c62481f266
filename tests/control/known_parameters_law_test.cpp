// KnownParametersLaw ("known"): law (4) with a fixed, known theta (issue 16 item 3).

#include "rendezvous/control/known_parameters_law.hpp"

#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/model/unicycle.hpp"
#include "test_util.hpp"

namespace rendezvous {
namespace {

using testing::throws_with;

TEST(KnownParametersLaw, TauUsesTheKnownThetaWhateverThetaHatIsPassed) {
  UnicycleParameters p = UnicycleParameters::turtlebot3_burger();
  p.mass = 1.3;
  const auto model = std::make_shared<UnicycleModel>(p);
  const ControllerGains gains{4.0, 0.5};
  const KnownParametersLaw law(model, gains, model->theta());
  EXPECT_EQ(law.name(), "known");
  Eigen::VectorXd x(5);
  x << -1.0, 0.5, -2.1, 0.05, 0.4;
  const std::vector<NeighbourMeasurement> nbs{{2.0, Eigen::Vector2d(1.0, 0.0),
                                               Eigen::Vector2d(0.0, 0.25)},
                                              {1.0, Eigen::Vector2d(-0.8, 0.6),
                                               Eigen::Vector2d(-0.12, -0.16)}};
  // Independent: (4) with Y theta = M qdd_r + C qd_r of the true model.
  const Eigen::Vector2d qd_r(2.0 - 0.8, 0.6), qdd_r(-0.12, 0.5 - 0.16);
  const Eigen::VectorXd s = model->qd(x) - qd_r;
  const Eigen::VectorXd tau = -gains.k_c * s + qd_r + model->M(x) * qdd_r + model->C(x) * qd_r;
  for (const Eigen::VectorXd& th :
       {Eigen::VectorXd(Eigen::Vector2d(0.0, 0.0)), Eigen::VectorXd(Eigen::Vector2d(5.0, -3.0))}) {
    const ControllerOutput out = law.compute(x, nbs, th);
    EXPECT_LT((out.tau - tau).norm(), 1e-12);
    EXPECT_EQ(out.theta_hat_dot, Eigen::VectorXd::Zero(2));
  }
}

TEST(KnownParametersLaw, RejectsAThetaOfTheWrongSize) {
  const auto model = std::make_shared<UnicycleModel>(UnicycleParameters::turtlebot3_burger());
  EXPECT_TRUE(throws_with<InvalidArgument>(
      [&] { KnownParametersLaw(model, ControllerGains{}, Eigen::VectorXd::Zero(3)); },
      "KnownParametersLaw: theta must have 2 entries, got 3"));
}

}  // namespace
}  // namespace rendezvous
