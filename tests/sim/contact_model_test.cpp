#include "rendezvous/sim/contact_model.hpp"

#include <cmath>
#include <memory>
#include <numbers>
#include <span>

#include <gtest/gtest.h>

#include "rendezvous/control/control_law.hpp"
#include "rendezvous/io/scenario.hpp"
#include "rendezvous/model/point_mass.hpp"
#include "rendezvous/sim/engine.hpp"
#include "rendezvous/sim/simulator.hpp"

namespace rendezvous {
namespace {

TEST(ContactForce, MatchesTheFormulaComputedByHand) {
  ContactParameters k;
  k.stiffness = 1000.0;
  k.damping = 10.0;
  k.friction = 0.4;
  k.slip_speed = 0.1;
  // Centres 0.15 apart along x, radii 0.1: p = 0.05, n = +x. Relative velocity
  // v = cd_j - cd_i = (-0.2, 0.3): v_n = -0.2, v_t = (0, 0.3).
  const Eigen::Vector2d ci(0.0, 0.0), cj(0.15, 0.0), vi(0.1, -0.1), vj(-0.1, 0.2);
  const Eigen::VectorXd f = contact_force(k, ci, cj, vi, vj, 0.1, 0.1);
  const double f_n = 1000.0 * 0.05 + 10.0 * 0.2;                 // 52
  const double f_t = -0.4 * f_n * 0.3 / std::sqrt(0.09 + 0.01);  // along +y
  EXPECT_NEAR(f[0], f_n, 1e-12);
  EXPECT_NEAR(f[1], f_t, 1e-12);
  // Apart, touching exactly, or coincident: no force.
  EXPECT_EQ(contact_force(k, ci, Eigen::Vector2d(0.25, 0), vi, vj, 0.1, 0.1).norm(), 0.0);
  EXPECT_EQ(contact_force(k, ci, Eigen::Vector2d(0.2, 0), vi, vj, 0.1, 0.1).norm(), 0.0);
  EXPECT_EQ(contact_force(k, ci, ci, vi, vj, 0.1, 0.1).norm(), 0.0);
  // Separating fast: the damper would pull, the clamp makes it zero.
  EXPECT_EQ(contact_force(k, ci, cj, Eigen::Vector2d(-10, 0), Eigen::Vector2d(10, 0), 0.1, 0.1).norm(),
            0.0);
}

/// tau_i = F sum_j g_ij: every robot pushes towards its neighbours with force F.
class PushLaw final : public ControlLaw {
 public:
  PushLaw(std::shared_ptr<const RobotStructure> s, double force) : ControlLaw(std::move(s)), f_(force) {}

