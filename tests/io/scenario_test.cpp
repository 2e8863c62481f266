#include "rendezvous/io/scenario.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/model/point_mass.hpp"
#include "rendezvous/model/two_link_arm.hpp"
#include "rendezvous/model/underwater_vehicle.hpp"
#include "rendezvous/model/unicycle.hpp"
#include "test_util.hpp"

namespace rendezvous {
namespace {

// Three planar point masses on a ring: the smallest valid scenario.
const std::string kBase = R"(
name: base
robots:
  - {name: a, model: {type: point_mass}, initial_pose: [0, 0]}
  - {name: b, model: {type: point_mass, mass: 2}, initial_pose: [1, 0]}
  - {name: c, model: {type: unicycle}, initial_pose: [0, 1, 0.5]}
graph: {type: ring}
)";

const std::string kTeam = R"(
name: team
seed: 11
team:
  count: 6
  name_prefix: tb3_
  model: {type: unicycle, preset: turtlebot3_burger}
  initial: {random: {min: [-2.5, -2.5], max: [2.5, 2.5], min_separation: 0.8}}
graph: {type: ring}
)";

Scenario parse(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return parse_scenario_text(text, overrides, "scenario.yaml");
}

/// The exact message of the ScenarioError thrown by parsing, or "" if none.
std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parse(text, overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

std::vector<std::string> scenario_files() {
  std::vector<std::string> files;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(RENDEZVOUS_SOURCE_DIR) + "/scenarios")) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// ---------------------------------------------------------------------------
// Setup equality, field by field (SimulationSetup has no operator==).
// ---------------------------------------------------------------------------

void expect_same_model(const RobotModel& a, const RobotModel& b, const std::string& where) {
  SCOPED_TRACE(where);
  ASSERT_EQ(a.name(), b.name());
  EXPECT_EQ(a.theta(), b.theta());
  if (const auto* ua = dynamic_cast<const UnicycleModel*>(&a)) {
    const auto& pa = ua->parameters();
    const auto& pb = dynamic_cast<const UnicycleModel&>(b).parameters();
    EXPECT_EQ(pa.mass, pb.mass);
    EXPECT_EQ(pa.inertia, pb.inertia);
    EXPECT_EQ(pa.head_offset, pb.head_offset);
    EXPECT_EQ(pa.wheel_separation, pb.wheel_separation);
    EXPECT_EQ(pa.wheel_radius, pb.wheel_radius);
    EXPECT_EQ(pa.max_linear_speed, pb.max_linear_speed);
    EXPECT_EQ(pa.max_angular_speed, pb.max_angular_speed);
  } else if (const auto* ma = dynamic_cast<const PointMassModel*>(&a)) {
    const auto& pa = ma->parameters();
    const auto& pb = dynamic_cast<const PointMassModel&>(b).parameters();
    EXPECT_EQ(pa.dim, pb.dim);
    EXPECT_EQ(pa.mass, pb.mass);
    EXPECT_EQ(pa.gravity, pb.gravity);
    EXPECT_EQ(pa.drag, pb.drag);
    EXPECT_EQ(pa.drag_unknown, pb.drag_unknown);
  } else if (const auto* va = dynamic_cast<const UnderwaterVehicleModel*>(&a)) {
    const auto& pa = va->parameters();
    const auto& pb = dynamic_cast<const UnderwaterVehicleModel&>(b).parameters();
    EXPECT_EQ(pa.mass, pb.mass);
    EXPECT_EQ(pa.added_mass, pb.added_mass);
    EXPECT_EQ(pa.linear_damping, pb.linear_damping);
    EXPECT_EQ(pa.quadratic_damping, pb.quadratic_damping);
    EXPECT_EQ(pa.weight, pb.weight);
    EXPECT_EQ(pa.buoyancy, pb.buoyancy);
  } else {
    const auto& aa = dynamic_cast<const TwoLinkArmModel&>(a);
    const auto& ab = dynamic_cast<const TwoLinkArmModel&>(b);
    ASSERT_TRUE(aa.parameters() && ab.parameters());
    const auto& pa = *aa.parameters();
    const auto& pb = *ab.parameters();
    for (auto [x, y] : {std::pair{pa.m1, pb.m1},
                        {pa.m2, pb.m2},
                        {pa.l1, pb.l1},
                        {pa.l2, pb.l2},
                        {pa.lc1, pb.lc1},
                        {pa.lc2, pb.lc2},
                        {pa.I1, pb.I1},
                        {pa.I2, pb.I2},
                        {pa.gravity, pb.gravity}}) {
      EXPECT_EQ(x, y);
    }
  }
}

