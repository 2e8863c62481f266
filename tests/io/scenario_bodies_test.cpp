// The bodies and safety keys of the scenario format (docs/scenario-format.md,
// docs/bodies.md): parsing, one-line errors with the key path, the warning, and the
// resolved scenario's round trip.

#include <string>

#include <gtest/gtest.h>

#include "rendezvous/io/scenario.hpp"

namespace rendezvous {
namespace {

const std::string kTwo =
    "name: two\nrobots:\n"
    "  - {name: a, model: {type: unicycle, preset: turtlebot3_burger}, initial_pose: [0, 0, 0]}\n"
    "  - {name: b, model: {type: point_mass}, initial_pose: [1, 0]}\n"
    "graph: {type: path}\n";

std::string error_of(const std::string& text) {
  try {
    parse_scenario_text(text);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ScenarioBodies, DefaultsComeFromTheModels) {
  const Scenario sc = parse_scenario_text(kTwo);
  EXPECT_EQ(sc.setup.robots[0].footprint(), 0.113);
  EXPECT_EQ(sc.setup.robots[1].footprint(), 0.1);
  EXPECT_FALSE(sc.setup.robots[0].footprint_radius);
  EXPECT_EQ(sc.setup.bodies.collision, CollisionMode::kGhost);
  EXPECT_TRUE(sc.warnings.empty());
  // Defaults are not written into the resolved scenario (outputs stay as they were).
  const std::string resolved = emit_resolved(sc);
  EXPECT_EQ(resolved.find("footprint"), std::string::npos);
  EXPECT_EQ(resolved.find("bodies"), std::string::npos);
}

TEST(ScenarioBodies, FootprintAndContactRoundTripThroughTheResolvedScenario) {
  const std::string text =
      "name: two\nrobots:\n"
      "  - {name: a, model: {type: point_mass}, initial_pose: [0, 0], footprint: 0.25}\n"
      "  - {name: b, model: {type: point_mass}, initial_pose: [1, 0]}\n"
      "graph: {type: path}\n"
      "bodies: {collision: contact, stiffness: 1500, damping: 12, friction: 0.3, slip_speed: 0.02}\n";
  const Scenario sc = parse_scenario_text(text);
  EXPECT_EQ(*sc.setup.robots[0].footprint_radius, 0.25);
  EXPECT_EQ(sc.setup.bodies.contact.stiffness, 1500.0);
  EXPECT_EQ(sc.setup.bodies.contact.slip_speed, 0.02);
  const Scenario again = parse_scenario_text(emit_resolved(sc));
  EXPECT_EQ(again.setup.bodies, sc.setup.bodies);
  EXPECT_EQ(again.setup.robots[0].footprint_radius, sc.setup.robots[0].footprint_radius);
  EXPECT_FALSE(again.setup.robots[1].footprint_radius);
  EXPECT_EQ(emit_resolved(again), emit_resolved(sc));
  // A team's footprint applies to every robot.
  const Scenario team = parse_scenario_text(
      "team: {count: 3, footprint: 0.2, model: {type: point_mass}, initial: {poses: [[0, 0], [1, 0], "
      "[2, 0]]}}\n"
      "graph: {type: path}\n");
  for (const RobotSetup& r : team.setup.robots) EXPECT_EQ(r.footprint(), 0.2);
}

TEST(ScenarioBodies, BadInputIsOneLineWithTheKeyPath) {
  const std::string robots_a =
      "  - {name: a, model: {type: point_mass}, initial_pose: [0, 0], footprint: ";
  const auto with_footprint = [&](const std::string& v) {
    return "robots:\n" + robots_a + v +
           "}\n  - {name: b, model: {type: point_mass}, initial_pose: [1, 0]}\n"
           "graph: {type: path}\n";
  };
  EXPECT_EQ(error_of(with_footprint("0")),
            "robots[0].footprint: must be a radius > 0 (the body's disc or sphere), got 0");
  EXPECT_EQ(error_of(with_footprint("-0.1")),
            "robots[0].footprint: must be a radius > 0 (the body's disc or sphere), got -0.1");
  // Non-finite numbers are refused by the number reader, naming the key.
  EXPECT_EQ(error_of(with_footprint(".nan")).substr(0, 38), "robots[0].footprint: expected a number");
  EXPECT_EQ(error_of(with_footprint(".inf")).substr(0, 38), "robots[0].footprint: expected a number");
  EXPECT_NE(error_of(kTwo + "bodies: {collision: solid}\n")
                .find("bodies.collision: unknown collision mode 'solid'"),
            std::string::npos);
  EXPECT_NE(error_of(kTwo + "bodies: {colision: contact}\n")
                .find("bodies.colision: unknown key; did you mean"),
            std::string::npos)
      << error_of(kTwo + "bodies: {colision: contact}\n");
  EXPECT_EQ(error_of(kTwo + "bodies: {stiffness: 100}\n"),
            "bodies.collision: the contact parameters (stiffness, damping, friction, slip_speed) "
            "need collision: contact");
  EXPECT_EQ(error_of(kTwo + "bodies: {collision: contact, damping: -1}\n"),
            "bodies.damping: must be >= 0, got -1");
}

TEST(ScenarioBodies, AFootprintAboveHalfOfDeltaIsAWarning) {
  const Scenario sc = parse_scenario_text(kTwo + "sensing: {delta: 0.2}\n");
  ASSERT_EQ(sc.warnings.size(), 1u);  // the Burger's 0.113 m; the point mass's 0.1 m is not above 0.1
  // A whole team over the bound: still one line.
  const Scenario team = parse_scenario_text(
      "team: {count: 4, model: {type: point_mass}, initial: {poses: [[0, 0], [1, 0], [2, 0], [3, 0]]}}\n"
      "graph: {type: path}\nsensing: {delta: 0.1}\n");
  ASSERT_EQ(team.warnings.size(), 1u);
  EXPECT_EQ(team.warnings[0].substr(0, 71),
            "robots[0].footprint: 0.1 (and 3 more robots' footprints) is larger than");
  EXPECT_EQ(sc.warnings[0],
            "robots[0].footprint: 0.113 is larger than half of sensing.delta = 0.2: rendezvous "
            "with that delta needs the bodies to touch (bodies overlap in ghost mode, push each "
            "other in contact mode)");
}

}  // namespace
}  // namespace rendezvous
