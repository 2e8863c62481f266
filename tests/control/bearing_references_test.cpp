#include "rendezvous/control/bearing_references.hpp"

#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/error.hpp"
#include "rendezvous/model/point_mass.hpp"
#include "rendezvous/model/robot_model.hpp"
#include "rendezvous/model/two_link_arm.hpp"
#include "rendezvous/model/unicycle.hpp"

namespace rendezvous {
namespace {

TEST(BearingReferences, InPlaceGivesTheBitsOfTheFormulaWithKeptStorage) {
  // bearing_references_into (the per-step Lyapunov check's form, its output kept between
  // calls) against (5) written here on its own: qd_r = sum_j a_ij g_ij, s = qd - qd_r,
  // over robots of every dimension and neighbour counts 0 to 5, reusing one output.
  std::vector<std::shared_ptr<const RobotModel>> models{
      std::make_shared<PointMassModel>(PointMassParameters{}),
      std::make_shared<PointMassModel>(PointMassParameters{.dim = 3}),
      std::make_shared<UnicycleModel>(UnicycleParameters::turtlebot3_burger()),
      std::make_shared<TwoLinkArmModel>(TwoLinkArmParameters{})};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  BearingReferences out;
  for (int trial = 0; trial < 400; ++trial) {
    const RobotModel& m = *models[static_cast<std::size_t>(trial) % models.size()];
    const int d = m.num_dofs();
    const Eigen::VectorXd x = Eigen::VectorXd::NullaryExpr(m.num_states(), [&] { return u(rng); });
    const Eigen::VectorXd th = Eigen::VectorXd::NullaryExpr(m.num_params(), [&] { return u(rng); });
    std::vector<NeighbourMeasurement> nbs(static_cast<std::size_t>(trial % 6));
    for (NeighbourMeasurement& n : nbs) {
      n.a_ij = std::abs(u(rng));
      n.g_ij = Eigen::VectorXd::NullaryExpr(d, [&] { return u(rng); });
      if (trial % 5 == 0) n.g_ij.setZero();  // no bearing
      n.gd_ij = Eigen::VectorXd::NullaryExpr(d, [&] { return u(rng); });
    }
    Eigen::VectorXd qd_r = Eigen::VectorXd::Zero(d), qdd_r = Eigen::VectorXd::Zero(d);
    int active = 0;
    for (const NeighbourMeasurement& n : nbs) {
      qd_r += n.a_ij * n.g_ij;
      qdd_r += n.a_ij * n.gd_ij;
      if (n.g_ij.squaredNorm() > 0.0) ++active;
    }
    const Eigen::VectorXd s = m.qd(x) - qd_r;
    bearing_references_into(m, x, nbs, th, "test", out);
    EXPECT_EQ(out.qd_r, qd_r) << trial;
    EXPECT_EQ(out.qdd_r, qdd_r) << trial;
    EXPECT_EQ(out.s, s) << trial;
    EXPECT_EQ(out.active_bearings, active) << trial;
    const BearingReferences by_value = bearing_references(m, x, nbs, th, "test");
    EXPECT_EQ(by_value.s, s) << trial;
  }
  std::vector<NeighbourMeasurement> bad(1);
  bad[0].a_ij = 1.0;
  bad[0].g_ij = Eigen::VectorXd::Zero(3);
  bad[0].gd_ij = Eigen::VectorXd::Zero(3);
  const PointMassModel planar(PointMassParameters{});
  EXPECT_THROW(bearing_references_into(planar, Eigen::VectorXd::Zero(4), bad, Eigen::VectorXd::Zero(1),
                                       "test", out),
               InvalidArgument);
}

}  // namespace
}  // namespace rendezvous