void expect_same_setup(const SimulationSetup& a, const SimulationSetup& b) {
  ASSERT_EQ(a.robots.size(), b.robots.size());
  for (std::size_t i = 0; i < a.robots.size(); ++i) {
    const RobotSetup& ra = a.robots[i];
    const RobotSetup& rb = b.robots[i];
    EXPECT_EQ(ra.name, rb.name);
    expect_same_model(*ra.model, *rb.model, "robot " + ra.name);
    EXPECT_EQ(ra.gains.k_c, rb.gains.k_c);
    EXPECT_EQ(ra.gains.gamma, rb.gains.gamma);
    EXPECT_EQ(ra.initial_state, rb.initial_state) << ra.name;
    EXPECT_EQ(ra.initial_theta_hat, rb.initial_theta_hat) << ra.name;
  }
  ASSERT_EQ(a.graph->num_nodes(), b.graph->num_nodes());
  ASSERT_EQ(a.graph->num_edges(), b.graph->num_edges());
  for (int e = 0; e < a.graph->num_edges(); ++e) {
    const Edge& ea = a.graph->edges()[static_cast<std::size_t>(e)];
    const Edge& eb = b.graph->edges()[static_cast<std::size_t>(e)];
    EXPECT_EQ(ea.i, eb.i);
    EXPECT_EQ(ea.j, eb.j);
    EXPECT_EQ(ea.weight, eb.weight);
  }
  EXPECT_EQ(a.graph->options().allow_disconnected, b.graph->options().allow_disconnected);
  EXPECT_EQ(a.sensing.delta, b.sensing.delta);
  EXPECT_EQ(a.sensing.coincidence, b.sensing.coincidence);
  EXPECT_EQ(a.sensing.coincidence_radius, b.sensing.coincidence_radius);
  EXPECT_EQ(a.integrator.kind, b.integrator.kind);
  EXPECT_EQ(a.integrator.step, b.integrator.step);
  EXPECT_EQ(a.integrator.rtol, b.integrator.rtol);
  EXPECT_EQ(a.integrator.atol, b.integrator.atol);
  EXPECT_EQ(a.integrator.min_step, b.integrator.min_step);
  EXPECT_EQ(a.integrator.max_step, b.integrator.max_step);
  EXPECT_EQ(a.controller.mode, b.controller.mode);
  EXPECT_EQ(a.controller.rate_hz, b.controller.rate_hz);
  EXPECT_EQ(a.isolated, b.isolated);
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t k = 0; k < a.events.size(); ++k) {
    EXPECT_EQ(a.events[k].time, b.events[k].time);
    EXPECT_EQ(a.events[k].robot, b.events[k].robot);
    EXPECT_EQ(a.events[k].pose, b.events[k].pose);
  }
  EXPECT_EQ(a.stop.duration, b.stop.duration);
  EXPECT_EQ(a.stop.rendezvous_hold_s, b.stop.rendezvous_hold_s);
  EXPECT_EQ(a.stop.divergence_bound, b.stop.divergence_bound);
  EXPECT_EQ(a.output.rate_hz, b.output.rate_hz);
  EXPECT_EQ(a.output.record, b.output.record);
}

void expect_round_trip(const Scenario& sc) {
  const std::string text = emit_resolved(sc);
  const Scenario again = parse_scenario_text(text, {}, "resolved.yaml");
  EXPECT_EQ(again.name, sc.name);
  EXPECT_EQ(again.description, sc.description);
  EXPECT_EQ(again.seed, sc.seed);
  expect_same_setup(sc.setup, again.setup);
  EXPECT_EQ(emit_resolved(again), text) << "emit_resolved is not idempotent";
}

// ---------------------------------------------------------------------------
// Error paths: the message text is part of the interface.
// ---------------------------------------------------------------------------

TEST(ScenarioErrors, MalformedYamlNamesFileLineAndColumn) {
  const std::string msg = error_of("name: x\nrobots:\n  - {name: a, model: [\n");
  EXPECT_TRUE(std::regex_match(msg, std::regex(R"(scenario\.yaml:\d+:\d+: malformed YAML: .+)"))) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos);
}

TEST(ScenarioErrors, MissingFileNamesPathAndReason) {
  EXPECT_TRUE(testing::throws_with<ScenarioError>(
      [] { load_scenario("/nonexistent/dir/x.yaml"); },
      "/nonexistent/dir/x.yaml: cannot read scenario: No such file or directory"));
}

TEST(ScenarioErrors, UnknownKeyIsReportedWithItsFullPath) {
  EXPECT_EQ(error_of(kBase + "controller: {kc: 1}\n"),
            "controller.kc: unknown key; did you mean k_c? (expected one of: k_c, gamma, timing, "
            "rate_hz, isolated, law)");
  EXPECT_EQ(error_of(kBase + "colour: red\n").rfind("colour: unknown key (expected one of: name,", 0),
            0u);
  EXPECT_EQ(error_of(kBase, {"robots[1].model.masss=2"}),
            "robots[1].model.masss: unknown key for model type point_mass; did you mean mass? "
            "(expected one of: type, "
            "dim, mass, gravity, drag, drag_unknown)");
  EXPECT_EQ(error_of(kBase, {"graph.center=1"}),
            "graph.center: unknown key for graph type ring (expected one of: type, weight, "
            "allow_disconnected)");
}

TEST(ScenarioErrors, NearMissesOfKeysAndValuesGetASuggestion) {
  EXPECT_EQ(error_of(kBase + "simulation: {durration: 5}\n"),
            "simulation.durration: unknown key; did you mean duration? (expected one of: "
            "duration, output_rate_hz, stop_after_rendezvous_s, divergence_bound)");
  EXPECT_EQ(error_of(kBase + "sensnig: {delta: 1}\n")
                .rfind("sensnig: unknown key; did you mean sensing? (expected one of: name,", 0),
            0u);
  EXPECT_EQ(error_of(kBase, {"integrator.type=rk5"}),
            "integrator.type: unknown integrator type 'rk5'; did you mean rk4? (expected one of: "
            "rk4, dopri5)");
  EXPECT_EQ(error_of(kBase, {"graph={type: star, centre: 1}"}),
            "graph.centre: unknown key for graph type star; did you mean center? (expected one "
            "of: type, weight, allow_disconnected, center)");
}

TEST(ScenarioErrors, UnknownModelType) {
  EXPECT_EQ(error_of(kBase, {"robots[0].model.type=quadrotor"}),
            "robots[0].model.type: unknown model type 'quadrotor' (expected one of: unicycle, "
            "point_mass, two_link_arm, underwater_vehicle)");
  EXPECT_EQ(error_of(kBase, {"robots[0].model={mass: 1}"}),
            "robots[0].model.type: missing (expected one of: unicycle, point_mass, two_link_arm, "
            "underwater_vehicle)");
}

