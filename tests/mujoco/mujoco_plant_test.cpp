// MujocoPlant (include/rendezvous/mujoco/mujoco_plant.hpp) against independent
// computations: the circle of radius v / omega, the acceleration a torque limit allows,
// the arc a wheel gain bends a straight command into, the speed of worn wheels, the
// traction a floor's friction allows, and one-line errors for bad models.

#include "rendezvous/mujoco/mujoco_plant.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <vector>

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace rendezvous {
namespace {

namespace fs = std::filesystem;

constexpr double kR = 0.033, kL = 0.160;  // the Burger's wheel radius and separation
constexpr double kDt = 0.001;             // the controller step of the shipped scenarios

MujocoPlantSettings burger() {
  MujocoPlantSettings s;
  s.model_file = MujocoPlant::default_model_file();
  return s;
}

/// The default model's text with `pattern` replaced, written to a scratch file.
std::string variant(const std::string& name, const std::string& pattern, const std::string& by) {
  std::ifstream in(MujocoPlant::default_model_file());
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = std::regex_replace(ss.str(), std::regex(pattern), by);
  const fs::path p = fs::temp_directory_path() / ("rendezvous_mujoco_test_" + name + ".xml");
  std::ofstream(p) << text;
  return p.string();
}

struct Trace {
  std::vector<double> t;
  std::vector<UnicycleState> x;
};

/// Robot 0 of `plant` from rest at the origin, heading 0, commanded `eta` for T seconds.
Trace drive(const MujocoPlant& plant, const Eigen::Vector2d& eta, double T,
            std::unique_ptr<PlantState>* keep = nullptr) {
  std::vector<UnicycleState> x0(plant.num_robots(), UnicycleState::Zero());
  for (int i = 1; i < plant.num_robots(); ++i) x0[i][1] = 2.0 * i;  // out of the way
  auto state = plant.make_state(x0);
  std::vector<Eigen::Vector2d> cmd(plant.num_robots(), Eigen::Vector2d::Zero());
  cmd[0] = eta;
  Trace tr;
  const long n = std::lround(T / kDt);
  for (long k = 0; k < n; ++k) {
    plant.step(*state, k * kDt, kDt, cmd);
    tr.t.push_back((k + 1) * kDt);
    tr.x.push_back(plant.robot_state(*state, 0));
  }
  if (keep) *keep = std::move(state);
  return tr;
}

/// Least-squares circle through the positions with t >= t0 (Kasa fit): centre, radius.
Eigen::Vector3d fit_circle(const Trace& tr, double t0) {
  Eigen::MatrixXd A(0, 3);
  Eigen::VectorXd b(0);
  std::vector<Eigen::Vector3d> rows;
  std::vector<double> rhs;
  for (std::size_t k = 0; k < tr.t.size(); ++k) {
    if (tr.t[k] < t0) continue;
    const double x = tr.x[k][0], y = tr.x[k][1];
    rows.emplace_back(2 * x, 2 * y, 1.0);
    rhs.push_back(x * x + y * y);
  }
  A.resize(static_cast<Eigen::Index>(rows.size()), 3);
  b.resize(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t k = 0; k < rows.size(); ++k) {
    A.row(static_cast<Eigen::Index>(k)) = rows[k].transpose();
    b[static_cast<Eigen::Index>(k)] = rhs[k];
  }
  const Eigen::Vector3d c = A.colPivHouseholderQr().solve(b);
  return {c[0], c[1], std::sqrt(c[2] + c[0] * c[0] + c[1] * c[1])};
}

TEST(MujocoPlant, WheelSetPointsAreTheDifferentialDriveMap) {
  const MujocoPlant plant(burger(), 1);
  const Eigen::Vector2d w = plant.wheel_set_points(0, Eigen::Vector2d(0.1, 0.5));
  EXPECT_NEAR(w[0], (0.1 - 0.5 * kL / 2) / kR, 1e-12);
  EXPECT_NEAR(w[1], (0.1 + 0.5 * kL / 2) / kR, 1e-12);
}

TEST(MujocoPlant, ConstantCommandDrivesACircleOfRadiusVOverOmega) {
  // v = 0.1 m/s, omega = 0.5 rad/s, both wheels within their 6.67 rad/s: R = 0.2 m.
  const MujocoPlant plant(burger(), 1);
  const Trace tr = drive(plant, Eigen::Vector2d(0.1, 0.5), 16.0);
  const Eigen::Vector3d c = fit_circle(tr, 2.0);
  EXPECT_NEAR(c[2], 0.2, 0.2 * 0.01) << "fitted radius " << c[2];
  const UnicycleState& last = tr.x.back();
  EXPECT_NEAR(last[3], 0.1, 0.1 * 0.01);
  EXPECT_NEAR(last[4], 0.5, 0.5 * 0.01);
  // On the circle, the robot stays on the ground: its centre is where the fit says.
  EXPECT_NEAR(c[0], 0.0, 0.01);
  EXPECT_NEAR(c[1], 0.2, 0.01);
}

TEST(MujocoPlant, StraightCommandGoesStraightAtTheCommandedSpeed) {
  const MujocoPlant plant(burger(), 1);
  const Trace tr = drive(plant, Eigen::Vector2d(0.2, 0.0), 3.0);
  EXPECT_NEAR(tr.x.back()[3], 0.2, 0.002);
  EXPECT_NEAR(tr.x.back()[1], 0.0, 1e-6);
  EXPECT_NEAR(tr.x.back()[2], 0.0, 1e-6);
}

/// The slope of v over [0.05, 0.15] s from rest under command (0.2, 0): the
/// acceleration once the robot has settled on its wheels.
double acceleration(const MujocoPlant& plant) {
  const Trace tr = drive(plant, Eigen::Vector2d(0.2, 0.0), 0.15);
  return (tr.x[149][3] - tr.x[49][3]) / 0.1;
}

/// The default model with motors limited to `torque` N m.
MujocoPlantSettings weak_motor(double torque) {
  MujocoPlantSettings s = burger();
  const std::string t = std::to_string(torque);
  s.model_file =
      variant("weak_motor_" + t, "forcerange=\"-1\\.4 1\\.4\"", "forcerange=\"-" + t + " " + t + "\"");
  return s;
}

TEST(MujocoPlant, TorqueSaturationLimitsTheAcceleration) {
  // Motors limited to 0.02 N m: from rest towards 0.2 m/s the servo asks for
  // kv * 6.06 rad/s = 0.30 N m and gets 0.02, so a rigid cart with wheels
  // accelerates at a = 2 tau / (r (m + 2 J / r^2)), m = 1.0 kg, J = 0.05 * 0.033^2 / 2
  // per wheel: 1.154 m/s^2. The Burger's chassis pitches onto its caster and takes
  // part of the torque: measured 8 % lower, so the bound is 10 %; the acceleration is
  // proportional to the torque limit (2 % between 0.01 and 0.02 N m).
  const double J = 0.5 * 0.05 * kR * kR;
  const double a = 2 * 0.02 / (kR * (1.0 + 2 * J / (kR * kR)));
  const double a02 = acceleration(MujocoPlant(weak_motor(0.02), 1));
  const double a01 = acceleration(MujocoPlant(weak_motor(0.01), 1));
  EXPECT_NEAR(a02, a, 0.10 * a) << "a at 0.02 N m";
  EXPECT_NEAR(a02 / a01, 2.0, 0.04) << a02 << " " << a01;
  // The stock 1.4 N m motor is not torque-limited there: it reaches 0.2 m/s at once.
  EXPECT_GT(drive(MujocoPlant(burger(), 1), Eigen::Vector2d(0.2, 0.0), 0.1).x.back()[3], 0.19);
}

TEST(MujocoPlant, PayloadSlowsATorqueLimitedRobot) {
  // The same 0.02 N m motor with 1 kg of payload from t = 0: the rigid-cart
  // a = 2 tau / (r (2.0 + 2 J / r^2)) = 0.591 m/s^2 (measured within 0.2 %: the heavier
  // robot pitches less), about half the unloaded robot's.
  MujocoPlantSettings s = weak_motor(0.02);
  const double bare = acceleration(MujocoPlant(s, 1));
  s.payload = {PayloadChange{0.0, 0, 1.0}};
  const double loaded = acceleration(MujocoPlant(s, 1));
  const double J = 0.5 * 0.05 * kR * kR;
  const double a = 2 * 0.02 / (kR * (2.0 + 2 * J / (kR * kR)));
  EXPECT_NEAR(loaded, a, 0.02 * a) << loaded;
  EXPECT_LT(loaded, 0.6 * bare) << bare << " " << loaded;
}

TEST(MujocoPlant, PayloadChangesAtRunTime) {
  // +1 kg at t = 0.1 s on the 0.02 N m motors: the acceleration over [0.05, 0.1] s is the
  // unloaded one, over [0.15, 0.25] s the rigid-cart 0.591 m/s^2 of the loaded robot.
  MujocoPlantSettings s = weak_motor(0.02);
  s.payload = {PayloadChange{0.1, 0, 1.0}};
  const Trace tr = drive(MujocoPlant(s, 1), Eigen::Vector2d(0.2, 0.0), 0.25);
  const double before = (tr.x[99][3] - tr.x[49][3]) / 0.05;
  const double after = (tr.x[249][3] - tr.x[149][3]) / 0.1;
  const double bare = acceleration(MujocoPlant(weak_motor(0.02), 1));
  EXPECT_NEAR(before, bare, 0.02 * bare) << before;
  const double J = 0.5 * 0.05 * kR * kR;
  const double a = 2 * 0.02 / (kR * (2.0 + 2 * J / (kR * kR)));
  EXPECT_NEAR(after, a, 0.03 * a) << after;
}

TEST(MujocoPlant, MotorGainOnOneWheelBendsAStraightCommandIntoAnArc) {
  // Right wheel gain 1.1 at w = v / r: omega = r (1.1 - 1) w / L = 0.0625 rad/s and
  // v = r (1 + 1.1) w / 2 = 0.105 m/s, an arc of radius 1.68 m.
  MujocoPlantSettings s = burger();
  s.motor_gain = Eigen::Vector2d(1.0, 1.1);
  const MujocoPlant plant(s, 1);
  const Trace tr = drive(plant, Eigen::Vector2d(0.1, 0.0), 6.0);
  const UnicycleState& last = tr.x.back();
  EXPECT_NEAR(last[4], 0.0625, 0.0625 * 0.02);
  EXPECT_NEAR(last[3], 0.105, 0.105 * 0.01);
  EXPECT_NEAR(fit_circle(tr, 1.0)[2], 0.105 / 0.0625, 0.03 * 0.105 / 0.0625);
}

TEST(MujocoPlant, MotorBiasTurnsARobotCommandedToStandStill) {
  // Bias +0.2 rad/s on the left wheel only: omega = -r 0.2 / L, v = r 0.2 / 2.
  MujocoPlantSettings s = burger();
  s.motor_bias = Eigen::Vector2d(0.2, 0.0);
  const MujocoPlant plant(s, 1);
  const UnicycleState last = drive(plant, Eigen::Vector2d::Zero(), 3.0).x.back();
  EXPECT_NEAR(last[4], -kR * 0.2 / kL, 0.02 * kR * 0.2 / kL);
  EXPECT_NEAR(last[3], kR * 0.2 / 2, 0.02 * kR * 0.2 / 2);
}

TEST(MujocoPlant, WornWheelsDriveSlowerByTheirRadius) {
  // Tyres 3 % smaller: the firmware still converts with r = 0.033, so v = 0.97 v_cmd.
  MujocoPlantSettings s = burger();
  s.wheel_radius_scale = Eigen::Vector2d(0.97, 0.97);
  const MujocoPlant plant(s, 1);
  const UnicycleState last = drive(plant, Eigen::Vector2d(0.2, 0.0), 3.0).x.back();
  EXPECT_NEAR(last[3], 0.97 * 0.2, 0.002);
}

TEST(MujocoPlant, SlipperyFloorLimitsTractionToMuG) {
  // mu = 0.02: no wheel can push harder than mu N, so a <= mu g = 0.196 m/s^2 while the
  // stiff servo spins the wheels up to their set-point: they slip.
  MujocoPlantSettings s = burger();
  s.floor_friction = 0.02;
  const MujocoPlant plant(s, 1);
  std::unique_ptr<PlantState> state;
  const Trace tr = drive(plant, Eigen::Vector2d(0.2, 0.0), 0.5, &state);
  const double v = tr.x.back()[3];
  EXPECT_LE(v, 0.02 * 9.81 * 0.5 * 1.05) << v;
  EXPECT_GE(v, 0.02 * 9.81 * 0.5 * 0.5) << v;
  const Eigen::Vector2d w = plant.wheel_speeds(*state, 0);
  EXPECT_GT(w.mean() * kR, 1.5 * v) << "the wheels slip";
}

TEST(MujocoPlant, RobotsDrivenIntoEachOtherTouchAndDoNotPass) {
  // Two Burgers 0.6 m apart on the x axis, driven head-on at 0.1 m/s for 5 s: their
  // chassis (0.138 m long) meet and stop each other.
  const MujocoPlant plant(burger(), 2);
  std::vector<UnicycleState> x0(2, UnicycleState::Zero());
  x0[1] << 0.6, 0.0, M_PI, 0.0, 0.0;
  auto state = plant.make_state(x0);
  const std::vector<Eigen::Vector2d> cmd(2, Eigen::Vector2d(0.1, 0.0));
  for (int k = 0; k < 5000; ++k) plant.step(*state, k * kDt, kDt, cmd);
  const double gap = plant.robot_state(*state, 1)[0] - plant.robot_state(*state, 0)[0];
  EXPECT_GT(gap, 0.138 - 0.005) << "the chassis interpenetrate";
  EXPECT_LT(gap, 0.2) << "they did not meet";
  EXPECT_GT(plant.robot_contact_steps(*state), 1000);
}

TEST(MujocoPlant, SameCommandsGiveBitIdenticalStates) {
  const MujocoPlant plant(burger(), 2);
  const Trace a = drive(plant, Eigen::Vector2d(0.15, 0.7), 1.0);
  const Trace b = drive(plant, Eigen::Vector2d(0.15, 0.7), 1.0);
  ASSERT_EQ(a.x.size(), b.x.size());
  for (std::size_t k = 0; k < a.x.size(); ++k) ASSERT_EQ(a.x[k], b.x[k]) << k;
}

TEST(MujocoPlant, ImpairmentSpreadsAreDrawnFromTheSeed) {
  MujocoPlantSettings s = burger();
  s.motor_gain_std = 0.05;
  s.wheel_radius_std = 0.01;
  s.seed = 7;
  const MujocoPlant a(s, 3), b(s, 3);
  s.seed = 8;
  const MujocoPlant c(s, 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(a.impairments(i).gain, b.impairments(i).gain);
    EXPECT_EQ(a.impairments(i).radius_scale, b.impairments(i).radius_scale);
    EXPECT_NE(a.impairments(i).gain, c.impairments(i).gain);
    EXPECT_EQ(a.impairments(i).bias, Eigen::Vector2d::Zero());  // its spread is 0
  }
  EXPECT_NE(a.impairments(0).gain, a.impairments(1).gain);
}

TEST(MujocoPlant, PlaceSetsThePoseAtRest) {
  const MujocoPlant plant(burger(), 1);
  auto state = plant.make_state(std::vector<UnicycleState>{UnicycleState::Zero()});
  UnicycleState x;
  x << 1.0, -2.0, 3.0, 0.0, 0.0;
  plant.place(*state, 0, x);
  const UnicycleState r = plant.robot_state(*state, 0);
  EXPECT_NEAR(r[0], 1.0, 1e-12);
  EXPECT_NEAR(r[1], -2.0, 1e-12);
  EXPECT_NEAR(r[2], 3.0, 1e-12);
  EXPECT_EQ(r[3], 0.0);
}

TEST(MujocoPlant, BadModelsAreOneLineNamingTheFile) {
  using testing::error_of;
  MujocoPlantSettings s = burger();
  s.model_file = "/nonexistent/burger.xml";
  std::string e = error_of([&] { MujocoPlant(s, 1); });
  EXPECT_EQ(e, "/nonexistent/burger.xml: cannot read the MJCF model file (missing or unreadable)");
  // The joint renamed, and the actuator moved to it: a model without left_wheel.
  s.model_file = variant("no_wheel", "\"left_wheel\"", "\"front_wheel\"");
  e = error_of([&] { MujocoPlant(s, 1); });
  EXPECT_NE(e.find(s.model_file + ": no joint \"left_wheel\""), std::string::npos) << e;
  s.model_file = variant("broken", "<actuator>", "<actuator");
  e = error_of([&] { MujocoPlant(s, 1); });
  EXPECT_NE(e.find(s.model_file + ": MuJoCo cannot load it: XML parse error"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  s = burger();
  s.timestep = 0.0;
  EXPECT_EQ(error_of([&] { MujocoPlant(s, 1); }), "timestep must be finite and > 0, got 0");
  s = burger();
  s.payload = {PayloadChange{1.0, 0, -5.0}};
  EXPECT_NE(error_of([&] { MujocoPlant(s, 1); }).find("chassis mass would become"), std::string::npos);
}

}  // namespace
}  // namespace rendezvous
