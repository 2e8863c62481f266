// One vocabulary for the command line: the same flags in run and sweep, the old
// spelling --no-plot still working (and saying so once), "did you mean" for
// unknown flags and scenario keys, a directory given as a scenario, what the
// sweep table and validate's line print for the model and the realism block.

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_fixture.hpp"

namespace {

using namespace rendezvous::cli_testing;

// Two planar point masses, 2 seeds: a sweep of a fraction of a second.
const std::string kPointMassSweep = R"(
name: pm
robots:
  - {name: a, model: {type: point_mass}, initial_pose: [0, 0]}
  - {name: b, model: {type: point_mass}, initial_pose: [2, 0]}
graph: {type: path}
simulation: {duration: 2, output_rate_hz: 10}
sweep: {seeds: 2}
)";

std::size_t count(const std::string& text, const std::string& needle) {
  std::size_t n = 0;
  for (std::size_t at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) {
    ++n;
  }
  return n;
}

TEST_F(CliTest, RunAndSweepSpellTheSharedOptionsAlike) {
  const std::string run_help = run({"run", "--help"}).out;
  const std::string sweep_help = run({"sweep", "--help"}).out;
  const std::string submit_help = run({"sweep-submit", "--help"}).out;
  for (const char* flag : {"--out", "--set", "--no-plots", "--quiet", "-q"}) {
    EXPECT_NE(run_help.find(flag), std::string::npos) << "run --help lacks " << flag;
    EXPECT_NE(sweep_help.find(flag), std::string::npos) << "sweep --help lacks " << flag;
    EXPECT_NE(submit_help.find(flag), std::string::npos) << "sweep-submit --help lacks " << flag;
  }
  // The old spelling is hidden from --help.
  EXPECT_EQ(count(sweep_help, "--no-plot "), 0u) << sweep_help;
  EXPECT_EQ(count(sweep_help, "--no-plot\n"), 0u) << sweep_help;
}

TEST_F(CliTest, OldNoPlotStillWorksInSweepAndSaysOnceThatItIsDeprecated) {
  const auto scenario = write("pm.yaml", kPointMassSweep);
  const auto out = tmp_ / "sweep";
  const Outcome o = run(
      {"sweep", scenario.string(), "--out", out.string(), "--threads", "1", "--no-plot", "--no-plot"});
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(count(o.err, "rendezvous: warning: --no-plot is deprecated; use --no-plots"), 1u) << o.err;
  EXPECT_TRUE(fs::exists(out / "summary.csv"));
  EXPECT_FALSE(fs::exists(out / "figures"));  // no plotting, as --no-plots
}

TEST_F(CliTest, SweepTablePrintsThePeaksThatApplyToTheModel) {
  const auto pm = write("pm.yaml", kPointMassSweep);
  const Outcome o =
      run({"sweep", pm.string(), "--out", (tmp_ / "pm2").string(), "--threads", "1", "--no-plots"});
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find(
                "| runs | success | diverged | median t [s] | p90 t [s] | median final dist [m] |"),
            std::string::npos)
      << o.out;
  EXPECT_EQ(o.out.find("peak v"), std::string::npos) << o.out;  // point masses have no v, omega
  // Unicycles have them.
  const auto uni = write("uni.yaml", R"(
name: uni
robots:
  - {name: a, model: {type: unicycle}, initial_pose: [0, 0, 0]}
  - {name: b, model: {type: unicycle}, initial_pose: [2, 0, 1]}
graph: {type: path}
simulation: {duration: 2, output_rate_hz: 10}
sweep: {seeds: 2}
)");
  const Outcome u =
      run({"sweep", uni.string(), "--out", (tmp_ / "uni").string(), "--threads", "1", "--no-plots"});
  EXPECT_EQ(u.code, 0) << u.err;
  EXPECT_NE(u.out.find("| peak v [m/s] | peak w [rad/s] |"), std::string::npos) << u.out;
}

TEST_F(CliTest, UnknownFlagsGetADidYouMean) {
  const std::string scenario = kScenarios + "/experiment1_ideal.yaml";
  expect_error(run({"run", scenario, "--no-plot", "--out", (tmp_ / "x").string()}), 2,
               "run: unknown option --no-plot; did you mean --no-plots? (see rendezvous run --help)");
  expect_error(run({"sweep", scenario, "--qiet"}), 2,
               "sweep: unknown option --qiet; did you mean --quiet?");
  expect_error(run({"validate", scenario, "--resovled"}), 2,
               "validate: unknown option --resovled; did you mean --resolved?");
  expect_error(run({"validate", scenario, "--colour=red"}), 2,
               "validate: unknown option --colour (see rendezvous validate --help)");
  expect_error(run({"validate", scenario, "extra.yaml"}), 2,
               "validate: unexpected argument 'extra.yaml'");
  EXPECT_FALSE(fs::exists(tmp_ / "x"));
}

TEST_F(CliTest, UnknownScenarioKeysGetADidYouMean) {
  const auto bad = write("bad.yaml",
                         "name: bad\nteam: {count: 2, model: {type: point_mass}, "
                         "initial: {poses: [[0, 0], [1, 0]]}}\ngraph: {type: path}\n"
                         "controller: {kc: 2}\n");
  expect_error(run({"validate", bad.string()}), 2,
               "controller.kc: unknown key; did you mean k_c? (expected one of: k_c, gamma,");
  expect_error(run({"validate", kScenarios + "/experiment1_ideal.yaml", "--set", "sensing.detla=1"}), 2,
               "sensing.detla: unknown key; did you mean delta?");
}

TEST_F(CliTest, ADirectoryGivenAsTheScenarioSaysSo) {
  for (const char* command : {"run", "validate", "sweep"}) {
    expect_error(run({command, kScenarios}), 2,
                 kScenarios + ": is a directory, expected a scenario file");
  }
}

TEST_F(CliTest, ValidateNamesTheRealismSettingsWhenOn) {
  const std::string scenario = kScenarios + "/experiment1_ideal.yaml";
  const Outcome off = run({"validate", scenario});
  EXPECT_EQ(off.code, 0) << off.err;
  EXPECT_EQ(off.out.find("realism"), std::string::npos) << off.out;
  const Outcome on = run({"validate", scenario, "--set", "realism.sensing.noise_std_deg=2", "--set",
                          "realism.sensing.range=3", "--set",
                          "realism.actuation={command: velocity, max_speed: 0.22}"});
  EXPECT_EQ(on.code, 0) << on.err;
  EXPECT_NE(on.out.find("; realism: sensing noise_std_deg 2, range 3; actuation velocity, "
                        "max_speed 0.22\n"),
            std::string::npos)
      << on.out;
}

}  // namespace