TEST(ScenarioErrors, UnderwaterVehicleCoefficientsAreThreeNonNegativeNumbers) {
  const std::string rovs =
      "robots:\n  - {name: a, model: {type: underwater_vehicle}, initial_pose: [0, 0, -1]}\n"
      "  - {name: b, model: {type: underwater_vehicle}, initial_pose: [2, 0, -1]}\n"
      "graph: {type: path}\n";
  EXPECT_EQ(error_of(rovs), "");
  EXPECT_EQ(error_of(rovs, {"robots[1].model.added_mass=[1, -2, 0]"}),
            "robots[1].model.added_mass[1]: must be >= 0, got -2");
  EXPECT_EQ(error_of(rovs, {"robots[0].model.quadratic_damping=[1, 2]"}),
            "robots[0].model.quadratic_damping: expected a list of 3 numbers [x, y, z], got 2 entries");
  EXPECT_EQ(error_of(rovs, {"robots[0].model.preset=bluerov"}),
            "robots[0].model.preset: unknown preset 'bluerov' (expected one of: bluerov2_heavy)");
  EXPECT_EQ(error_of(rovs, {"robots[0].initial_pose=[0, 0]"}),
            "robots[0].initial_pose: expected a list of 3 numbers (the position q = [x, y, z], z up), "
            "got 2 entries");
}

TEST(ScenarioErrors, NonPositiveGains) {
  EXPECT_EQ(error_of(kBase, {"controller.k_c=-1"}), "controller.k_c: must be > 0, got -1");
  EXPECT_EQ(error_of(kBase, {"controller.gamma=0"}), "controller.gamma: must be > 0, got 0");
  EXPECT_EQ(error_of(kBase, {"robots[1].gains={gamma: -0.5}"}),
            "robots[1].gains.gamma: must be > 0, got -0.5");
  EXPECT_EQ(error_of(kBase, {"controller.k_c=fast"}), "controller.k_c: expected a number, got 'fast'");
}

TEST(ScenarioErrors, ZeroHeadOffset) {
  EXPECT_EQ(error_of(kBase, {"robots[2].model.head_offset=0"}),
            "robots[2].model.head_offset: must be non-zero, got 0");
}

TEST(ScenarioErrors, ModelParameterBounds) {
  EXPECT_EQ(error_of(kBase, {"robots[0].model.dim=4"}), "robots[0].model.dim: must be 2 or 3, got 4");
  EXPECT_EQ(error_of(kBase, {"robots[0].model.mass=-1"}), "robots[0].model.mass: must be > 0, got -1");
  EXPECT_EQ(error_of(kBase, {"robots[0].model={type: two_link_arm, l1: 0.4}"}),
            "robots[0].model.lc1: must be in (0, l1 = 0.4], got 0.5");
}

TEST(ScenarioErrors, DisconnectedGraphNeedsOptIn) {
  const std::vector<std::string> one_edge = {"graph={type: edges, edges: [[0, 1]]}"};
  EXPECT_EQ(error_of(kBase, one_edge),
            "graph: disconnected graph (2 components); Assumption 1 requires a connected graph; "
            "set graph.allow_disconnected: true to opt in");
  std::vector<std::string> opted = one_edge;
  opted.push_back("graph.allow_disconnected=true");
  const Scenario sc = parse(kBase, opted);
  EXPECT_EQ(sc.setup.graph->num_components(), 2);
  EXPECT_TRUE(sc.setup.graph->options().allow_disconnected);
}

TEST(ScenarioErrors, BadEdges) {
  EXPECT_EQ(error_of(kBase, {"graph={type: edges, edges: [[0, 1], [1, 7]]}"}),
            "graph.edges[1][1]: robot index 7 out of range [0, 3)");
  EXPECT_EQ(error_of(kBase, {"graph={type: edges, edges: [[0, 1], [1, 2, -1]]}"}),
            "graph.edges[1][2]: weight must be > 0, got -1");
  EXPECT_EQ(error_of(kBase, {"graph={type: edges, edges: [[0, zed]]}"}),
            "graph.edges[0][1]: no robot named 'zed'");
  EXPECT_TRUE(error_of(kBase, {"graph={type: edges, edges: [[0, 1], [1, 0], [1, 2]]}"})
                  .starts_with("graph: SensingGraph: edge 1"));
}

TEST(ScenarioErrors, BadOverrides) {
  EXPECT_EQ(error_of(kBase, {"controller.k_c"}),
            "--set controller.k_c: expected key.path=value (e.g. controller.k_c=2)");
  EXPECT_EQ(error_of(kBase, {"controller..k_c=1"}),
            "--set controller..k_c: expected a key at position 12");
  EXPECT_EQ(error_of(kBase, {"robots[x].name=q"}),
            "--set robots[x].name: list index must be a non-negative integer, got 'x'");
  EXPECT_EQ(error_of(kBase, {"robots[5].name=q"}),
            "--set robots[5].name: index 5 out of range (robots has 3 entries)");
  EXPECT_EQ(error_of(kBase, {"name.first=q"}), "--set name.first: name is 'base', not a map");
  EXPECT_EQ(error_of(kTeam, {"robots[2].model.mass=1.5"}),
            "--set robots[2].model.mass: robots does not exist, so it has no entry [2]");
  EXPECT_TRUE(error_of(kBase, {"controller.k_c=[1,"})
                  .starts_with("--set controller.k_c: malformed value '[1,': "));
  // A created leaf goes through the validator like any other key.
  EXPECT_EQ(error_of(kBase, {"controller.kc=2"}),
            "controller.kc: unknown key; did you mean k_c? (expected one of: k_c, gamma, timing, "
            "rate_hz, isolated, law)");
}

