// `rendezvous run` with plant: {type: mujoco} (docs/physics.md): a short run of a
// 3-robot team reaches rendezvous, a rerun is byte-identical, the optimised engine
// refuses in one line, and bad plant input (a missing MJCF, a model without the wheel
// joints, a bad impairment) is one error line with exit code 2.

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_fixture.hpp"

namespace {

using namespace rendezvous::cli_testing;

const std::string kModel = std::string(RENDEZVOUS_SOURCE_DIR) + "/data/mujoco/turtlebot3_burger.xml";

/// Three Burgers on a path graph, 1.5 m apart, on Section V's velocity path and MuJoCo.
std::string three_burgers(const std::string& plant) {
  return R"(name: three_burgers
seed: 3
robots:
  - {name: a, model: {type: unicycle, preset: turtlebot3_burger}, initial_pose: [0, 0, 0]}
  - {name: b, model: {type: unicycle, preset: turtlebot3_burger}, initial_pose: [1.5, 0.3, 2.0]}
  - {name: c, model: {type: unicycle, preset: turtlebot3_burger}, initial_pose: [0.4, 1.4, -1.0]}
graph: {type: path}
controller: {k_c: 5, gamma: 0.5}
sensing: {delta: 0.6}
integrator: {type: rk4, step: 0.001}
simulation: {duration: 30, output_rate_hz: 20, stop_after_rendezvous_s: 1}
realism:
  actuation: {command: velocity, max_speed: 0.22, max_turn_rate: 2.84}
plant: )" +
         plant + "\n";
}

TEST_F(CliTest, MujocoRunOfThreeBurgersReachesRendezvous) {
  const fs::path file =
      write("three.yaml", three_burgers("{type: mujoco, payload: [{time: 1, robot: b, mass: 0.5}]}"));
  const fs::path out = tmp_ / "out";
  const Outcome o = run({"run", file.string(), "--out", out.string(), "--no-timing"});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.out.rfind("rendezvous reached at t = ", 0), 0u) << o.out;
  EXPECT_EQ(o.err,
            "rendezvous: reference engine: plant 'mujoco' is stepped in lockstep by the "
            "reference Simulator\n");
  const auto summary = nlohmann::json::parse(read(out / "summary.json"));
  EXPECT_EQ(summary["status"], "ok");
  EXPECT_EQ(summary["rendezvous_reached"], true);
  EXPECT_EQ(summary["engine"], "reference");
  // The resolved scenario names the plant, its impairments and the payload change.
  const std::string resolved = read(out / "scenario.yaml");
  EXPECT_NE(resolved.find("plant:\n  type: mujoco\n  model: \"default\""), std::string::npos)
      << resolved;
  EXPECT_NE(resolved.find("robot: 1\n      mass: 0.5"), std::string::npos) << resolved;
}

TEST_F(CliTest, MujocoRerunIsByteIdentical) {
  const fs::path file = write("three.yaml", three_burgers("{type: mujoco, motor_gain_std: 0.05}"));
  const fs::path a = tmp_ / "a", b = tmp_ / "b", c = tmp_ / "c";
  for (const fs::path& out : {a, b})
    ASSERT_EQ(run({"run", file.string(), "--out", out.string(), "--no-timing", "--quiet"}).code, 0);
  // The resolved scenario reproduces the run too.
  ASSERT_EQ(
      run({"run", (a / "scenario.yaml").string(), "--out", c.string(), "--no-timing", "--quiet"}).code,
      0);
  for (const char* f : {"timeseries.csv", "robots.csv", "summary.json", "scenario.yaml"}) {
    EXPECT_EQ(read(a / f), read(b / f)) << f;
    EXPECT_EQ(read(a / f), read(c / f)) << f;
  }
  // Another seed draws other motor gains: another run.
  const fs::path d = tmp_ / "d";
  ASSERT_EQ(
      run({"run", file.string(), "--set", "seed=4", "--out", d.string(), "--no-timing", "--quiet"}).code,
      0);
  EXPECT_NE(read(a / "robots.csv"), read(d / "robots.csv"));
}

TEST_F(CliTest, MujocoOnTheOptimisedEngineIsOneErrorLine) {
  const fs::path file = write("three.yaml", three_burgers("{type: mujoco}"));
  expect_error(run({"run", file.string(), "--engine", "optimised", "--out", (tmp_ / "o").string()}), 2,
               "engine optimised: plant 'mujoco' is stepped in lockstep by the reference Simulator");
}

TEST_F(CliTest, BadPlantInputIsOneErrorLine) {
  const auto run_with = [&](const std::string& plant) {
    return run(
        {"run", write("bad.yaml", three_burgers(plant)).string(), "--out", (tmp_ / "bad").string()});
  };
  expect_error(
      run_with("{type: mujoco, model: /nonexistent/burger.xml}"), 2,
      "plant.model: /nonexistent/burger.xml: cannot read the MJCF model file (missing or unreadable)");
  // A model whose wheels are not named left_wheel / right_wheel.
  std::ifstream in(kModel);
  std::stringstream ss;
  ss << in.rdbuf();
  const fs::path renamed =
      write("renamed.xml",
            std::regex_replace(ss.str(), std::regex("\"left_wheel\""), "\"front_wheel\""));
  expect_error(run_with("{type: mujoco, model: renamed.xml}"), 2,
               "plant.model: " + renamed.string() +
                   ": no joint \"left_wheel\" (the plant drives hinge "
                   "joints left_wheel and right_wheel)");
  // Not MJCF at all: MuJoCo's own parse error, on one line.
  write("junk.xml", "<mujoco><worldbody><body name=\"burger\">\n</mujoco>\n");
  expect_error(run_with("{type: mujoco, model: junk.xml}"), 2, "junk.xml: MuJoCo cannot load it: ");
  expect_error(run_with("{type: mujoco, timestep: 0}"), 2, "plant.timestep: must be > 0, got 0");
  expect_error(run_with("{type: mujoco, motor_gain: [1]}"), 2,
               "plant.motor_gain: expected a list of 2 numbers [left, right], got 1 entry");
  expect_error(run_with("{type: bullet}"), 2, "plant.type: unknown plant type 'bullet'");
  expect_error(run_with("{type: mujoco, payload: [{time: 1, robot: z, mass: 1}]}"), 2,
               "plant.payload[0].robot");
  expect_error(run_with("{type: mujoco, frction: 1}"), 2, "plant.frction: unknown key");
}

TEST_F(CliTest, MujocoNeedsTheVelocityPath) {
  std::string text = three_burgers("{type: mujoco}");
  text = std::regex_replace(text, std::regex("command: velocity, "), "");
  expect_error(run({"run", write("force.yaml", text).string(), "--out", (tmp_ / "f").string()}), 2,
               "plant: mujoco is driven by Section V's velocity commands; set "
               "realism.actuation.command: velocity");
}

}  // namespace
