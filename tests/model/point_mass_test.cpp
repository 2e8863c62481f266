#include "rendezvous/model/point_mass.hpp"

#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rendezvous/error.hpp"

namespace rendezvous {
namespace {

using ::testing::HasSubstr;

std::string error_of(const PointMassParameters& p) {
  try {
    PointMassModel m(p);
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

TEST(PointMassModel, BadParametersAreRejectedWithTheValue) {
  PointMassParameters p;
  p.dim = 4;
  EXPECT_THAT(error_of(p), HasSubstr("PointMassModel: dim must be 2 or 3, got 4"));
  p = {};
  p.dim = 1;
  EXPECT_THAT(error_of(p), HasSubstr("dim must be 2 or 3, got 1"));
  p = {};
  p.mass = 0.0;
  EXPECT_THAT(error_of(p), HasSubstr("mass (m) must be positive and finite, got 0"));
  p = {};
  p.mass = -2.0;
  EXPECT_THAT(error_of(p), HasSubstr("mass (m) must be positive and finite, got -2"));
  p = {};
  p.drag = -0.1;
  EXPECT_THAT(error_of(p), HasSubstr("drag (b) must be non-negative and finite, got -0.1"));
  p = {};
  p.gravity = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(error_of(p), HasSubstr("gravity (g) must be finite, got nan"));
  p = {};
  p.drag = std::numeric_limits<double>::infinity();
  EXPECT_THAT(error_of(p), HasSubstr("got inf"));
}

TEST(PointMassModel, ThetaIsMassOnlyWithoutDrag) {
  const PointMassModel m(PointMassParameters{});
  EXPECT_EQ(m.name(), "point_mass");
  EXPECT_EQ(m.position_unit(), "m");
  EXPECT_EQ(m.num_params(), 1);
  EXPECT_EQ(m.param_names(), std::vector<std::string>{"m"});
  EXPECT_DOUBLE_EQ(m.theta()(0), 1.0);
  EXPECT_EQ(m.num_states(), 4);
  EXPECT_EQ(m.state_names(), (std::vector<std::string>{"x", "y", "vx", "vy"}));
  PointMassParameters p3;
  p3.dim = 3;
  EXPECT_EQ(PointMassModel(p3).state_names(),
            (std::vector<std::string>{"x", "y", "z", "vx", "vy", "vz"}));
}

TEST(PointMassModel, ThetaCoversDragWhenPresentOrUnknown) {
  PointMassParameters p;
  p.mass = 2.0;
  p.drag = 0.3;
  const PointMassModel with_drag(p);
  EXPECT_EQ(with_drag.num_params(), 2);
  EXPECT_EQ(with_drag.param_names(), (std::vector<std::string>{"m", "b"}));
  EXPECT_DOUBLE_EQ(with_drag.theta()(1), 0.3);

  p.drag = 0.0;
  p.drag_unknown = true;
  const PointMassModel unknown(p);
  EXPECT_EQ(unknown.num_params(), 2);
  EXPECT_DOUBLE_EQ(unknown.theta()(1), 0.0);
  // with_theta keeps the two-parameter layout, even at b = 0
  EXPECT_EQ(unknown.with_theta(Eigen::Vector2d(1.0, 0.0))->num_params(), 2);
  EXPECT_THROW(unknown.with_theta(Eigen::Vector2d(1.0, -0.5)), InvalidArgument);
}

TEST(PointMassModel, DragIsEvaluatedAtTheActualVelocity) {
  PointMassParameters p;
  p.mass = 2.0;
  p.drag = 0.5;
  const PointMassModel m(p);
  Eigen::VectorXd x(4);
  x << 1.0, 2.0, 3.0, -4.0;
  EXPECT_EQ(m.G(x), Eigen::Vector2d(1.5, -2.0));
  const Eigen::MatrixXd Y = m.regressor(x, Eigen::Vector2d(0.1, 0.2), Eigen::Vector2d(9.0, 9.0));
  Eigen::MatrixXd expected(2, 2);
  expected << 0.1, 3.0, 0.2, -4.0;  // columns: a (+ g e_last), qd
  EXPECT_EQ(Y, expected);
  // input is tau, and the drag decelerates the robot
  const Eigen::VectorXd xdot = m.state_derivative(x, Eigen::Vector2d::Zero());
  EXPECT_EQ(xdot, (Eigen::Vector4d() << 3.0, -4.0, -0.75, 1.0).finished());
}

TEST(PointMassModel, GravityActsAlongTheLastAxis) {
  PointMassParameters p;
  p.dim = 3;
  p.mass = 2.0;
  p.gravity = 9.81;
  const PointMassModel m3(p);
  const Eigen::VectorXd rest = m3.rest_state(Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_EQ(m3.G(rest), Eigen::Vector3d(0.0, 0.0, 2.0 * 9.81));
  // falls along -e_z with no force applied
  EXPECT_LE((m3.generalized_acceleration(rest, Eigen::Vector3d::Zero()) -
             Eigen::Vector3d(0.0, 0.0, -9.81))
                .norm(),
            1e-14);
  // the force m g e_z holds it up
  EXPECT_LE(m3.generalized_acceleration(rest, Eigen::Vector3d(0.0, 0.0, 2.0 * 9.81)).norm(), 1e-14);
  const Eigen::MatrixXd Y = m3.regressor(rest, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  EXPECT_EQ(Y, Eigen::Vector3d(0.0, 0.0, 9.81));

  p.dim = 2;
  const PointMassModel m2(p);
  EXPECT_EQ(m2.G(Eigen::Vector4d::Zero()), Eigen::Vector2d(0.0, 2.0 * 9.81));
}

TEST(PointMassModel, WithThetaKeepsDimAndGravity) {
  PointMassParameters p;
  p.dim = 3;
  p.gravity = -1.5;
  p.drag = 0.2;
  const PointMassModel m(p);
  const auto other = m.with_theta(Eigen::Vector2d(4.0, 0.6));
  const auto& q = dynamic_cast<const PointMassModel&>(*other).parameters();
  EXPECT_EQ(q.dim, 3);
  EXPECT_DOUBLE_EQ(q.gravity, -1.5);
  EXPECT_DOUBLE_EQ(q.mass, 4.0);
  EXPECT_DOUBLE_EQ(q.drag, 0.6);
  try {
    m.with_theta(Eigen::Vector2d(0.0, 0.6));
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_THAT(e.what(), HasSubstr("theta[0] (m) must be positive, got 0"));
  }
}

TEST(PointMassModel, MapsAreIdentities) {
  const PointMassModel m(PointMassParameters{});
  const Eigen::Vector4d x(1.0, 2.0, 3.0, 4.0);
  EXPECT_EQ(m.q(x), Eigen::Vector2d(1.0, 2.0));
  EXPECT_EQ(m.qd(x), Eigen::Vector2d(3.0, 4.0));
  EXPECT_EQ(m.pose(x), Eigen::Vector2d(1.0, 2.0));
  EXPECT_EQ(m.input_from_force(x, Eigen::Vector2d(5.0, 6.0)), Eigen::Vector2d(5.0, 6.0));
  EXPECT_EQ(m.force_from_input(x, Eigen::Vector2d(5.0, 6.0)), Eigen::Vector2d(5.0, 6.0));
}

}  // namespace
}  // namespace rendezvous