TEST(ScenarioErrors, Events) {
  const std::string ev = kBase + "simulation: {duration: 10}\nevents:\n";
  EXPECT_EQ(error_of(ev + "  - {time: 11, relocate: {robot: 0, pose: [0, 0]}}\n"),
            "events[0].time: must be within [0, 10] (simulation.duration), got 11");
  EXPECT_EQ(error_of(ev + "  - {time: -1, relocate: {robot: 0, pose: [0, 0]}}\n"),
            "events[0].time: must be within [0, 10] (simulation.duration), got -1");
  EXPECT_EQ(error_of(ev + "  - {time: 5, relocate: {robot: 0, pose: [0, 0]}}\n"
                          "  - {time: 2, relocate: {robot: 1, pose: [0, 0]}}\n"),
            "events[1].time: events must be sorted by time, got 2 after 5");
  EXPECT_EQ(error_of(ev + "  - {time: 5, relocate: {robot: 3, pose: [0, 0]}}\n"),
            "events[0].relocate.robot: robot index 3 out of range [0, 3)");
  EXPECT_EQ(error_of(ev + "  - {time: 5, relocate: {robot: zed, pose: [0, 0]}}\n"),
            "events[0].relocate.robot: no robot named 'zed'");
  EXPECT_EQ(error_of(ev + "  - {time: 5, relocate: {robot: c, pose: [0, 0]}}\n"),
            "events[0].relocate.pose: expected a list of 3 numbers [x_o, y_o, phi], got 2 entries");
  EXPECT_EQ(error_of(ev + "  - {time: 5, teleport: {robot: 0}}\n"),
            "events[0].teleport: unknown key (expected one of: time, relocate)");
}

TEST(ScenarioErrors, StructureOfTheTeam) {
  EXPECT_EQ(error_of("name: x\ngraph: {type: ring}\n"),
            "scenario.yaml: missing team or robots (the robots of the scenario)");
  EXPECT_EQ(error_of(kTeam + "robots: []\n"),
            "robots: give either team (a generated team) or robots (an explicit list), not both");
  EXPECT_EQ(error_of(kBase, {"robots[1].name=a"}),
            "robots[1].name: duplicate name 'a' (also robots[0])");
  EXPECT_EQ(error_of(kBase, {"robots[1].name=has space"}),
            "robots[1].name: may contain only letters, digits, '_', '-' and '.', got 'has space'");
  EXPECT_EQ(error_of(kBase, {"robots[0].model.dim=3", "robots[0].initial_pose=[0, 0, 0]"}),
            "robots[1].model: has 2 generalized coordinates but robots[0] has 3; bearings of one "
            "team live in one R^d");
  EXPECT_EQ(error_of(kBase, {"robots[0].initial_pose=[0, 0, 0]"}),
            "robots[0].initial_pose: expected a list of 2 numbers (the position q), got 3 entries");
  EXPECT_EQ(error_of(kBase, {"robots[2].theta_hat=[1]"}),
            "robots[2].theta_hat: expected a list of 2 numbers [m, I/l^2], got 1 entry");
  EXPECT_EQ(error_of(kBase, {"robots[2].initial_state=[0, 0, 0, 0, 0]"}),
            "robots[2].initial_state: give either initial_pose or initial_state, not both");
  EXPECT_EQ(error_of(kBase, {"graph.type=tree"}),
            "graph.type: unknown graph type 'tree' (expected one of: ring, path, star, complete, "
            "random, knn, edges)");
  EXPECT_EQ(error_of(kTeam, {"team.count=0"}), "team.count: must be >= 1, got 0");
  EXPECT_EQ(error_of(kTeam, {"team.initial.random.heading=[0, 1]", "team.model={type: point_mass}"}),
            "team.initial.random.heading: unknown key for model type point_mass (expected one of: "
            "min, max, min_separation, max_attempts)");
}

TEST(ScenarioErrors, ImpossibleSeparation) {
  EXPECT_EQ(error_of(kTeam, {"team.initial.random.min_separation=10"}),
            "team.initial.random.min_separation: could not place robot 1 within 10000 draws at "
            "separation 10; enlarge the box or lower min_separation");
}

TEST(ScenarioErrors, IdealBearingNeedsACoincidencePolicy) {
  EXPECT_TRUE(error_of(kBase, {"sensing.delta=0"})
                  .starts_with("sensing.delta: 0 selects the ideal bearing (2)"));
  EXPECT_NO_THROW(parse(kBase, {"sensing.delta=0", "sensing.coincidence=merge"}));
  EXPECT_EQ(error_of(kBase, {"sensing.coincidence=ignore"}),
            "sensing.coincidence: unknown value 'ignore' (expected one of: refuse, stop, merge)");
}

TEST(ScenarioErrors, IntegratorBounds) {
  EXPECT_EQ(error_of(kBase, {"integrator.type=euler"}),
            "integrator.type: unknown integrator type 'euler' (expected one of: rk4, dopri5)");
  EXPECT_EQ(error_of(kBase, {"integrator.min_step=1"}),
            "integrator.min_step: must be <= max_step = 0.05, got 1");
}

// ---------------------------------------------------------------------------
// Defaults and generation
// ---------------------------------------------------------------------------

