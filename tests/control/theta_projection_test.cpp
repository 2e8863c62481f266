#include "rendezvous/control/theta_projection.hpp"

#include <limits>

#include <gtest/gtest.h>

#include "rendezvous/error.hpp"

namespace rendezvous {
namespace {

ThetaBounds box() { return {Eigen::Vector2d(0.5, 0.0), Eigen::Vector2d(2.0, 1.0)}; }

TEST(ThetaProjection, InsideTheBoxTheRatePassesUnchanged) {
  const Eigen::Vector2d rate(3.0, -4.0);
  EXPECT_EQ(project_theta_rate(box(), Eigen::Vector2d(1.0, 0.5), rate), rate);
}

TEST(ThetaProjection, OutwardRateAtABoundIsRemovedInwardKept) {
  EXPECT_EQ(project_theta_rate(box(), Eigen::Vector2d(2.0, 0.0), Eigen::Vector2d(1.0, -1.0)),
            Eigen::Vector2d(0.0, 0.0));
  EXPECT_EQ(project_theta_rate(box(), Eigen::Vector2d(2.0, 0.0), Eigen::Vector2d(-1.0, 1.0)),
            Eigen::Vector2d(-1.0, 1.0));
}

TEST(ThetaProjection, ClampAndValidate) {
  Eigen::VectorXd th = Eigen::Vector2d(3.0, -1.0);
  clamp_theta(box(), th);
  EXPECT_EQ(th, Eigen::Vector2d(2.0, 0.0));
  ThetaBounds bad{Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(0.0, 1.0)};
  try {
    bad.validate(2);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "theta_projection: lower[0] = 1 exceeds upper[0] = 0");
  }
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_NO_THROW((ThetaBounds{Eigen::Vector2d(0, 0), Eigen::Vector2d(inf, inf)}.validate(2)));
  EXPECT_THROW(box().validate(3), InvalidArgument);
}

}  // namespace
}  // namespace rendezvous
