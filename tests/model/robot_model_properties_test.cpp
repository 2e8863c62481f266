// One property suite for every RobotModel: Properties 1-3 of the paper and the
// consistency of the maps between physical state, generalized coordinates and
// inputs. Instantiated once per model with INSTANTIATE_TEST_SUITE_P.

#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <ostream>
#include <random>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "rendezvous/error.hpp"
#include "rendezvous/model/point_mass.hpp"
#include "rendezvous/model/robot_model.hpp"
#include "rendezvous/model/two_link_arm.hpp"
#include "rendezvous/model/underwater_vehicle.hpp"
#include "rendezvous/model/unicycle.hpp"

namespace rendezvous {
namespace {

constexpr int kSamples = 25;
constexpr std::uint64_t kSeed = 20240611;

Eigen::VectorXd uniform(std::mt19937_64& rng, int n, double lo, double hi) {
  std::uniform_real_distribution<double> dist(lo, hi);
  Eigen::VectorXd v(n);
  for (int k = 0; k < n; ++k) v(k) = dist(rng);
  return v;
}

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

struct ModelCase {
  std::string label;
  std::function<std::unique_ptr<RobotModel>()> make;
  // A random admissible theta for with_theta of the model `make` returns.
  std::function<Eigen::VectorXd(std::mt19937_64&)> random_theta;
};

// Keeps gtest from dumping the bytes of the std::function members.
void PrintTo(const ModelCase& c, std::ostream* os) { *os << c.label; }

TwoLinkArmParameters random_arm(std::mt19937_64& rng) {
  TwoLinkArmParameters p;
  p.m1 = uniform(rng, 0.5, 3.0);
  p.m2 = uniform(rng, 0.5, 3.0);
  p.l1 = uniform(rng, 0.3, 1.5);
  p.l2 = uniform(rng, 0.3, 1.5);
  p.lc1 = uniform(rng, 0.2, 0.8) * p.l1;
  p.lc2 = uniform(rng, 0.2, 0.8) * p.l2;
  p.I1 = p.m1 * p.l1 * p.l1 / 12.0;
  p.I2 = p.m2 * p.l2 * p.l2 / 12.0;
  return p;
}

std::vector<ModelCase> model_cases() {
  std::vector<ModelCase> cases;
  cases.push_back(
      {"UnicycleBurger",
       [] { return std::make_unique<UnicycleModel>(UnicycleParameters::turtlebot3_burger()); },
       [](std::mt19937_64& rng) { return uniform(rng, 2, 0.2, 3.0); }});
  cases.push_back({"UnicycleHeterogeneous",
                   [] {
                     std::mt19937_64 rng(7);
                     UnicycleParameters p = UnicycleParameters::turtlebot3_burger();
                     p.mass = uniform(rng, 0.5, 5.0);
                     p.inertia = uniform(rng, 0.01, 0.5);
                     p.head_offset = uniform(rng, 0.05, 0.5);
                     return std::make_unique<UnicycleModel>(p);
                   },
                   [](std::mt19937_64& rng) { return uniform(rng, 2, 0.2, 3.0); }});
  cases.push_back({"PointMass2d", [] { return std::make_unique<PointMassModel>(PointMassParameters{}); },
                   [](std::mt19937_64& rng) { return uniform(rng, 1, 0.2, 3.0); }});
  cases.push_back({"PointMass3dGravityDrag",
                   [] {
                     PointMassParameters p;
                     p.dim = 3;
                     p.mass = 2.5;
                     p.gravity = 9.81;
                     p.drag = 0.7;
                     return std::make_unique<PointMassModel>(p);
                   },
                   [](std::mt19937_64& rng) { return uniform(rng, 2, 0.2, 3.0); }});
  cases.push_back({"TwoLinkArm",
                   [] { return std::make_unique<TwoLinkArmModel>(TwoLinkArmParameters{}); },
                   [](std::mt19937_64& rng) { return TwoLinkArmModel(random_arm(rng)).theta(); }});
  // Masses and damping positive, W - B of either sign.
  const auto random_underwater_theta = [](std::mt19937_64& rng) {
    Eigen::VectorXd theta = uniform(rng, 10, 0.2, 40.0);
    theta(9) = uniform(rng, -5.0, 5.0);
    return theta;
  };
  cases.push_back({"UnderwaterBlueRov2",
                   [] {
                     return std::make_unique<UnderwaterVehicleModel>(
                         UnderwaterVehicleParameters::bluerov2_heavy());
                   },
                   random_underwater_theta});
  cases.push_back({"UnderwaterBuoyantAnisotropic",
                   [] {
                     UnderwaterVehicleParameters p;
                     p.mass = 3.0;
                     p.added_mass = Eigen::Vector3d(0.5, 4.0, 9.0);
                     p.linear_damping = Eigen::Vector3d(2.0, 7.0, 0.0);
                     p.quadratic_damping = Eigen::Vector3d(0.0, 30.0, 12.0);
                     p.weight = 29.4;
                     p.buoyancy = 31.0;  // light: W - B < 0
                     return std::make_unique<UnderwaterVehicleModel>(p);
                   },
                   random_underwater_theta});
  return cases;
}

// One classical Runge-Kutta step of xdot = f(x, u) with constant u; h may be negative.
Eigen::VectorXd rk4_step(const RobotModel& model, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                         double h) {
  const Eigen::VectorXd k1 = model.state_derivative(x, u);
  const Eigen::VectorXd k2 = model.state_derivative(x + 0.5 * h * k1, u);
  const Eigen::VectorXd k3 = model.state_derivative(x + 0.5 * h * k2, u);
  const Eigen::VectorXd k4 = model.state_derivative(x + h * k3, u);
  return x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// Fourth-order central differences along x(t):
//   f'(0) ~ (8 (f(h) - f(-h)) - (f(2h) - f(-2h))) / (12 h),
// truncation error h^4/30 |f^(5)| (~1e-8 even for the Burger, whose small I
// gives omega_dot ~ 400 rad/s^2 here), round-off ~ eps |f| / h (~1e-12 for
// h = 1e-4). x(+-h), x(+-2h) come from one RK4 step each (local error O(h^5),
// ~1e-18). A relative tolerance of 1e-6 leaves two orders of margin; a plain
// second-order difference (error h^2/6 |f'''| ~ 3e-5 for the Burger) would not.
constexpr double kFdStep = 1e-4;
constexpr double kFdTol = 1e-6;

// d/dt f(x(t)) at t = 0 along xdot = state_derivative(x, u), by the stencil above.
template <typename F>
auto time_derivative(const RobotModel& model, const Eigen::VectorXd& x, const Eigen::VectorXd& u, F f) {
  const double h = kFdStep;
  auto at = [&](double t) { return f(rk4_step(model, x, u, t)); };
  return ((8.0 * (at(h) - at(-h)) - (at(2.0 * h) - at(-2.0 * h))) / (12.0 * h)).eval();
}

class RobotModelProperties : public ::testing::TestWithParam<ModelCase> {
 protected:
  void SetUp() override { model_ = GetParam().make(); }

  Eigen::VectorXd random_state() { return uniform(rng_, model_->num_states(), -2.0, 2.0); }
  Eigen::VectorXd random_dofs() { return uniform(rng_, model_->num_dofs(), -2.0, 2.0); }
  Eigen::VectorXd random_input() { return uniform(rng_, model_->num_inputs(), -1.0, 1.0); }

  // M a + C b + G from the closed forms.
  static Eigen::VectorXd dynamics(const RobotModel& m, const Eigen::VectorXd& x,
                                  const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    return m.M(x) * a + m.C(x) * b + m.G(x);
  }

  std::unique_ptr<RobotModel> model_;
  std::mt19937_64 rng_{kSeed};
};

TEST_P(RobotModelProperties, DimensionsAreConsistent) {
  EXPECT_EQ(model_->theta().size(), model_->num_params());
  EXPECT_EQ(static_cast<int>(model_->param_names().size()), model_->num_params());
  EXPECT_EQ(static_cast<int>(model_->state_names().size()), model_->num_states());
  const Eigen::VectorXd x = random_state();
  EXPECT_EQ(model_->q(x).size(), model_->num_dofs());
  EXPECT_EQ(model_->qd(x).size(), model_->num_dofs());
  EXPECT_EQ(model_->pose(x).size(), model_->num_pose());
  EXPECT_EQ(model_->M(x).rows(), model_->num_dofs());
  EXPECT_EQ(model_->regressor(x, random_dofs(), random_dofs()).cols(), model_->num_params());
}

TEST_P(RobotModelProperties, RegressorMatchesClosedFormDynamics) {
  for (int k = 0; k < kSamples; ++k) {
    const Eigen::VectorXd x = random_state();
    const Eigen::VectorXd a = random_dofs();
    const Eigen::VectorXd b = random_dofs();
    const Eigen::VectorXd expected = dynamics(*model_, x, a, b);
    const Eigen::VectorXd actual = model_->regressor(x, a, b) * model_->theta();
    const double scale =
        (model_->M(x) * a).norm() + (model_->C(x) * b).norm() + model_->G(x).norm() + 1.0;
    EXPECT_LE((actual - expected).norm(), 1e-12 * scale) << "sample " << k;
  }
}

TEST_P(RobotModelProperties, InertiaIsSymmetricPositiveDefinite) {
  for (int k = 0; k < kSamples; ++k) {
    const Eigen::MatrixXd M = model_->M(random_state());
    EXPECT_LE((M - M.transpose()).norm(), 1e-14 * M.norm());
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(M);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << "M =\n" << M;
  }
}

TEST_P(RobotModelProperties, MdotMinusTwoCIsSkew) {
  for (int k = 0; k < kSamples; ++k) {
    const Eigen::VectorXd x = random_state();
    const Eigen::VectorXd u = random_input();
    const Eigen::MatrixXd Mdot =
        time_derivative(*model_, x, u, [&](const Eigen::VectorXd& y) { return model_->M(y); });
    const Eigen::MatrixXd C = model_->C(x);
    const Eigen::MatrixXd N = Mdot - 2.0 * C;
    const Eigen::VectorXd v = random_dofs();
    const double scale = v.squaredNorm() * (Mdot.norm() + 2.0 * C.norm() + 1.0);
    EXPECT_LE(std::abs(v.dot(N * v)), kFdTol * scale) << "sample " << k;
  }
}

TEST_P(RobotModelProperties, RegressorIsLinearInTheta) {
  for (int k = 0; k < kSamples; ++k) {
    const Eigen::VectorXd theta1 = GetParam().random_theta(rng_);
    const Eigen::VectorXd theta2 = GetParam().random_theta(rng_);
    const double c = uniform(rng_, 0.1, 2.0);
    const Eigen::VectorXd theta12 = theta1 + c * theta2;  // positive combination: admissible
    const auto m1 = model_->with_theta(theta1);
    const auto m2 = model_->with_theta(theta2);
    const auto m12 = model_->with_theta(theta12);
    const Eigen::VectorXd x = random_state();
    const Eigen::VectorXd a = random_dofs();
    const Eigen::VectorXd b = random_dofs();
    const Eigen::VectorXd combined = dynamics(*m1, x, a, b) + c * dynamics(*m2, x, a, b);
    const Eigen::VectorXd via_regressor = model_->regressor(x, a, b) * theta12;
    const double scale = combined.norm() + 1.0;
    EXPECT_LE((via_regressor - combined).norm(), 1e-12 * scale) << "sample " << k;
    EXPECT_LE((dynamics(*m12, x, a, b) - combined).norm(), 1e-12 * scale) << "sample " << k;
    EXPECT_LE((m12->theta() - theta12).norm(), 1e-14 * theta12.norm());
  }
}

TEST_P(RobotModelProperties, GeneralizedAccelerationMatchesStateDerivative) {
  for (int k = 0; k < kSamples; ++k) {
    const Eigen::VectorXd x = random_state();
    const Eigen::VectorXd u = random_input();
    const Eigen::VectorXd qdd_fd =
        time_derivative(*model_, x, u, [&](const Eigen::VectorXd& y) { return model_->qd(y); });
    const Eigen::VectorXd qdd = model_->generalized_acceleration(x, model_->force_from_input(x, u));
    EXPECT_LE((qdd - qdd_fd).norm(), kFdTol * (qdd.norm() + 1.0)) << "sample " << k;
    // and qd is the time derivative of q along the same trajectory
    const Eigen::VectorXd qd_fd =
        time_derivative(*model_, x, u, [&](const Eigen::VectorXd& y) { return model_->q(y); });
    EXPECT_LE((model_->qd(x) - qd_fd).norm(), kFdTol * (qd_fd.norm() + 1.0)) << "sample " << k;
  }
}

TEST_P(RobotModelProperties, InputAndForceMapsAreInverse) {
  for (int k = 0; k < kSamples; ++k) {
    const Eigen::VectorXd x = random_state();
    const Eigen::VectorXd tau = random_dofs();
    const Eigen::VectorXd u = random_input();
    const Eigen::VectorXd tau_back = model_->force_from_input(x, model_->input_from_force(x, tau));
    const Eigen::VectorXd u_back = model_->input_from_force(x, model_->force_from_input(x, u));
    EXPECT_LE((tau_back - tau).norm(), 1e-12 * (tau.norm() + 1.0));
    EXPECT_LE((u_back - u).norm(), 1e-12 * (u.norm() + 1.0));
  }
}

TEST_P(RobotModelProperties, RestStateIsAtRestAtPose) {
  for (int k = 0; k < kSamples; ++k) {
    const Eigen::VectorXd p = uniform(rng_, model_->num_pose(), -3.0, 3.0);
    const Eigen::VectorXd x = model_->rest_state(p);
    ASSERT_EQ(x.size(), model_->num_states());
    EXPECT_EQ(model_->qd(x), Eigen::VectorXd::Zero(model_->num_dofs()));
    EXPECT_EQ(model_->pose(x), p);
  }
}

TEST_P(RobotModelProperties, InPlaceKinematicsAndInertiaAreTheSameBits) {
  // q_into, qd_into and M_into (the per-step Lyapunov check's allocation-free forms) give
  // q(), qd() and M() bit for bit, into storage of any earlier size and content.
  Eigen::VectorXd q, qd;
  Eigen::MatrixXd M;
  for (int k = 0; k < kSamples; ++k) {
    const Eigen::VectorXd x = random_state();
    if (k % 3 == 1) {  // stale storage of another size
      q = Eigen::VectorXd::Constant(7, 9.0);
      M = Eigen::MatrixXd::Constant(1, 4, 9.0);
    }
    model_->q_into(x, q);
    model_->qd_into(x, qd);
    model_->M_into(x, M);
    EXPECT_EQ(q, model_->q(x)) << "sample " << k;
    EXPECT_EQ(qd, model_->qd(x)) << "sample " << k;
    EXPECT_EQ(M, model_->M(x)) << "sample " << k;
  }
  const Eigen::VectorXd bad = Eigen::VectorXd::Zero(model_->num_states() + 1);
  EXPECT_THROW(model_->q_into(bad, q), InvalidArgument);
  EXPECT_THROW(model_->M_into(bad, M), InvalidArgument);
}

TEST_P(RobotModelProperties, WrongSizesAreRejected) {
  const Eigen::VectorXd bad = Eigen::VectorXd::Zero(model_->num_states() + 1);
  EXPECT_THROW(model_->M(bad), InvalidArgument);
  EXPECT_THROW(model_->with_theta(Eigen::VectorXd::Ones(model_->num_params() + 1)), InvalidArgument);
  Eigen::VectorXd nan_state = random_state();
  nan_state(0) = std::nan("");
  EXPECT_THROW(model_->state_derivative(nan_state, random_input()), InvalidArgument);
}

TEST_P(RobotModelProperties, WithNonPositiveMassIsRejected) {
  Eigen::VectorXd theta = model_->theta();
  theta(0) = -theta(0);  // theta[0] is a mass-like quantity for every model
  try {
    model_->with_theta(theta);
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("theta[0]"), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(AllModels, RobotModelProperties, ::testing::ValuesIn(model_cases()),
                         [](const ::testing::TestParamInfo<ModelCase>& info) {
                           return info.param.label;
                         });

}  // namespace
}  // namespace rendezvous