TEST(Scenario, DefaultsAreTheDocumentedOnes) {
  const Scenario sc = parse_scenario_text(
      "robots:\n  - {model: {type: point_mass}, initial_pose: [0, 0]}\n"
      "  - {model: {type: point_mass}, initial_pose: [1, 1]}\ngraph: {type: path}\n",
      {}, "dir/my_run.yaml");
  EXPECT_EQ(sc.name, "my_run");
  EXPECT_EQ(sc.description, "");
  EXPECT_EQ(sc.seed, 0u);
  const SimulationSetup& s = sc.setup;
  ASSERT_EQ(s.robots.size(), 2u);
  EXPECT_EQ(s.robots[0].name, "robot_0");
  EXPECT_EQ(s.robots[1].name, "robot_1");
  EXPECT_EQ(s.robots[0].gains.k_c, 5.0);
  EXPECT_EQ(s.robots[0].gains.gamma, 0.5);
  EXPECT_EQ(s.robots[1].initial_state, (Eigen::VectorXd(4) << 1, 1, 0, 0).finished());
  EXPECT_EQ(s.robots[1].initial_theta_hat, Eigen::VectorXd::Zero(1));
  EXPECT_EQ(s.graph->num_edges(), 1);
  EXPECT_EQ(s.graph->edges()[0].weight, 1.0);
  EXPECT_EQ(s.sensing.delta, 0.6);
  EXPECT_EQ(s.sensing.coincidence, CoincidencePolicy::kRefuse);
  EXPECT_EQ(s.sensing.coincidence_radius, 1e-3);
  EXPECT_EQ(s.integrator.kind, IntegratorKind::kRk4);
  EXPECT_EQ(s.integrator.step, 1e-3);
  EXPECT_EQ(s.integrator.rtol, 1e-6);
  EXPECT_EQ(s.integrator.atol, 1e-9);
  EXPECT_EQ(s.integrator.min_step, 1e-10);
  EXPECT_EQ(s.integrator.max_step, 0.05);
  EXPECT_EQ(s.controller.mode, ControllerTiming::kContinuous);
  EXPECT_EQ(s.controller.rate_hz, 50.0);
  EXPECT_EQ(s.isolated, IsolatedPolicy::kDampToRest);
  EXPECT_EQ(s.stop.duration, 60.0);
  EXPECT_FALSE(s.stop.rendezvous_hold_s.has_value());
  EXPECT_EQ(s.stop.divergence_bound, 1e6);
  EXPECT_EQ(s.output.rate_hz, 50.0);
  EXPECT_TRUE(s.events.empty());
}

TEST(Scenario, UnicyclePresetFillsDefaultsAndKeysOverride) {
  const Scenario sc = parse(kBase, {"robots[2].model.mass=1.7"});
  const auto& m = dynamic_cast<const UnicycleModel&>(*sc.setup.robots[2].model);
  const UnicycleParameters burger = UnicycleParameters::turtlebot3_burger();
  EXPECT_EQ(m.parameters().mass, 1.7);
  EXPECT_EQ(m.parameters().inertia, burger.inertia);
  EXPECT_EQ(m.parameters().head_offset, burger.head_offset);
  EXPECT_EQ(m.parameters().max_linear_speed, burger.max_linear_speed);
  // initial_pose is the centroid pose; the state is at rest there.
  EXPECT_EQ(sc.setup.robots[2].initial_state, (Eigen::VectorXd(5) << 0, 1, 0.5, 0, 0).finished());
}

TEST(Scenario, OverridesChangeValuesAndLeaveTheInputTreeAlone) {
  const YAML::Node root = YAML::Load(kBase);
  const Scenario sc =
      parse_scenario(root, {"controller.k_c=2", "robots[1].model.mass=1.5", "simulation.duration=12.5"});
  EXPECT_EQ(sc.setup.robots[0].gains.k_c, 2.0);
  EXPECT_EQ(sc.setup.robots[1].model->theta()[0], 1.5);
  EXPECT_EQ(sc.setup.stop.duration, 12.5);
  EXPECT_FALSE(root["controller"].IsDefined());
  EXPECT_EQ(root["robots"][1]["model"]["mass"].Scalar(), "2");
  // An override can append a list entry (index == size).
  const Scenario four = parse(kBase, {"robots[3]={model: {type: point_mass}, initial_pose: [5, 5]}"});
  EXPECT_EQ(four.setup.robots.size(), 4u);
  EXPECT_EQ(four.setup.robots[3].name, "robot_3");
  // An empty value resets a key to its default.
  EXPECT_EQ(parse(kBase + "controller: {k_c: 9}\n", {"controller.k_c="}).setup.robots[0].gains.k_c, 5.0);
}

TEST(Scenario, TeamCountOverrideRegeneratesTheTeam) {
  const Scenario sc = parse(kTeam, {"team.count=8"});
  ASSERT_EQ(sc.setup.robots.size(), 8u);
  EXPECT_EQ(sc.setup.robots[7].name, "tb3_7");
  EXPECT_EQ(sc.setup.graph->num_edges(), 8);
}

TEST(Scenario, TeamGenerationIsDeterministicInTheSeed) {
  const Scenario a = parse(kTeam);
  const Scenario b = parse(kTeam);
  const Scenario c = parse(kTeam, {"seed=12"});
  for (std::size_t i = 0; i < a.setup.robots.size(); ++i) {
    EXPECT_EQ(a.setup.robots[i].initial_state, b.setup.robots[i].initial_state);
  }
  EXPECT_NE(a.setup.robots[0].initial_state, c.setup.robots[0].initial_state);

  // Inside the box, heading in [-pi, pi], head points at least min_separation apart.
  for (std::size_t i = 0; i < a.setup.robots.size(); ++i) {
    const RobotSetup& r = a.setup.robots[i];
    EXPECT_EQ(r.name, "tb3_" + std::to_string(i));
    EXPECT_GE(r.initial_state[0], -2.5);
    EXPECT_LT(r.initial_state[0], 2.5);
    EXPECT_GE(r.initial_state[2], -M_PI);
    EXPECT_LT(r.initial_state[2], M_PI);
    EXPECT_EQ(r.initial_state.tail(2), Eigen::Vector2d::Zero());
    for (std::size_t j = 0; j < i; ++j) {
      const RobotSetup& o = a.setup.robots[j];
      EXPECT_GE((r.model->q(r.initial_state) - o.model->q(o.initial_state)).norm(), 0.8);
    }
  }
}

