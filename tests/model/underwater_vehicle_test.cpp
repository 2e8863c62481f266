// The underwater vehicle in translation (model/underwater_vehicle.hpp) against hand
// computations: its theta from the BlueROV2 Heavy's table, its dynamics at a chosen
// state, and the terminal sinking speed of the damping law in closed form. Properties
// 1-3 are in robot_model_properties_test.cpp, the Lyapunov rate (8) in simulator_test.cpp.

#include "rendezvous/model/underwater_vehicle.hpp"

#include <cmath>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "rendezvous/error.hpp"

namespace rendezvous {
namespace {

using ::testing::HasSubstr;

std::string error_of(const UnderwaterVehicleParameters& p) {
  try {
    UnderwaterVehicleModel m(p);
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

TEST(UnderwaterVehicleModel, ThetaIsTheBlueRov2TableWithMassAndAddedMassSummed) {
  const UnderwaterVehicleModel m(UnderwaterVehicleParameters::bluerov2_heavy());
  EXPECT_EQ(m.name(), "underwater_vehicle");
  EXPECT_EQ(m.position_unit(), "m");
  EXPECT_EQ(m.num_dofs(), 3);
  ASSERT_EQ(m.num_params(), 10);
  // von Benzon et al. 2022, Table A1: 13.5 kg plus 6.36, 7.12, 18.68 kg added.
  const double expected[10] = {19.86, 20.62, 32.18, 13.7,  0.0,
                               33.0,  141.0, 217.0, 190.0, 13.5 * 9.82 - 1000.0 * 9.82 * 0.0134};
  for (int k = 0; k < 10; ++k) EXPECT_DOUBLE_EQ(m.theta()(k), expected[k]) << k;
  EXPECT_NEAR(m.theta()(9), 0.982, 1e-12);  // 0.7 % heavy
  EXPECT_EQ(m.param_names().back(), "W-B");
  EXPECT_DOUBLE_EQ(m.default_footprint_radius(), 0.42);
  // The frame's half diagonal, 0.416 m, fits in the footprint.
  EXPECT_LE(0.5 * std::sqrt(0.46 * 0.46 + 0.58 * 0.58 + 0.38 * 0.38), 0.42);
}

TEST(UnderwaterVehicleModel, DynamicsAtAStateWorkedByHand) {
  UnderwaterVehicleParameters p;
  p.mass = 2.0;
  p.added_mass = Eigen::Vector3d(1.0, 2.0, 3.0);
  p.linear_damping = Eigen::Vector3d(0.5, 1.0, 2.0);
  p.quadratic_damping = Eigen::Vector3d(4.0, 0.0, 1.0);
  p.weight = 20.0;
  p.buoyancy = 18.0;
  const UnderwaterVehicleModel m(p);
  Eigen::VectorXd x(6);
  x << 1.0, -2.0, -3.0, 0.5, -1.0, -2.0;  // q, then qd = (0.5, -1, -2)
  // G = D qd + D_q |qd| qd + (W - B) e_z:
  //   x: 0.5*0.5 + 4*0.5*0.5 = 1.25; y: 1*(-1) + 0 = -1; z: 2*(-2) + 1*2*(-2) + 2 = -6.
  EXPECT_TRUE(m.G(x).isApprox(Eigen::Vector3d(1.25, -1.0, -6.0), 1e-15)) << m.G(x).transpose();
  EXPECT_TRUE(m.M(x).isApprox(Eigen::Vector3d(3.0, 4.0, 5.0).asDiagonal().toDenseMatrix(), 0.0));
  EXPECT_TRUE(m.C(x).isZero(0.0));
  // qdd = M^{-1} (u - G) with u = (1, 2, 3): (-0.25/3, 3/4, 9/5).
  const Eigen::VectorXd xdot = m.state_derivative(x, Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_TRUE(xdot.head<3>().isApprox(x.tail<3>(), 0.0));
  EXPECT_NEAR(xdot(3), -0.25 / 3.0, 1e-15);
  EXPECT_NEAR(xdot(4), 0.75, 1e-15);
  EXPECT_NEAR(xdot(5), 1.8, 1e-15);
  EXPECT_TRUE(m.q(x).isApprox(Eigen::Vector3d(1.0, -2.0, -3.0), 0.0));
  EXPECT_TRUE(m.rest_state(Eigen::Vector3d(1.0, -2.0, -3.0)).tail<3>().isZero(0.0));
}

TEST(UnderwaterVehicleModel, AnUnpoweredHeavyVehicleSinksAtTheTerminalSpeedOfItsDamping) {
  // u = 0: the heave balance d w + dq |w| w + (W - B) = 0 has, for W > B, the root
  // w = (d - sqrt(d^2 + 4 dq (W - B))) / (2 dq) < 0.
  const UnderwaterVehicleParameters p = UnderwaterVehicleParameters::bluerov2_heavy();
  const UnderwaterVehicleModel m(p);
  const double d = p.linear_damping(2), dq = p.quadratic_damping(2), wb = p.weight - p.buoyancy;
  const double terminal = (d - std::sqrt(d * d + 4.0 * dq * wb)) / (2.0 * dq);
  Eigen::VectorXd x = m.rest_state(Eigen::Vector3d(0.0, 0.0, -1.0));
  const Eigen::Vector3d u = Eigen::Vector3d::Zero();
  const double h = 1e-3;
  for (int k = 0; k < 20000; ++k) {  // 20 s of RK4
    const Eigen::VectorXd k1 = m.state_derivative(x, u);
    const Eigen::VectorXd k2 = m.state_derivative(x + 0.5 * h * k1, u);
    const Eigen::VectorXd k3 = m.state_derivative(x + 0.5 * h * k2, u);
    const Eigen::VectorXd k4 = m.state_derivative(x + h * k3, u);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  EXPECT_LT(terminal, 0.0);
  EXPECT_NEAR(x(5), terminal, 1e-9) << "terminal " << terminal;
  EXPECT_NEAR(x(3), 0.0, 0.0);  // nothing acts in surge or sway
  EXPECT_NEAR(x(4), 0.0, 0.0);
}

TEST(UnderwaterVehicleModel, BadParametersAreRejectedWithTheirName) {
  UnderwaterVehicleParameters p = UnderwaterVehicleParameters::bluerov2_heavy();
  p.mass = 0.0;
  EXPECT_THAT(error_of(p), HasSubstr("mass (m) must be positive and finite, got 0"));
  p = UnderwaterVehicleParameters::bluerov2_heavy();
  p.added_mass(1) = -1.0;
  EXPECT_THAT(error_of(p), HasSubstr("added_mass must be finite and >= 0"));
  p = UnderwaterVehicleParameters::bluerov2_heavy();
  p.quadratic_damping(2) = std::numeric_limits<double>::infinity();
  EXPECT_THAT(error_of(p), HasSubstr("quadratic_damping must be finite"));
  p = UnderwaterVehicleParameters::bluerov2_heavy();
  p.buoyancy = std::nan("");
  EXPECT_THAT(error_of(p), HasSubstr("weight and buoyancy must be finite"));
}

TEST(UnderwaterVehicleModel, WithThetaKeepsTheRigidMassAndMovesTheRestIntoAddedMass) {
  const UnderwaterVehicleModel m(UnderwaterVehicleParameters::bluerov2_heavy());
  Eigen::VectorXd theta = m.theta();
  theta(1) = 30.0;
  theta(9) = -2.0;
  const auto other = m.with_theta(theta);
  EXPECT_TRUE(other->theta().isApprox(theta, 1e-15)) << other->theta().transpose();
  const auto& q = dynamic_cast<const UnderwaterVehicleModel&>(*other).parameters();
  EXPECT_DOUBLE_EQ(q.mass, 13.5);
  EXPECT_DOUBLE_EQ(q.added_mass(1), 16.5);
}

}  // namespace
}  // namespace rendezvous