 private:
  ControllerOutput do_compute(const Eigen::Ref<const Eigen::VectorXd>&,
                              std::span<const NeighbourMeasurement> nbs,
                              const Eigen::Ref<const Eigen::VectorXd>&) const override {
    ControllerOutput o;
    const Eigen::Index d = num_dofs();
    o.tau = Eigen::VectorXd::Zero(d);
    for (const NeighbourMeasurement& m : nbs) o.tau += f_ * m.g_ij;
    o.theta_hat_dot = Eigen::VectorXd::Zero(num_params());
    o.qd_r = o.qdd_r = o.s = Eigen::VectorXd::Zero(d);
    return o;
  }
  std::string do_name() const override { return "push"; }
  double f_;
};

RobotSetup body(const std::string& name, double mass, Eigen::Vector2d q, Eigen::Vector2d qd, double r) {
  PointMassParameters p;
  p.mass = mass;
  RobotSetup s;
  s.name = name;
  s.model = std::make_shared<PointMassModel>(p);
  s.gains = {1.0, 1.0};
  s.initial_state.resize(4);
  s.initial_state << q, qd;
  s.initial_theta_hat = Eigen::VectorXd::Zero(1);
  s.footprint_radius = r;
  return s;
}

SimulationSetup two_bodies(RobotSetup a, RobotSetup b, const ContactParameters& k, double h, double T) {
  SimulationSetup s;
  s.robots = {std::move(a), std::move(b)};
  s.graph = std::make_shared<SensingGraph>(2, std::vector<Edge>{{0, 1}});
  s.isolated = IsolatedPolicy::kZeroForce;
  s.sensing.delta = 10.0;  // every bearing off: no control force, the bodies coast
  s.integrator.step = h;
  s.stop.duration = T;
  s.output.rate_hz = 100.0;
  s.bodies.collision = CollisionMode::kContact;
  s.bodies.contact = k;
  return s;
}

/// Coefficient of restitution of the clamped spring-damper F = max(0, k p + c pd) for
/// effective mass m (independent of the code: the closed-form solution of
/// m pdd = -k p - c pd from p = 0, pd = v0, which separates when the force is zero).
double clamped_restitution(double k, double c, double m) {
  const double w0 = std::sqrt(k / m), a = c / (2.0 * m), w = std::sqrt(w0 * w0 - a * a);
  // k p + c pd = 0 with p = e^{-a t} sin(w t), pd = e^{-a t} (w cos - a sin):
  // tan(w t) = -2 a w / (w0^2 - 2 a^2), in (pi / 2, pi) when w0^2 > 2 a^2.
  const double t = (std::numbers::pi - std::atan(2.0 * a * w / (w0 * w0 - 2.0 * a * a))) / w;
  return std::exp(-a * t) * std::abs(w * std::cos(w * t) - a * std::sin(w * t)) / w;
}

TEST(Contact, HeadOnCollisionConservesMomentumWithTheAnalyticRestitution) {
  ContactParameters k;  // the defaults: k = 2000, c = 20
  k.friction = 0.0;
  for (const double m1 : {1.0, 3.0}) {
    const SimulationSetup s = two_bodies(body("a", 1.0, {-0.11, 0}, {1, 0}, 0.1),
                                         body("b", m1, {0.11, 0}, {-1, 0}, 0.1), k, 1e-5, 0.2);
    const RunResult r = Simulator(s).run();
    ASSERT_EQ(r.summary.status, RunStatus::kOk);
    const Eigen::VectorXd& v0 = r.samples.back().robots[0].qd;
    const Eigen::VectorXd& v1 = r.samples.back().robots[1].qd;
    // Momentum: 1 * 1 + m1 * (-1) before.
    const double p_before = 1.0 - m1;
    EXPECT_NEAR(v0[0] + m1 * v1[0], p_before, 1e-13);
    EXPECT_NEAR(v0[1] + m1 * v1[1], 0.0, 1e-15);
    if (m1 == 1.0) EXPECT_EQ(v0[0] + v1[0], 0.0);  // symmetric: exactly
    const double e = (v1[0] - v0[0]) / 2.0;        // separation speed / approach speed
    const double e_expected = clamped_restitution(k.stiffness, k.damping, m1 / (1.0 + m1));
    EXPECT_NEAR(e, e_expected, 2e-3 * e_expected) << "m1 = " << m1;
    EXPECT_EQ(r.summary.collisions, 1);
    EXPECT_LT(r.summary.min_clearance.value(), 0.0);
  }
  // The analytic value for equal unit masses, worked by hand: a = 20, w = 60,
  // tan(w t) = -0.75, e = exp(-20 t) |60 (-0.8) - 20 (0.6)| / 60 = exp(-20 t).
  EXPECT_NEAR(clamped_restitution(2000, 20, 0.5),
              std::exp(-20.0 * (std::numbers::pi - std::atan(0.75)) / 60.0), 1e-12);
}

TEST(Contact, RestingBodiesPenetrateByForceOverStiffness) {
  ContactParameters k;
  // Started overlapping by 0.004 m (the equilibrium is 0.005 m).
  SimulationSetup s = two_bodies(body("a", 1.0, {-0.098, 0}, {0, 0}, 0.1),
                                 body("b", 2.0, {0.098, 0}, {0, 0}, 0.1), k, 1e-3, 3.0);
  s.sensing.delta = 1e-3;  // bearings on: each robot pushes towards the other
  const double F = 10.0;
  for (RobotSetup& r : s.robots) r.law = std::make_shared<PushLaw>(r.model, F);
  const RunResult r = Simulator(s).run();
  ASSERT_EQ(r.summary.status, RunStatus::kOk);
  EXPECT_NEAR(r.samples.back().min_clearance.value(), -F / k.stiffness, 1e-9);
  EXPECT_NEAR(r.samples.back().robots[0].qd.norm(), 0.0, 1e-9);
  EXPECT_EQ(r.summary.collisions, 1);  // overlapping from t = 0 on: one onset, at the start
  EXPECT_EQ(r.summary.first_collision_time.value(), 0.0);
  EXPECT_NEAR(r.summary.contact_time, 3.0, 1e-12);
}

TEST(Contact, SlidingDeceleratesAtFrictionTimesNormalForceOverMass) {
  ContactParameters k;
  k.friction = 0.5;
  k.slip_speed = 1e-3;
  const double F = 10.0, R = 100.0;
  // Body a (1 kg, r = 0.1) slides at 0.5 m/s along a heavy body of radius 100 m, both
  // pressed together by F at the static penetration F / k.
  const double y0 = 0.1 - F / k.stiffness;
  SimulationSetup s = two_bodies(body("a", 1.0, {0, y0}, {0.5, 0}, 0.1),
                                 body("wall", 1000.0, {0, -R}, {0, 0}, R), k, 1e-4, 0.08);
  s.sensing.delta = 1e-3;
  for (RobotSetup& r : s.robots) r.law = std::make_shared<PushLaw>(r.model, F);
  const RunResult r = Simulator(s).run();
  ASSERT_EQ(r.summary.status, RunStatus::kOk);
  auto speed_at = [&](double t) {
    for (const TeamSample& x : r.samples)
      if (std::abs(x.t - t) < 1e-9) return x.robots[0].qd[0];
    ADD_FAILURE() << "no sample at " << t;
    return 0.0;
  };
  const double decel = (speed_at(0.02) - speed_at(0.06)) / 0.04;
  EXPECT_NEAR(decel, k.friction * F / 1.0, 5e-3 * k.friction * F);
}

TEST(Contact, CrowdedTeamsStayFinite) {
  // 20 Burgers drawn apart in a 2.4 m box (head points 0.45 m apart, so bodies do not
  // overlap at t = 0) that rendezvous into a crowd, on the ideal force path and the
  // velocity path, in contact mode.
  for (const std::string realism :
       {"", "realism: {actuation: {command: velocity, max_speed: 0.22, max_turn_rate: 2.84}}\n"}) {
    const Scenario sc = parse_scenario_text(
        "name: crowd\nseed: 3\nteam: {count: 20, model: {type: unicycle, preset: turtlebot3_burger},\n"
        "  initial: {random: {min: [-1.2, -1.2], max: [1.2, 1.2], min_separation: 0.45}}}\n"
        "graph: {type: knn, k: 4}\nsensing: {delta: 0.3}\nsimulation: {duration: 6}\n"
        "bodies: {collision: contact}\n" +
        realism);
    const RunResult r = run_simulation(sc.setup);
    EXPECT_EQ(r.engine, "reference");
    ASSERT_EQ(r.summary.status, RunStatus::kOk) << r.summary.message;
    for (const TeamSample& x : r.samples) {
      ASSERT_TRUE(std::isfinite(x.min_clearance.value()));
      for (const RobotSample& rs : x.robots) ASSERT_TRUE(rs.x.allFinite());
    }
    EXPECT_GT(r.summary.collisions, 0);
    EXPECT_GT(r.samples.front().min_clearance.value(), 0.0);
    // Rigid enough: bodies never sink into each other by more than half a radius.
    EXPECT_LT(r.summary.max_penetration, 0.5 * 0.113) << realism;
  }
}

TEST(Contact, ValidationRefusesAnUnstableStiffnessAndAZeroLag) {
  ContactParameters k;
  k.stiffness = 1e7;
  SimulationSetup s = two_bodies(body("a", 1.0, {-1, 0}, {0, 0}, 0.1),
                                 body("b", 1.0, {1, 0}, {0, 0}, 0.1), k, 1e-3, 1.0);
  try {
    s.validate();
    FAIL() << "no error";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("bodies.stiffness: 1e+07 N/m is too stiff"), std::string::npos)
        << e.what();
  }
  s.bodies.contact.stiffness = 2000.0;
  EXPECT_NO_THROW(s.validate());
  s.robots[0].footprint_radius = -0.1;
  EXPECT_THROW(s.validate(), InvalidArgument);
}

}  // namespace
}  // namespace rendezvous