TEST(Scenario, TeamDrawFollowsTheDocumentedAlgorithm) {
  // docs/scenario-format.md: std::mt19937_64(seed); u = (rng() >> 11) * 2^-53;
  // per robot x_o, y_o, then heading; the first robot is never rejected.
  std::mt19937_64 rng(11);
  const auto u = [&rng](double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
  };
  const double x = u(-2.5, 2.5);
  const double y = u(-2.5, 2.5);
  const double phi = u(-M_PI, M_PI);
  const Scenario sc = parse(kTeam);
  EXPECT_EQ(sc.setup.robots[0].initial_state.head(3), Eigen::Vector3d(x, y, phi));
}

TEST(Scenario, GraphTypes) {
  const std::string team = kTeam;
  EXPECT_EQ(parse(team, {"graph={type: path}"}).setup.graph->num_edges(), 5);
  EXPECT_EQ(parse(team, {"graph={type: complete, weight: 2}"}).setup.graph->edges()[0].weight, 2.0);
  const Scenario star = parse(team, {"graph={type: star, center: tb3_2}"});
  EXPECT_EQ(star.setup.graph->degree(2), 5);
  const Scenario r1 = parse(team, {"graph={type: random, extra_edge_probability: 0.4}"});
  const Scenario r2 = parse(team, {"graph={type: random, extra_edge_probability: 0.4}"});
  EXPECT_TRUE(r1.setup.graph->is_connected());
  EXPECT_EQ(r1.setup.graph->adjacency_matrix(), r2.setup.graph->adjacency_matrix());
  const Scenario knn = parse(team, {"graph={type: knn, k: 2}"});
  EXPECT_GE(knn.setup.graph->num_edges(), 6);
  EXPECT_EQ(error_of(team, {"graph={type: knn, k: 6}"}),
            "graph.k: must be in [1, 5] (robots - 1), got 6");
  const Scenario named = parse(kBase, {"graph={type: edges, edges: [[a, b], [b, c, 0.5]]}"});
  EXPECT_EQ(named.setup.graph->weight(1, 2), 0.5);
  EXPECT_EQ(named.setup.graph->weight(0, 1), 1.0);
}

// ---------------------------------------------------------------------------
// The resolved scenario
// ---------------------------------------------------------------------------

TEST(ScenarioResolved, RoundTripsToAnIdenticalSetup) {
  expect_round_trip(parse(kBase));
  expect_round_trip(parse(kTeam));
  expect_round_trip(parse(kTeam, {"graph={type: random, extra_edge_probability: 0.5}",
                                  "team.theta_hat=[0.1, 0.3333333333333333]",
                                  "simulation.stop_after_rendezvous_s=2", "integrator.type=dopri5",
                                  "controller.timing=sampled", "sensing={delta: 0, coincidence: merge}",
                                  "events=[{time: 3, relocate: {robot: tb3_5, pose: [1, 2, 3]}}]"}));
  for (const std::string& file : scenario_files()) {
    SCOPED_TRACE(file);
    expect_round_trip(load_scenario(file));
  }
}

TEST(ScenarioResolved, IsExplicit) {
  const Scenario sc = parse(kTeam, {"graph={type: random}"});
  // The robots and the edges are left to the setup in `resolved` itself.
  EXPECT_TRUE(sc.resolved["robots"].IsNull());
  EXPECT_TRUE(sc.resolved["graph"]["edges"].IsNull());
  const YAML::Node r = resolved_tree(sc);
  EXPECT_FALSE(r["team"].IsDefined());
  ASSERT_TRUE(r["robots"].IsSequence());
  EXPECT_EQ(r["robots"].size(), 6u);
  EXPECT_EQ(r["robots"][0]["initial_state"].size(), 5u);
  EXPECT_TRUE(r["robots"][0]["model"]["head_offset"].IsDefined());
  EXPECT_EQ(r["graph"]["type"].Scalar(), "edges");
  EXPECT_EQ(r["graph"]["edges"][0].size(), 3u);
  EXPECT_EQ(r["integrator"]["max_step"].Scalar(), "0.05");
  EXPECT_TRUE(r["simulation"]["stop_after_rendezvous_s"].IsNull());
}

TEST(ScenarioResolved, TheSetupOnlyParseGivesTheSameSetupAndLeavesTheTreeAlone) {
  // parse_scenario_setup() (each run of a sweep): the setup of parse_scenario(), its
  // random draws included, without the resolved tree; one tree serves many runs.
  for (const std::string& file : scenario_files()) {
    SCOPED_TRACE(file);
    std::ifstream in(file);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const YAML::Node tree = load_scenario_yaml(text, file);
    for (const std::vector<std::string>& o :
         {std::vector<std::string>{"seed=7"}, std::vector<std::string>{"seed=8"},
          std::vector<std::string>{}}) {
      const Scenario full = parse_scenario(tree, o, file);
      const Scenario part = parse_scenario_setup(tree, o, file);
      EXPECT_TRUE(full.resolved.IsMap());
      EXPECT_TRUE(part.resolved.IsNull());
      EXPECT_EQ(part.name, full.name);
      EXPECT_EQ(part.seed, full.seed);
      EXPECT_EQ(part.setup.realism.seed, full.setup.realism.seed);
      EXPECT_EQ(part.warnings, full.warnings);
      expect_same_setup(part.setup, full.setup);
    }
    // After the overrides above the tree still gives what a fresh one gives.
    expect_same_setup(parse_scenario_setup(tree, {}, file).setup,
                      parse_scenario_text(text, {}, file).setup);
  }
}

TEST(ScenarioShipped, EveryScenarioParses) {
  const std::vector<std::string> files = scenario_files();
  ASSERT_GE(files.size(), 5u);
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    Scenario sc;
    ASSERT_NO_THROW(sc = load_scenario(file));
    EXPECT_EQ(sc.name, std::filesystem::path(file).stem().string());
    EXPECT_FALSE(summarize_scenario(sc).empty());
  }
}

