// A run set up in code, not read from a file, written as a scenario that reruns it bit
// for bit (scenario_from_setup, emit_resolved), and the model registry behind it
// (src/io/model_scenario.hpp): every model's map is read and written by its own entry.

#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/control/law_registry.hpp"
#include "rendezvous/io/scenario.hpp"
#include "rendezvous/model/point_mass.hpp"
#include "rendezvous/model/two_link_arm.hpp"
#include "rendezvous/model/unicycle.hpp"
#include "rendezvous/sim/simulator.hpp"
#include "sim/sim_fixtures.hpp"

namespace rendezvous {
namespace {

/// Bit-for-bit equality of two runs' recorded samples and of the summary's outcome.
void expect_same_run(const RunResult& a, const RunResult& b) {
  ASSERT_EQ(a.samples.size(), b.samples.size());
  ASSERT_FALSE(a.samples.empty());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    const TeamSample& x = a.samples[k];
    const TeamSample& y = b.samples[k];
    ASSERT_EQ(x.t, y.t) << k;
    ASSERT_EQ(x.total_distance, y.total_distance) << "t = " << x.t;
    ASSERT_EQ(x.robots.size(), y.robots.size());
    for (std::size_t i = 0; i < x.robots.size(); ++i) {
      ASSERT_EQ(x.robots[i].x, y.robots[i].x) << "t = " << x.t << ", robot " << i;
      ASSERT_EQ(x.robots[i].theta_hat, y.robots[i].theta_hat) << "t = " << x.t << ", robot " << i;
      ASSERT_EQ(x.robots[i].tau, y.robots[i].tau) << "t = " << x.t << ", robot " << i;
    }
  }
  EXPECT_EQ(a.summary.rendezvous_time, b.summary.rendezvous_time);
  EXPECT_EQ(a.summary.final_total_distance, b.summary.final_total_distance);
  EXPECT_EQ(a.summary.sensor_samples, b.summary.sensor_samples);
}

/// A team no file describes: a Burger with its own mass and footprint, a point mass with
/// drag, gains per robot, a weighted graph, noisy sampled bearings seeded, a relocation.
SimulationSetup mixed_setup_in_code() {
  SimulationSetup s;
  UnicycleParameters up = UnicycleParameters::turtlebot3_burger();
  up.mass = 1.3;
  auto uni = std::make_shared<UnicycleModel>(up);
  PointMassParameters pp;
  pp.mass = 0.7;
  pp.drag = 0.2;
  auto pm = std::make_shared<PointMassModel>(pp);
  const auto robot = [](std::string name, std::shared_ptr<const RobotModel> m,
                        const Eigen::VectorXd& pose, ControllerGains g) {
    RobotSetup r;
    r.name = std::move(name);
    r.model = std::move(m);
    r.gains = g;
    r.initial_state = r.model->rest_state(pose);
    r.initial_theta_hat = Eigen::VectorXd::Constant(r.model->num_params(), 0.1);
    return r;
  };
  s.robots.push_back(robot("burger", uni, Eigen::Vector3d(0.0, 0.0, 0.3), {4.0, 0.5}));
  s.robots.back().footprint_radius = 0.09;
  s.robots.push_back(robot("puck", pm, Eigen::Vector2d(2.0, 0.5), {2.0, 0.25}));
  s.robots.push_back(robot("burger2", uni, Eigen::Vector3d(1.0, 2.0, -1.0), {5.0, 0.5}));
  s.graph = std::make_shared<SensingGraph>(3, std::vector<Edge>{{0, 1, 1.5}, {1, 2, 0.5}, {0, 2}});
  s.sensing.delta = 0.4;
  s.realism.sensing.noise_std_deg = 2.0;
  s.realism.sensing.sample_rate_hz = 100.0;
  s.realism.seed = 42;
  s.events.push_back({1.5, 1, Eigen::Vector2d(3.0, -1.0)});
  s.stop.duration = 3.0;
  s.output.rate_hz = 50.0;
  return s;
}

TEST(ScenarioFromSetup, ASetupBuiltInCodeIsWrittenAsAScenarioThatRerunsItBitForBit) {
  const SimulationSetup setup = mixed_setup_in_code();
  const RunResult first = Simulator(setup).run();

  const Scenario sc = scenario_from_setup(setup, "mixed", "built in a test");
  EXPECT_EQ(sc.seed, 42u);
  const std::string text = emit_resolved(sc);
  EXPECT_NE(text.find("type: unicycle"), std::string::npos) << text;
  EXPECT_NE(text.find("type: point_mass"), std::string::npos) << text;
  const Scenario again = parse_scenario_text(text, {}, "mixed.yaml");
  EXPECT_EQ(again.name, "mixed");
  EXPECT_EQ(again.setup.robots.at(0).footprint_radius, 0.09);
  EXPECT_EQ(again.setup.robots.at(1).gains.gamma, 0.25);
  expect_same_run(first, Simulator(again.setup).run());
  // And the file is a fixed point: resolving what it gives writes it again.
  EXPECT_EQ(emit_resolved(again), text);
}

TEST(ScenarioFromSetup, AScenarioWithoutAResolvedTreeIsWrittenFromItsSetup) {
  Scenario sc;  // as a program fills one in by hand
  sc.name = "by_hand";
  sc.setup = testing::experiment1(3, 2.0);
  const std::string text = emit_resolved(sc);
  EXPECT_EQ(text, emit_resolved(scenario_from_setup(sc.setup, "by_hand")));
  expect_same_run(Simulator(sc.setup).run(), Simulator(parse_scenario_text(text).setup).run());
}

TEST(ScenarioFromSetup, ARegisteredLawIsNamedByItsTypeAndRerunsTheSame) {
  SimulationSetup s = testing::experiment1(5, 2.0);
  for (RobotSetup& r : s.robots) {
    r.law = make_law("frozen", LawContext{r.model, r.gains, s.isolated, r.model->theta()});
  }
  const Scenario sc = scenario_from_setup(s);
  EXPECT_NE(emit_resolved(sc).find("law: frozen"), std::string::npos);
  expect_same_run(Simulator(s).run(), Simulator(parse_scenario_text(emit_resolved(sc)).setup).run());
}

/// A law of the user's own that calls itself "adaptive": the type tells it apart.
class Impostor final : public ControlLaw {
 public:
  explicit Impostor(std::shared_ptr<const RobotStructure> s) : ControlLaw(std::move(s)) {}

