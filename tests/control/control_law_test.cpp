// ControlLaw: the one interface of a robot's law (issue 16 item 2), its first
// implementation AdaptiveLaw, and the reference simulator running a law per robot.

#include "rendezvous/control/control_law.hpp"

#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/control/adaptive_law.hpp"
#include "rendezvous/control/bearing_references.hpp"
#include "rendezvous/control/law_registry.hpp"
#include "rendezvous/fast/fast_simulator.hpp"
#include "rendezvous/sim/engine.hpp"
#include "rendezvous/model/point_mass.hpp"
#include "rendezvous/model/two_link_arm.hpp"
#include "rendezvous/model/unicycle.hpp"
#include "rendezvous/sim/simulator.hpp"
#include "sim/sim_fixtures.hpp"
#include "test_util.hpp"

namespace rendezvous {
namespace {

using testing::throws_with;

/// A law with no feedback from the bearings: tau = -c qd (damping only). Robots
/// at rest stay where they are.
class DampingLaw final : public ControlLaw {
 public:
  DampingLaw(std::shared_ptr<const RobotStructure> s, double c) : ControlLaw(s), c_(c) {}

 private:
  ControllerOutput do_compute(const Eigen::Ref<const Eigen::VectorXd>& x,
                              std::span<const NeighbourMeasurement> nbs,
                              const Eigen::Ref<const Eigen::VectorXd>& theta_hat) const override {
    BearingReferences r = bearing_references(structure(), x, nbs, theta_hat, "damping");
    ControllerOutput out;
    out.tau = -c_ * structure().qd(x);
    out.theta_hat_dot = Eigen::VectorXd::Zero(num_params());
    out.qd_r = r.qd_r;
    out.qdd_r = r.qdd_r;
    out.s = r.s;
    out.active_bearings = r.active_bearings;
    return out;
  }
  std::string do_name() const override { return "damping"; }
  double c_;
};

/// Returns a tau of the wrong size.
class BrokenLaw final : public ControlLaw {
 public:
  explicit BrokenLaw(std::shared_ptr<const RobotStructure> s) : ControlLaw(s) {}