// ---------------------------------------------------------------------------
// Limits on the work a scenario asks for (docs/scenario-format.md, limits)
// ---------------------------------------------------------------------------

TEST(ScenarioLimits, RefuseStepsSamplesRobotsAndEdgesWithTheNumberImplied) {
  const std::string raise = " (docs/scenario-format.md) if you mean it";
  EXPECT_EQ(error_of(kBase, {"integrator.step=5e-324"}),
            "integrator.step: a step of 5e-324 s over 60 s (simulation.duration) implies more "
            "than 1.8e308 integrator steps, above limits.steps = 100000000; raise limits.steps" +
                raise);
  EXPECT_EQ(error_of(kBase, {"simulation.duration=1e308"}),
            "integrator.step: a step of 0.001 s over 1e+308 s (simulation.duration) implies "
            "more than 1.8e308 integrator steps, above limits.steps = 100000000; raise "
            "limits.steps" +
                raise);
  EXPECT_EQ(error_of(kBase, {"controller.timing=sampled", "controller.rate_hz=1e308"}),
            "controller.rate_hz: 1e+308 Hz over 60 s (simulation.duration) implies more than "
            "1.8e308 integrator steps, above limits.steps = 100000000; raise limits.steps" +
                raise);
  EXPECT_EQ(error_of(kBase, {"integrator={type: dopri5, min_step: 5e-324, max_step: 5e-324}"}),
            "integrator.max_step: a largest step of 5e-324 s over 60 s (simulation.duration) "
            "implies more than 1.8e308 integrator steps, above limits.steps = 100000000; raise "
            "limits.steps" +
                raise);
  EXPECT_EQ(error_of(kBase, {"simulation.output_rate_hz=1e9"}),
            "simulation.output_rate_hz: 1e+09 Hz over 60 s (simulation.duration) implies "
            "60000000000 integrator steps, above limits.steps = 100000000; raise limits.steps" +
                raise);
  EXPECT_EQ(error_of(kBase, {"simulation.output_rate_hz=1e5", "limits.steps=1e12"}),
            "simulation.output_rate_hz: 1e+05 Hz over 60 s (simulation.duration) for 3 robots "
            "implies 18000006 rows of robots.csv, above limits.output_rows = 5000000; raise "
            "limits.output_rows" +
                raise);
  EXPECT_EQ(error_of(kTeam, {"team.count=100000", "graph.type=path"}),
            "team.count: a team of 100000 robots implies 100000 robots, above limits.robots = "
            "10000; raise limits.robots" +
                raise);
  EXPECT_EQ(error_of(kTeam, {"team.count=30000", "graph.type=complete", "limits.robots=1e5",
                             "team.initial.random.min_separation=0"}),
            "graph: a complete graph on 30000 robots implies 449985000 edges, above limits.edges "
            "= 1000000; raise limits.edges" +
                raise);
  EXPECT_EQ(error_of(kBase, {"limits.robots=2"}),
            "robots: a list of 3 robots implies 3 robots, above limits.robots = 2; raise "
            "limits.robots" +
                raise);
  EXPECT_EQ(error_of(kBase, {"limits.stepz=1"}),
            "limits.stepz: unknown key; did you mean steps? (expected one of: steps, output_rows, "
            "robots, edges)");
}

TEST(ScenarioLimits, ARaisedLimitIsTheOverrideAndSurvivesTheResolvedScenario) {
  const Scenario sc = parse(kBase, {"simulation.output_rate_hz=1e9", "simulation.duration=0.5",
                                    "limits.steps=1e9", "limits.output_rows=2e9"});
  EXPECT_EQ(sc.limits.steps, 1e9);
  const Scenario again = parse_scenario_text(emit_resolved(sc), {}, "again.yaml");
  EXPECT_EQ(again.limits, sc.limits);
  EXPECT_EQ(emit_resolved(again), emit_resolved(sc));
  // Default limits are not written.
  EXPECT_EQ(emit_resolved(parse(kBase)).find("limits"), std::string::npos);
}

TEST(Scenario, TeamDrawWithSeparationMatchesTheDocumentedAlgorithm) {
  // A dense 3-D team: many rejections, so the grid's decision is compared with the
  // documented one (each candidate against every robot accepted before).
  const Scenario sc = parse(R"(
seed: 3
team:
  count: 150
  model: {type: point_mass, dim: 3}
  initial: {random: {min: [0, 0, 0], max: [5, 5, 5], min_separation: 0.6}}
graph: {type: knn, k: 3, allow_disconnected: true}
)");
  std::mt19937_64 rng(3);
  const auto u = [&rng](double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(rng() >> 11) * 0x1.0p-53);
  };
  std::vector<Eigen::Vector3d> accepted;
  while (accepted.size() < 150) {
    Eigen::Vector3d q;
    for (int k = 0; k < 3; ++k) q[k] = u(0.0, 5.0);
    bool ok = true;
    for (const Eigen::Vector3d& o : accepted) ok = ok && (q - o).norm() >= 0.6;
    if (ok) accepted.push_back(q);
  }
  for (std::size_t i = 0; i < accepted.size(); ++i) {
    EXPECT_EQ(sc.setup.robots[i].initial_state.head(3), accepted[i]) << "robot " << i;
  }
}

// ---------------------------------------------------------------------------
// Messages: echoed values are capped and escaped; one document per file
// ---------------------------------------------------------------------------

