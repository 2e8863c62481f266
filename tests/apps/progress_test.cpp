// Progress on stderr (apps/progress.hpp): the line's content and its ETA rule,
// and, end to end, periodic lines in a log (stderr a pipe) and silence with --quiet.

#include "progress.hpp"

#include <algorithm>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_fixture.hpp"

namespace {

using namespace rendezvous::cli_testing;
using rendezvous::cli::ProgressReporter;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

TEST(ProgressLine, ShowsPercentageRateAndEta) {
  const ProgressReporter sim("rendezvous run: simulating", ProgressReporter::Unit::kSimulatedSeconds,
                             true);
  // 15 of 60 simulated s in 2 wall s: 7.5 sim s/s, 45 s left = 6 s.
  EXPECT_EQ(sim.line(15.0, 60.0, 2.0),
            "rendezvous run: simulating  25%  t = 15.00 / 60.00 s  7.5 sim s/s  ETA 0m06s");
  const ProgressReporter runs("rendezvous sweep:", ProgressReporter::Unit::kRuns, true);
  // 1200 of 3000 runs in 100 s: 12 runs/s, 1800 left = 150 s.
  EXPECT_EQ(runs.line(1200, 3000, 100.0),
            "rendezvous sweep:  40%  1200/3000 runs  12.0 runs/s  ETA 2m30s");
  EXPECT_EQ(runs.line(3000, 3000, 250.0), "rendezvous sweep: 100%  3000/3000 runs  12.0 runs/s  done");
}

// The sweep once showed "ETA 2m53s" for a 3 s job, extrapolated from its first run.
TEST(ProgressLine, NoRateOrEtaBeforeASecondOfWorkIsMeasured) {
  const ProgressReporter runs("rendezvous sweep:", ProgressReporter::Unit::kRuns, true);
  EXPECT_EQ(runs.line(1, 3000, 0.01), "rendezvous sweep:   0%  1/3000 runs  -- runs/s  ETA --");
  EXPECT_EQ(runs.line(10, 3000, 0.99), "rendezvous sweep:   0%  10/3000 runs  -- runs/s  ETA --");
  EXPECT_NE(runs.line(10, 3000, 1.0).find("10.0 runs/s  ETA 4m59s"), std::string::npos);
}

// A log line at every update (interval 0), so the count does not depend on how fast
// the machine runs: a 0.05 s period once gave only the last line on a machine that
// ran the 10 s in 0.11 s. The plant mismatch (realism) keeps it on the reference Simulator.
const std::vector<std::string> kLongRun = {"experiment1_ideal.yaml",       "--set",
                                           "realism.plant.mass_scale=1.2", "--set",
                                           "simulation.duration=10",       "--no-timing"};

std::vector<std::string> long_run(const std::string& out) {
  std::vector<std::string> args = {"run", kScenarios + "/" + kLongRun[0]};
  args.insert(args.end(), kLongRun.begin() + 1, kLongRun.end());
  args.insert(args.end(), {"--out", out});
  return args;
}

TEST_F(CliTest, RunWritesPeriodicProgressLinesWhenStderrIsAPipe) {
  const Outcome o =
      run_stderr_piped(long_run((tmp_ / "a").string()), "RENDEZVOUS_PROGRESS_INTERVAL_S=0");
  ASSERT_EQ(o.code, 0) << o.err;
  static const std::regex progress(
      R"(^rendezvous run: simulating +\d+%  t = \d+\.\d\d / 10\.00 s  .*(sim s/s  ETA|done).*$)");
  std::vector<std::string> lines;
  for (const std::string& l : lines_of(o.err)) {
    EXPECT_EQ(l.find('\r'), std::string::npos) << "a log gets no carriage returns: " << l;
    if (std::regex_match(l, progress)) lines.push_back(l);
  }
  ASSERT_GE(lines.size(), 3u) << o.err;  // at least two periodic lines and the last one
  EXPECT_NE(lines.back().find("100%  t = 10.00 / 10.00 s"), std::string::npos) << lines.back();
  EXPECT_EQ(std::count(lines.begin(), lines.end(), lines.back()), 1) << "the last line twice";
}

TEST_F(CliTest, QuietRunPrintsNothing) {
  std::vector<std::string> args = long_run((tmp_ / "q").string());
  args.push_back("--quiet");
  const Outcome o = run_stderr_piped(args, "RENDEZVOUS_PROGRESS_INTERVAL_S=0");
  EXPECT_EQ(o.code, 0);
  EXPECT_EQ(o.err, "");
  EXPECT_EQ(o.out, "");
}

TEST_F(CliTest, SweepWritesProgressLinesWhenStderrIsAPipeAndNoneWhenQuiet) {
  // Runs reach the progress callback a chunk (kSweepChunk = 32) at a time: 96 cheap
  // runs on one thread are three updates, each a log line at interval 0.
  const auto scenario = write("s.yaml", R"(
name: s
robots:
  - {name: a, model: {type: point_mass}, initial_pose: [0, 0]}
  - {name: b, model: {type: point_mass}, initial_pose: [3, 0]}
graph: {type: path}
simulation: {duration: 10}
sweep: {seeds: 96}
)");
  const std::vector<std::string> args = {"sweep", scenario.string(), "--threads", "1", "--no-plots"};
  std::vector<std::string> loud = args;
  loud.insert(loud.end(), {"--out", (tmp_ / "loud").string()});
  const Outcome o = run_stderr_piped(loud, "RENDEZVOUS_PROGRESS_INTERVAL_S=0");
  ASSERT_EQ(o.code, 0) << o.err;
  static const std::regex progress(R"(^rendezvous sweep: +\d+%  \d+/96 runs  .*$)");
  std::size_t n = 0;
  for (const std::string& l : lines_of(o.err)) n += std::regex_match(l, progress) ? 1 : 0;
  EXPECT_GE(n, 2u) << o.err;

  std::vector<std::string> quiet = args;
  quiet.insert(quiet.end(), {"--out", (tmp_ / "quiet").string(), "--quiet"});
  const Outcome q = run_stderr_piped(quiet, "RENDEZVOUS_PROGRESS_INTERVAL_S=0");
  EXPECT_EQ(q.code, 0);
  EXPECT_EQ(q.err, "");
  EXPECT_EQ(q.out, "");
}

}  // namespace