 private:
  ControllerOutput do_compute(const Eigen::Ref<const Eigen::VectorXd>&,
                              std::span<const NeighbourMeasurement>,
                              const Eigen::Ref<const Eigen::VectorXd>&) const override {
    ControllerOutput out;
    out.tau = Eigen::VectorXd::Zero(3);
    return out;
  }
  std::string do_name() const override { return "broken"; }
};

TEST(ControlLaw, AdaptiveLawIsTheAdaptiveControllerBitForBit) {
  const SimulationSetup s = testing::experiment1(3, 1.0);
  const auto& model = s.robots[0].model;
  const AdaptiveRendezvousController ctrl(model, s.robots[0].gains);
  const AdaptiveLaw law(model, s.robots[0].gains);
  EXPECT_EQ(law.name(), "adaptive");
  Eigen::VectorXd x = s.robots[0].initial_state;
  x[3] = 0.3;
  x[4] = -0.7;
  const Eigen::VectorXd th = Eigen::Vector2d(1.1, 0.4);
  const std::vector<NeighbourMeasurement> nbs{{1.0, Eigen::Vector2d(0.6, 0.8),
                                               Eigen::Vector2d(0.1, -0.2)},
                                              {0.5, Eigen::Vector2d(-1.0, 0.0),
                                               Eigen::Vector2d(0.0, 0.3)}};
  const ControllerOutput a = ctrl.compute(x, nbs, th), b = law.compute(x, nbs, th);
  EXPECT_EQ(a.tau, b.tau);
  EXPECT_EQ(a.theta_hat_dot, b.theta_hat_dot);
  EXPECT_EQ(a.s, b.s);
  EXPECT_EQ(a.qd_r, Eigen::Vector2d(0.6 - 0.5, 0.8));  // (5) by hand
  EXPECT_EQ(a.active_bearings, 2);
}

TEST(ControlLaw, WrongOutputSizesAreReportedWithTheLawsName) {
  const auto model = std::make_shared<PointMassModel>(PointMassParameters{});
  const BrokenLaw law(model);
  EXPECT_TRUE(throws_with<InvalidArgument>(
      [&] { law.compute(Eigen::VectorXd::Zero(4), {}, Eigen::VectorXd::Zero(1)); },
      "control law 'broken': returned tau with 3 entries, expected 2"));
  EXPECT_TRUE(throws_with<InvalidArgument>([&] { DampingLaw(nullptr, 1.0); },
                                           "ControlLaw: robot structure is null"));
}

TEST(ControlLaw, ALawsWrongOutputEndsTheRunAsAnErrorNotAsDivergence) {
  // Only a non-finite value (NonFiniteValue) ends a run as diverged; a law that
  // breaks its interface is the caller's error and leaves Simulator::run.
  SimulationSetup s = testing::point_masses(3, 11, 0.3, 1.0);
  s.robots[1].law = std::make_shared<BrokenLaw>(s.robots[1].model);
  bool threw_invalid = false, threw_non_finite = false;
  try {
    Simulator(s).run();
  } catch (const NonFiniteValue&) {
    threw_non_finite = true;
  } catch (const InvalidArgument& e) {
    threw_invalid = std::string(e.what()).find("control law 'broken'") != std::string::npos;
  }
  EXPECT_TRUE(threw_invalid);
  EXPECT_FALSE(threw_non_finite);
}

TEST(ControlLaw, SimulatorWithTheDefaultAndAnExplicitAdaptiveLawGivesTheSameBits) {
  const SimulationSetup a = testing::experiment1(5, 2.0);
  SimulationSetup b = a;
  for (RobotSetup& r : b.robots) r.law = std::make_shared<AdaptiveLaw>(r.model, r.gains);
  const RunResult ra = Simulator(a).run(), rb = Simulator(b).run();
  ASSERT_EQ(ra.samples.size(), rb.samples.size());
  for (std::size_t k = 0; k < ra.samples.size(); ++k)
    for (std::size_t i = 0; i < a.robots.size(); ++i) {
      EXPECT_EQ(ra.samples[k].robots[i].x, rb.samples[k].robots[i].x);
      EXPECT_EQ(ra.samples[k].robots[i].theta_hat, rb.samples[k].robots[i].theta_hat);
    }
}

TEST(ControlLaw, SimulatorRunsTheLawOfEachRobot) {
  // Robot 0 gets the damping law: starting at rest it never moves, while the
  // others (adaptive law) do.
  SimulationSetup s = testing::point_masses(4, 11, 0.3, 1.0);
  s.robots[0].law = std::make_shared<DampingLaw>(s.robots[0].model, 2.0);
  const RunResult r = Simulator(s).run();
  ASSERT_EQ(r.summary.status, RunStatus::kOk);
  const auto& last = r.samples.back().robots;
  EXPECT_EQ(last[0].q, s.robots[0].model->q(s.robots[0].initial_state));
  EXPECT_GT((last[1].q - s.robots[1].model->q(s.robots[1].initial_state)).norm(), 0.05);
}

TEST(ControlLaw, OnlyTheReferenceEngineRunsAUserLaw) {
  SimulationSetup s = testing::point_masses(4, 11, 0.3, 0.5);
  s.output.record = false;
  EXPECT_TRUE(fast::FastSimulator::supports(s).supported);
  s.robots[2].law = std::make_shared<DampingLaw>(s.robots[2].model, 2.0);
  const fast::Support sup = fast::FastSimulator::supports(s);
  EXPECT_FALSE(sup.supported);
  EXPECT_EQ(sup.reason,
            "robots[2] has its own control law ('damping'), which only the "
            "reference engine runs");
  const RunResult r = run_simulation(s);
  EXPECT_EQ(r.engine, "reference");
  EXPECT_NE(r.engine_note.find("own control law"), std::string::npos);
  EngineOptions opt;
  opt.kind = EngineKind::kOptimised;
  EXPECT_TRUE(throws_with<InvalidArgument>([&] { run_simulation(s, opt); },
                                           "engine optimised: robots[2] has its own control law"));
}

TEST(ControlLaw, ValidateRejectsALawBuiltForAnotherModel) {
  SimulationSetup s = testing::point_masses(3, 2, 0.3, 0.5);
  s.robots[1].law = std::make_shared<AdaptiveLaw>(std::make_shared<UnicycleModel>(
                                                      UnicycleParameters::turtlebot3_burger()),
                                                  ControllerGains{});
  EXPECT_TRUE(throws_with<InvalidArgument>(
      [&] { s.validate(); },
      "robots[1].law: control law 'adaptive' is built for 2 coordinates and 2 parameters, the "
      "robot's model has 2 and 1"));
}

/// A random own state, theta_hat and `count` neighbours (unit bearings) for model m:
/// the inputs of the law-contract tests below.
struct LawInput {
  Eigen::VectorXd x, th;
  std::vector<NeighbourMeasurement> nbs;
};
LawInput random_law_input(const RobotModel& m, int count, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  LawInput in;
  in.x = Eigen::VectorXd::NullaryExpr(m.num_states(), [&] { return u(rng); });
  in.th = Eigen::VectorXd::NullaryExpr(m.num_params(), [&] { return u(rng); });
  in.nbs.resize(static_cast<std::size_t>(count));
  for (NeighbourMeasurement& n : in.nbs) {
    n.a_ij = std::abs(u(rng));
    n.g_ij = Eigen::VectorXd::NullaryExpr(m.num_dofs(), [&] { return u(rng); }).normalized();
    n.gd_ij = Eigen::VectorXd::NullaryExpr(m.num_dofs(), [&] { return u(rng); });
  }
  return in;
}

TEST(ControlLaw, ALawThatSaysItReturnsTheBearingReferencesReturnsThemBitForBit) {
  // The simulator's V (7) takes qd_r and s from bearing_references() alone for a law
  // whose returns_bearing_references() is true: such a law's compute() must return
  // exactly those of (5), for every model, neighbour count and theta_hat.
  const std::vector<std::shared_ptr<const RobotModel>> models{
      std::make_shared<PointMassModel>(PointMassParameters{}),
      std::make_shared<PointMassModel>(PointMassParameters{.dim = 3}),
      std::make_shared<UnicycleModel>(UnicycleParameters::turtlebot3_burger()),
      std::make_shared<TwoLinkArmModel>(TwoLinkArmParameters{})};
  std::mt19937_64 rng(11);
  std::vector<std::string> saying_so;
  for (const LawRegistration& reg : registered_laws()) {
    bool says = false;
    for (int trial = 0; trial < 40; ++trial) {
      const auto& m = models[static_cast<std::size_t>(trial) % models.size()];
      const LawContext ctx{m, ControllerGains{}, IsolatedPolicy::kDampToRest, m->theta()};
      const std::shared_ptr<const ControlLaw> law = reg.make(ctx);
      says = law->returns_bearing_references();
      if (!says) break;
      const LawInput in = random_law_input(*m, trial % 4, rng);
      const ControllerOutput out = law->compute(in.x, in.nbs, in.th);
      const BearingReferences r = bearing_references(*m, in.x, in.nbs, in.th, "test");
      EXPECT_EQ(out.qd_r, r.qd_r) << reg.name << " trial " << trial;
      EXPECT_EQ(out.qdd_r, r.qdd_r) << reg.name << " trial " << trial;
      EXPECT_EQ(out.s, r.s) << reg.name << " trial " << trial;
    }
    if (says) saying_so.push_back(reg.name);
  }
  // The built-in laws that take the short cut; a user's law does not unless it says so.
  EXPECT_EQ(saying_so, (std::vector<std::string>{"adaptive", "frozen", "kinematic"}));
  EXPECT_FALSE(DampingLaw(models[0], 1.0).returns_bearing_references());
}

TEST(ControlLaw, ALawThatNamesItsControllerOf4ReturnsThatControllersOutput) {
  // The reference's recorded samples evaluate tau of (4) in place with
  // adaptive_controller(): a law that names one must return its compute() unchanged.
  const std::vector<std::shared_ptr<const RobotModel>> models{
      std::make_shared<PointMassModel>(PointMassParameters{.dim = 3}),
      std::make_shared<UnicycleModel>(UnicycleParameters::turtlebot3_burger()),
      std::make_shared<TwoLinkArmModel>(TwoLinkArmParameters{})};
  std::mt19937_64 rng(13);
  std::vector<std::string> naming;
  for (const LawRegistration& reg : registered_laws()) {
    for (const auto& m : models) {
      const LawContext ctx{m, ControllerGains{3.0, 0.7}, IsolatedPolicy::kDampToRest, m->theta()};
      const std::shared_ptr<const ControlLaw> law = reg.make(ctx);
      const AdaptiveRendezvousController* c = law->adaptive_controller();
      if (!c) break;
      if (m == models.front()) naming.push_back(reg.name);
      const LawInput in = random_law_input(*m, 2, rng);
      const ControllerOutput a = law->compute(in.x, in.nbs, in.th), b = c->compute(in.x, in.nbs, in.th);
      EXPECT_EQ(a.tau, b.tau) << reg.name;
      EXPECT_EQ(a.theta_hat_dot, b.theta_hat_dot) << reg.name;
      EXPECT_EQ(a.s, b.s) << reg.name;
    }
  }
  EXPECT_EQ(naming, std::vector<std::string>{"adaptive"});
  EXPECT_EQ(DampingLaw(models[0], 1.0).adaptive_controller(), nullptr);
}

}  // namespace
}  // namespace rendezvous
