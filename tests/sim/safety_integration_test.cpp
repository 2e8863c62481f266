// The safety filter in the simulator (docs/safety.md, "In the simulator"): between the
// law's (v, omega) and the robot on Section V's velocity path, fed by each robot's own
// LDS-01 scan of the other robots' footprints.

#include <cmath>
#include <iostream>
#include <string>

#include <gtest/gtest.h>

#include "rendezvous/io/scenario.hpp"
#include "rendezvous/sim/engine.hpp"

namespace rendezvous {
namespace {

/// 8 Burgers drawn in a 1.6 m box (head points 0.45 m apart) on the velocity path of
/// Section V, delta = 0.3 m: rendezvous crowds them. `extra` adds YAML.
std::string crowd(const std::string& extra) {
  return "name: crowd\nseed: 5\nteam: {count: 8, model: {type: unicycle, preset: turtlebot3_burger},\n"
         "  initial: {random: {min: [-0.8, -0.8], max: [0.8, 0.8], min_separation: 0.45}}}\n"
         "graph: {type: knn, k: 3}\nsensing: {delta: 0.3}\nsimulation: {duration: 12}\n"
         "realism: {actuation: {command: velocity, max_speed: 0.22, max_turn_rate: 2.84, "
         "time_constant: 0.1}}\n" +
         extra;
}

TEST(SafetyFilterInTheLoop, KeepsTheMarginOnEveryStepOfACrowd) {
  const RunResult off = run_simulation(parse_scenario_text(crowd("")).setup);
  const RunResult on =
      run_simulation(parse_scenario_text(crowd("safety: {filter: cbf, margin: 0.05}\n")).setup);
  ASSERT_EQ(on.summary.status, RunStatus::kOk) << on.summary.message;
  // Without the filter the crowd collides; with it, the clearance between every pair of
  // bodies stays at or above the margin at the end of every integrator step
  // (CollisionMonitor sees every step).
  EXPECT_GT(off.summary.collisions, 0);
  EXPECT_LT(off.summary.min_clearance.value(), 0.0);
  EXPECT_EQ(on.summary.collisions, 0);
  EXPECT_GE(on.summary.min_clearance.value(), 0.05)
      << "at t = " << on.summary.min_clearance_time.value();
  EXPECT_GT(on.summary.safety_interventions, 0);
  EXPECT_GT(on.summary.safety_commands, on.summary.safety_interventions);
  EXPECT_GT(on.summary.safety_max_correction, 0.0);
  // 8 robots, one scan each at t = 0 and every 0.2 s up to 12 s.
  EXPECT_EQ(on.summary.lidar_scans, 8 * 61);
  std::cout << "without the filter: " << off.summary.collisions << " collisions, min clearance "
            << *off.summary.min_clearance << " m; with it: min clearance " << *on.summary.min_clearance
            << " m at t = " << *on.summary.min_clearance_time << " s, "
            << on.summary.safety_interventions << " of " << on.summary.safety_commands
            << " commands changed (max " << on.summary.safety_max_correction << " m/s), "
            << on.summary.safety_infeasible << " infeasible; rendezvous "
            << (on.summary.rendezvous_reached ? "reached" : "not reached")
            << " (without: " << (off.summary.rendezvous_reached ? "reached" : "not reached") << ")\n";
}

TEST(SafetyFilterInTheLoop, OffByDefaultAndTheSameRunWithoutIt) {
  const Scenario a = parse_scenario_text(crowd(""));
  const Scenario b = parse_scenario_text(crowd("safety: {filter: none}\n"));
  EXPECT_FALSE(a.setup.safety.active());
  SimulationSetup sa = a.setup, sb = b.setup;
  sa.stop.duration = sb.stop.duration = 2.0;
  const RunResult ra = run_simulation(sa), rb = run_simulation(sb);
  ASSERT_EQ(ra.samples.size(), rb.samples.size());
  EXPECT_EQ(ra.samples.back().robots[3].x, rb.samples.back().robots[3].x);
  EXPECT_EQ(ra.summary.safety_commands, 0);
}

TEST(SafetyFilterInTheLoop, BadInputIsOneLineNamingTheKey) {
  const auto error = [](const std::string& text) {
    try {
      parse_scenario_text(text);
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error(crowd("safety: {filter: cbf, margin: -0.1}\n")),
            "safety.margin: must be >= 0, got -0.1");
  EXPECT_NE(error(crowd("safety: {filter: bcf}\n")).find("safety.filter: unknown safety filter 'bcf'"),
            std::string::npos);
  // On the force path there is no velocity command to filter.
  const std::string force =
      "team: {count: 2, model: {type: unicycle, preset: turtlebot3_burger}, initial: {poses: "
      "[[0, 0, 0], [1, 0, 0]]}}\ngraph: {type: path}\nsafety: {filter: cbf}\n";
  EXPECT_NE(error(force).find("safety.filter: cbf filters the velocity command of Section V's path"),
            std::string::npos)
      << error(force);
}

}  // namespace
}  // namespace rendezvous