TEST(ScenarioErrors, EchoedValuesAreCappedAndEscaped) {
  const std::string big(1 << 20, '7');
  const std::string e = error_of(kBase, {"controller.k_c=x" + big});
  EXPECT_EQ(e, "controller.k_c: expected a number, got 'x" + std::string(79, '7') +
                   "...(1048497 more bytes)'");
  EXPECT_EQ(error_of(kBase, {"graph.type=\"ri\\0ng\\x7f\""}),
            "graph.type: unknown graph type 'ri\\x00ng\\x7F' (expected one of: ring, path, "
            "star, complete, random, knn, edges)");
  EXPECT_EQ(error_of("name: x\nrobots: []\ngraph: {type: ring}\n\xff: 1\n").find('\xff'),
            std::string::npos);
  const std::string key_error = error_of(kBase, {"controller." + big + "=1"});
  EXPECT_LT(key_error.size(), 1100u);
  EXPECT_NE(key_error.find("more bytes"), std::string::npos) << key_error.substr(0, 200);
}

TEST(ScenarioErrors, ASecondYamlDocumentIsAnError) {
  EXPECT_EQ(error_of(kBase + "---\nname: other\n"),
            "scenario.yaml:8:1: a second YAML document (a scenario file holds one; remove the "
            "'---' separator or split the file)");  // the separator's line
  EXPECT_NO_THROW(parse("---\n" + kBase));          // a document start marker alone is fine
}

// Found by fuzz/scenario.cpp: yaml-cpp's LoadAll never returned on a lone ',' (an
// endless run of empty documents), so `validate` hung with its memory growing.
TEST(ScenarioErrors, AStrayFlowIndicatorIsMalformedYamlNotAHang) {
  EXPECT_EQ(error_of(","), "scenario.yaml:1:1: malformed YAML: unexpected ','");
}

TEST(ScenarioErrors, AnEdgeListGraphWithoutEdgesIsAClearErrorNotAnInternalOne) {
  // fuzz_scenario (scripts/fuzz_long.py): the graph's size check read graph.edges
  // before anything said it was there, and yaml-cpp's InvalidNode escaped as
  // "internal error: invalid node; first invalid key: \"edges\"".
  const std::string error = error_of(
      "team: {count: 3, model: {type: point_mass, dim: 2}, initial: {poses: [[0, 0], [1, 0], [0, 1]]}}\n"
      "graph: {type: edges, weight: 1}\n");
  EXPECT_NE(error.find("graph"), std::string::npos) << error;
  EXPECT_NE(error.find("edges"), std::string::npos) << error;
  EXPECT_EQ(error.find("internal"), std::string::npos) << error;
}

TEST(ScenarioShipped, ExperimentsUseThePapersSettings) {
  for (const char* name : {"experiment1", "experiment2", "experiment1_ideal", "experiment2_ideal"}) {
    SCOPED_TRACE(name);
    const Scenario sc =
        load_scenario(std::string(RENDEZVOUS_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
    ASSERT_EQ(sc.setup.robots.size(), 6u);
    for (const RobotSetup& r : sc.setup.robots) {
      EXPECT_EQ(r.model->name(), "unicycle");
      EXPECT_EQ(r.gains.k_c, 5.0);
      EXPECT_EQ(r.gains.gamma, 0.5);
      EXPECT_EQ(r.initial_theta_hat, Eigen::Vector2d::Zero());
      EXPECT_EQ(r.initial_state.tail(2), Eigen::Vector2d::Zero());  // qd(0) = 0
    }
    EXPECT_EQ(sc.setup.sensing.delta, 0.6);
    EXPECT_EQ(sc.setup.graph->num_edges(), 8);
    EXPECT_TRUE(sc.setup.graph->is_connected());
    for (const Edge& e : sc.setup.graph->edges()) EXPECT_EQ(e.weight, 1.0);
  }
}

TEST(ScenarioLaw, ControllerLawSelectsARegisteredLawForEveryRobot) {
  const Scenario adaptive = parse(kTeam);
  for (const RobotSetup& r : adaptive.setup.robots) EXPECT_EQ(r.law, nullptr);  // the default
  EXPECT_EQ(adaptive.resolved["controller"]["law"].as<std::string>(), "adaptive");
  const Scenario frozen = parse(kTeam, {"controller.law=frozen"});
  for (const RobotSetup& r : frozen.setup.robots) {
    ASSERT_NE(r.law, nullptr);
    EXPECT_EQ(r.law->name(), "frozen");
  }
  EXPECT_NE(summarize_scenario(frozen).find("law frozen"), std::string::npos);
  // The resolved scenario names the law and parses to the same setup.
  const Scenario again = parse_scenario_text(emit_resolved(frozen), {}, "resolved.yaml");
  EXPECT_EQ(again.setup.robots[2].law->name(), "frozen");
  EXPECT_EQ(emit_resolved(again), emit_resolved(frozen));
  // known: theta_hat starts at the model's theta, which the law holds.
  const Scenario known = parse(kTeam, {"controller.law=known"});
  for (const RobotSetup& r : known.setup.robots) {
    EXPECT_EQ(r.law->name(), "known");
    EXPECT_EQ(r.initial_theta_hat, r.model->theta());
  }
}

TEST(ScenarioLaw, BadLawValuesNameTheKeyPath) {
  EXPECT_EQ(error_of(kTeam, {"controller.law=pid"}),
            "controller.law: unknown control law 'pid' (expected one of: adaptive, frozen, known, "
            "kinematic)");
  EXPECT_EQ(error_of(kTeam, {"controller.law=kinematic"}),
            "controller.law: 'kinematic' commands a velocity, which only Section V's velocity "
            "path sends to a robot; set realism.actuation.command: velocity");
  const Scenario k = parse(kTeam, {"controller.law=kinematic", "realism.actuation.command=velocity"});
  EXPECT_EQ(k.setup.robots[0].law->name(), "kinematic");
}

}  // namespace
}  // namespace rendezvous