 private:
  ControllerOutput do_compute(const Eigen::Ref<const Eigen::VectorXd>&,
                              std::span<const NeighbourMeasurement>,
                              const Eigen::Ref<const Eigen::VectorXd>& theta_hat) const override {
    ControllerOutput o;
    o.tau = Eigen::VectorXd::Zero(num_dofs());
    o.theta_hat_dot = Eigen::VectorXd::Zero(theta_hat.size());
    return o;
  }
  std::string do_name() const override { return "adaptive"; }
};

std::string error_of(const SimulationSetup& s) {
  try {
    scenario_from_setup(s);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ScenarioFromSetup, WhatNoScenarioFileCanHoldIsOneErrorLineNamingTheRobot) {
  SimulationSetup s = testing::experiment1(1, 1.0);
  s.robots[2].law = std::make_shared<Impostor>(s.robots[2].model);
  EXPECT_EQ(error_of(s),
            "robots[2]: runs the law 'adaptive', which is not a registered law "
            "(adaptive, frozen, known, kinematic): no scenario file can name it");

  s.robots[2].law = make_law("frozen", LawContext{s.robots[2].model, s.robots[2].gains, s.isolated,
                                                  s.robots[2].model->theta()});
  EXPECT_EQ(error_of(s),
            "robots[2]: runs the law 'frozen' and robots[0] 'adaptive': a scenario "
            "file gives every robot one controller.law");
}

TEST(ScenarioFromSetup, AnArmMadeFromThetaAloneCannotBeWrittenAndSaysSo) {
  SimulationSetup s = testing::point_masses(3, 1, 0.1, 1.0);
  auto arm = std::make_shared<TwoLinkArmModel>(
      TwoLinkArmModel::from_theta(Eigen::Vector<double, 5>(1.0, 0.5, 0.3, 2.0, 1.0), 1.0, 9.81));
  for (RobotSetup& r : s.robots) {
    r.model = arm;
    r.initial_state = arm->rest_state(Eigen::Vector2d(0.1 * (&r - &s.robots[0]), 0.2));
    r.initial_theta_hat = Eigen::VectorXd::Zero(arm->num_params());
  }
  const std::string e = error_of(s);
  EXPECT_NE(e.find("two_link_arm: a model without parameters cannot be written"), std::string::npos)
      << e;
  Scenario sc;
  sc.setup = s;
  EXPECT_TRUE(emit_resolved(sc).starts_with(
      "# This run was set up in code, and no scenario file can reproduce it:\n# "))
      << emit_resolved(sc);
}

// Every model type: a map with every parameter off its default reads, writes back and
// reads again to the same model (the registry's parse and resolve agree).
TEST(ModelRegistry, EveryModelReadsWhatItWritesWithEveryParameterOffItsDefault) {
  const std::vector<std::string> models = {
      "{type: unicycle, mass: 1.3, inertia: 0.004, head_offset: -0.07, wheel_separation: 0.2, "
      "wheel_radius: 0.04, max_linear_speed: 0.3, max_angular_speed: 3}",
      "{type: point_mass, dim: 3, mass: 0.7, gravity: 1.62, drag: 0.2, drag_unknown: true}",
      "{type: two_link_arm, m1: 1.1, m2: 0.9, l1: 0.8, l2: 0.6, lc1: 0.4, lc2: 0.3, I1: 0.05, "
      "I2: 0.04, gravity: 9.0}",
      "{type: underwater_vehicle, mass: 9, added_mass: [1, 2, 3], linear_damping: [4, 5, 6], "
      "quadratic_damping: [7, 8, 9.5], weight: 88.3, buoyancy: 90.1}"};
  for (const std::string& m : models) {
    const bool three_d =
        m.find("dim: 3") != std::string::npos || m.find("underwater") != std::string::npos;
    const bool arm = m.find("two_link_arm") != std::string::npos;
    const std::string pose = arm ? "[0.1, 0.2]" : three_d ? "[0, 0, 1]" : "[0, 0, 0]";
    const std::string pose2 = arm ? "[0.5, -0.2]" : three_d ? "[1, 1, 1]" : "[1, 1, 0]";
    const std::string text = "robots:\n  - {name: a, model: " + m + ", initial_pose: " + pose +
                             "}\n  - {name: b, model: " + m + ", initial_pose: " + pose2 +
                             "}\ngraph: {type: path}\nsimulation: {duration: 0.1}\n";
    const Scenario first = parse_scenario_text(text);
    const std::string resolved = emit_resolved(first);
    const Scenario again = parse_scenario_text(resolved);
    EXPECT_EQ(again.setup.robots[0].model->theta(), first.setup.robots[0].model->theta()) << m;
    EXPECT_EQ(again.setup.robots[0].model->name(), first.setup.robots[0].model->name());
    EXPECT_EQ(emit_resolved(again), resolved) << m;
    EXPECT_EQ(emit_resolved(scenario_from_setup(first.setup, first.name)), resolved) << m;
  }
}

}  // namespace
}  // namespace rendezvous
