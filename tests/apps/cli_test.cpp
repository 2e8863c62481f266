// End-to-end tests of the `rendezvous` executable: exit codes, one-line errors,
// every shipped scenario, and byte-identical reruns of a resolved scenario.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_fixture.hpp"
#include "commands.hpp"

namespace {

using namespace rendezvous::cli_testing;
namespace cli = rendezvous::cli;

std::vector<std::string> shipped() {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(kScenarios)) {
    if (e.path().extension() == ".yaml") files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

TEST_F(CliTest, HelpForTheProgramAndEverySubcommand) {
  for (const std::vector<std::string>& args : {std::vector<std::string>{"--help"},
                                               {"run", "--help"},
                                               {"validate", "--help"},
                                               {"plot", "--help"}}) {
    const Outcome o = run(args);
    EXPECT_EQ(o.code, 0) << args.front();
    EXPECT_NE(o.out.find("Usage:"), std::string::npos) << o.out;
    EXPECT_EQ(o.err, "");
  }
  EXPECT_NE(run({"run", "--help"}).out.find("--no-timing"), std::string::npos);
  EXPECT_NE(run({"--help"}).out.find("validate"), std::string::npos);
  const Outcome v = run({"--version"});
  EXPECT_EQ(v.code, 0);
  EXPECT_EQ(v.out.rfind("rendezvous ", 0), 0u) << v.out;
}

TEST_F(CliTest, ValidateEachShippedScenario) {
  for (const std::string& file : shipped()) {
    const Outcome o = run({"validate", file});
    EXPECT_EQ(o.code, 0) << file << ": " << o.err;
    EXPECT_EQ(o.out.rfind("scenario OK: ", 0), 0u) << o.out;
    EXPECT_EQ(o.err, "");
  }
  const Outcome o = run({"validate", kScenarios + "/experiment1_ideal.yaml"});
  EXPECT_NE(o.out.find("6 robots (unicycle)"), std::string::npos) << o.out;
}

TEST_F(CliTest, EveryShippedScenarioRunsToRendezvous) {
  const std::vector<std::string> files = shipped();
  ASSERT_GE(files.size(), 5u);
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    const fs::path out = tmp_ / fs::path(file).stem();
    const Outcome o = run({"run", file, "--out", out.string()});
    ASSERT_EQ(o.code, 0) << o.err;
    EXPECT_EQ(o.out.rfind("rendezvous reached at t = ", 0), 0u) << o.out;
    // Distances in the unit of q (RobotStructure::position_unit): radians for the arms.
    const bool arms = fs::path(file).stem() == "arms";
    EXPECT_NE(o.out.find(arms ? " rad, spread " : " m, spread "), std::string::npos) << o.out;
    const auto summary = nlohmann::json::parse(read(out / "summary.json"));
    // stderr is not a terminal: progress lines only for a run of more than 5 s; besides
    // them, under --engine auto a scenario the optimised engine cannot run says so in
    // exactly one line.
    std::string err;
    std::istringstream lines(o.err);
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind("rendezvous run: simulating ", 0) != 0) err += line + "\n";
    }
    if (summary["engine"] == "optimised") {
      EXPECT_EQ(err, "");
      EXPECT_EQ(summary["engine_note"], "");
    } else {
      EXPECT_EQ(summary["engine"], "reference");
      EXPECT_EQ(err, "rendezvous: " + summary["engine_note"].get<std::string>() + "\n");
      EXPECT_EQ(err.rfind("rendezvous: reference engine: ", 0), 0u) << err;
    }
    EXPECT_EQ(summary["status"], "ok");
    EXPECT_EQ(summary["complete"], true);
    EXPECT_EQ(summary["rendezvous_reached"], true);
    EXPECT_EQ(summary["rendezvous_at_end"], true);
    for (const char* f : {"timeseries.csv", "robots.csv", "scenario.yaml"}) {
      EXPECT_TRUE(fs::exists(out / f)) << f;
    }
  }
}

TEST_F(CliTest, EngineFlagOfRunAndSweep) {
  const std::string e1 = kScenarios + "/experiment1_ideal.yaml";
  const std::string shorter = "simulation.duration=1";
  // Dormand-Prince runs on the reference only (docs/simulator.md, "Engines").
  const std::string dopri = "integrator.type=dopri5";
  for (const char* kind : {"auto", "optimised", "reference"}) {
    const fs::path out = tmp_ / kind;
    const Outcome o = run({"run", e1, "--set", shorter, "--engine", kind, "--out", out.string()});
    ASSERT_EQ(o.code, 0) << kind << ": " << o.err;
    EXPECT_EQ(o.err, "") << kind;
    const auto summary = nlohmann::json::parse(read(out / "summary.json"));
    EXPECT_EQ(summary["engine"], std::string(kind) == "reference" ? "reference" : "optimised");
  }
  // Dormand-Prince has no optimised loop: auto says so once, optimised refuses.
  const std::string why = "integrator other than RK4 (Dormand-Prince runs on the reference Simulator)";
  const Outcome fb =
      run({"run", e1, "--set", shorter, "--set", dopri, "--out", (tmp_ / "dopri").string()});
  ASSERT_EQ(fb.code, 0) << fb.err;
  EXPECT_EQ(fb.err, "rendezvous: reference engine: " + why + "\n");
  expect_error(run({"run", e1, "--set", shorter, "--set", dopri, "--engine", "optimised", "--out",
                    (tmp_ / "dopri2").string()}),
               2, "engine optimised: " + why);
  for (const std::vector<std::string>& args : {std::vector<std::string>{"run", e1, "--engine", "fast"},
                                               {"sweep", e1, "--engine", "fast"},
                                               {"run", e1, "--engine"}}) {
    expect_error(run(args), 2, "--engine");
  }
  // sweep: the same values; a fallback is one line, not one per run.
  const std::string grid = "sweep.grid={controller.k_c: [5]}";
  const Outcome sw =
      run({"sweep", e1, "--set", shorter, "--set", dopri, "--set", "sweep.seeds=3", "--set", grid,
           "--out", (tmp_ / "sw").string(), "--no-plots", "-q", "--threads", "1"});
  ASSERT_EQ(sw.code, 0) << sw.err;
  EXPECT_EQ(sw.err, "rendezvous: reference engine: " + why + "\n");
  const Outcome so =
      run({"sweep", e1, "--set", shorter, "--set", dopri, "--set", "sweep.seeds=2", "--set", grid,
           "--out", (tmp_ / "so").string(), "--no-plots", "-q", "--engine", "optimised"});
  EXPECT_EQ(so.code, 2) << so.err;
  EXPECT_NE(so.err.find("engine optimised: "), std::string::npos) << so.err;
}

TEST_F(CliTest, Experiment2LosesAndRegainsRendezvous) {
  const fs::path out = tmp_ / "e2";
  const Outcome o = run({"run", kScenarios + "/experiment2_ideal.yaml", "--out", out.string()});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("lost at 28.00 s (event: relocate tb3_5); regained at "), std::string::npos)
      << o.out;
  const auto summary = nlohmann::json::parse(read(out / "summary.json"));
  ASSERT_EQ(summary["events"].size(), 1u);
  EXPECT_EQ(summary["events"][0]["lost"], true);
  EXPECT_GT(summary["events"][0]["regained_time_s"].get<double>(), 28.0);
}

TEST_F(CliTest, RerunOfTheResolvedScenarioIsByteIdentical) {
  const fs::path a = tmp_ / "a";
  const fs::path b = tmp_ / "b";
  ASSERT_EQ(run({"run", kScenarios + "/experiment2_ideal.yaml", "--out", a.string(), "--no-timing",
                 "--quiet"})
                .code,
            0);
  const Outcome o =
      run({"run", (a / "scenario.yaml").string(), "--out", b.string(), "--no-timing", "--quiet"});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.out, "");  // --quiet
  for (const char* f : {"timeseries.csv", "robots.csv", "summary.json", "scenario.yaml"}) {
    EXPECT_EQ(read(a / f), read(b / f)) << f;
  }
}

// The default thread count at its threshold (the files are the same for every count, so
// the test below cannot see it).
TEST(RunThreads, TwoFromTheThresholdOnTwoOrMoreCores) {
  EXPECT_EQ(cli::run_threads(cli::kThreadedRunRobots - 1, 2), 1);
  EXPECT_EQ(cli::run_threads(cli::kThreadedRunRobots, 2), 2);
  EXPECT_EQ(cli::run_threads(cli::kThreadedRunRobots, 64), 2);
  EXPECT_EQ(cli::run_threads(cli::kThreadedRunRobots, 1), 1);
  EXPECT_EQ(cli::run_threads(10, 2), 1);
}

// `run --threads N` and its default (2 threads from 3 x 10^4 robots on a machine with two
// or more cores, apps/commands.hpp's run_threads): the same files for every count, on a
// team at the threshold (the default against one thread), on a 10^4 team given 1, 2 and 3
// threads (its V check, set-up and write split too) and on Experiment 1.
TEST_F(CliTest, RunWritesTheSameFilesForEveryThreadCount) {
  const std::string big = std::string(RENDEZVOUS_SOURCE_DIR) + "/bench/scenarios/point_masses_1e5.yaml";
  auto team_of = [](const char* n) {
    return std::vector<std::string>{"--set", std::string("team.count=") + n,
                                    "--set", std::string("limits.robots=") + n,
                                    "--set", "simulation.duration=0.003",
                                    "--set", "simulation.output_rate_hz=1000"};
  };
  struct Case {
    std::string scenario;
    std::vector<std::string> sets;
    std::vector<const char*> threads;  // "": the default
  };
  const std::string at_threshold = std::to_string(cli::kThreadedRunRobots);
  const Case cases[] = {{big, team_of(at_threshold.c_str()), {"", "1"}},
                        {big, team_of("10000"), {"1", "2", "3"}},
                        {kScenarios + "/experiment1.yaml", {}, {"", "2"}}};
  for (const Case& c : cases) {
    std::vector<std::string> outs;
    for (const char* threads : c.threads) {
      const fs::path dir = tmp_ / ("threads" + std::string(threads));
      std::vector<std::string> args = {"run",         c.scenario,   "--out",   dir.string(),
                                       "--no-timing", "--no-plots", "--quiet", "--force"};
      args.insert(args.end(), c.sets.begin(), c.sets.end());
      if (*threads != '\0') args.insert(args.end(), {"--threads", threads});
      const Outcome o = run(args);
      ASSERT_EQ(o.code, 0) << c.scenario << " --threads " << threads << ": " << o.err;
      std::string all;
      for (const char* f : {"timeseries.csv", "robots.csv", "summary.json", "scenario.yaml"})
        all += read(dir / f) + '\0';
      outs.push_back(all);
    }
    for (std::size_t k = 1; k < outs.size(); ++k)
      EXPECT_TRUE(outs[k] == outs[0]) << c.scenario << ": run " << k << " differs";
  }
  // A bad count: one error line that names the option, exit code 2.
  for (const char* bad : {"0", "257", "abc"}) {
    const auto o = run({"run", kScenarios + "/experiment1.yaml", "--threads", bad});
    EXPECT_EQ(o.code, 2) << bad;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << bad << ": " << o.err;
    EXPECT_EQ(o.err.rfind("rendezvous: error: ", 0), 0u) << bad << ": " << o.err;
    EXPECT_NE(o.err.find("--threads"), std::string::npos) << bad << ": " << o.err;
  }
}

TEST_F(CliTest, OverridesAndDefaultOutputDirectory) {
  const fs::path cwd = fs::current_path();
  fs::current_path(tmp_);
  const Outcome o = run({"run", "--set", "simulation.duration=3", kScenarios + "/arms.yaml", "--set",
                         "controller.k_c=4", "--quiet"});
  fs::current_path(cwd);
  ASSERT_EQ(o.code, 0) << o.err;
  const std::string resolved = read(tmp_ / "out" / "arms" / "scenario.yaml");
  EXPECT_NE(resolved.find("duration: 3\n"), std::string::npos);
  EXPECT_NE(resolved.find("k_c: 4\n"), std::string::npos);
}

TEST_F(CliTest, InvalidInputIsOneLineAndExitCode2) {
  const std::string e1 = kScenarios + "/experiment1_ideal.yaml";
  expect_error(run({"validate", write("bad.yaml", "name: x\nteam: {count: [1\n").string()}), 2,
               "bad.yaml:");
  expect_error(run({"validate", write("bad.yaml", "name: x\nteam: {count: [1\n").string()}), 2,
               "malformed YAML");
  expect_error(run({"validate", e1, "--set", "team.model.type=quadrotor"}), 2,
               "team.model.type: unknown model type 'quadrotor'");
  expect_error(run({"run", e1, "--set", "controller.k_c=-1", "--out", (tmp_ / "x").string()}), 2,
               "controller.k_c: must be > 0, got -1");
  expect_error(run({"validate", e1, "--set", "graph.edges=[[0, 1], [2, 3]]"}), 2,
               "graph: disconnected graph (4 components)");
  expect_error(run({"validate", e1, "--set", "controller.k_c"}), 2,
               "--set controller.k_c: expected key.path=value");
  expect_error(run({"validate", e1, "--set", "robots[2].model.mass=1.5"}), 2,
               "--set robots[2].model.mass: robots does not exist");
  expect_error(run({"validate", (tmp_ / "missing.yaml").string()}), 2,
               "cannot read scenario: No such file or directory");
  expect_error(run({"run", e1, "--bogus"}), 2, "--bogus");
  expect_error(run({"frobnicate"}), 2, "unknown subcommand 'frobnicate'");
  expect_error(run({}), 2, "subcommand");
  expect_error(run({"run"}), 2, "scenario is required");
  EXPECT_FALSE(fs::exists(tmp_ / "x"));
}

TEST_F(CliTest, UnwritableOutputIsExitCode5) {
  std::ofstream(tmp_ / "file") << "x";
  const std::string bad = (tmp_ / "file" / "out").string();
  expect_error(run({"run", kScenarios + "/experiment1_ideal.yaml", "--out", bad}), 5,
               "cannot create output directory '" + bad + "': Not a directory");
}

TEST_F(CliTest, DivergenceIsExitCode3AndStillWritesTheRun) {
  const fs::path out = tmp_ / "div";
  const Outcome o = run({"run", kScenarios + "/experiment1_ideal.yaml", "--out", out.string(), "--set",
                         "simulation.divergence_bound=1"});
  EXPECT_EQ(o.code, 3) << o.err;
  EXPECT_EQ(o.err.rfind("rendezvous: error: run diverged: ", 0), 0u) << o.err;
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1);
  const auto summary = nlohmann::json::parse(read(out / "summary.json"));
  EXPECT_EQ(summary["status"], "diverged");
  EXPECT_EQ(summary["complete"], true);
}

TEST_F(CliTest, CoincidenceStopIsExitCode4) {
  const fs::path out = tmp_ / "coin";
  const Outcome o = run({"run", kScenarios + "/experiment1_ideal.yaml", "--out", out.string(), "--set",
                         "sensing={delta: 0, coincidence: stop, coincidence_radius: 0.05}"});
  EXPECT_EQ(o.code, 4) << o.err;
  // delta = 0 runs on the optimised engine: no note line; the footprint warning, then
  // the error line.
  EXPECT_EQ(o.err.find("rendezvous: reference engine: "), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("\nrendezvous: error: run stopped: robots tb3_0 and tb3_5 met at t = 0.508 s"),
            std::string::npos)
      << o.err;
  const auto summary = nlohmann::json::parse(read(out / "summary.json"));
  EXPECT_EQ(summary["status"], "coincidence");
  EXPECT_EQ(summary["engine"], "optimised");
}

TEST_F(CliTest, ValuesThatOverflowDuringTheRunExitWith3AndCompleteOutputs) {
  // Found by mutating the shipped scenarios: validate said OK, then the run ended
  // with exit 2 and no outputs ("point_mass: state must be finite").
  const std::string two =
      "robots:\n  - {name: a, model: {type: point_mass, mass: 1e-300}, initial_pose: [0, 0]}\n"
      "  - {name: b, model: {type: point_mass}, initial_pose: [1, 0.5]}\n"
      "graph: {type: path}\nsimulation: {duration: 2}\n";
  const fs::path file = write("tiny_mass.yaml", two);
  EXPECT_EQ(run({"validate", file.string()}).code, 0);
  for (const std::string& k_c : {"5", "1e200"}) {
    SCOPED_TRACE(k_c);
    const fs::path out = tmp_ / ("o" + k_c);
    const Outcome o =
        run({"run", file.string(), "--out", out.string(), "--set", "controller.k_c=" + k_c, "--set",
             k_c == "5" ? "robots[0].model.mass=1e-300" : "robots[0].model.mass=1"});
    EXPECT_EQ(o.code, 3) << o.err;
    EXPECT_EQ(o.err.rfind("rendezvous: error: run diverged: ", 0), 0u) << o.err;
    const auto summary = nlohmann::json::parse(read(out / "summary.json"));
    EXPECT_EQ(summary["status"], "diverged");
    EXPECT_EQ(summary["complete"], true);
    for (const char* f : {"timeseries.csv", "robots.csv", "scenario.yaml"}) {
      EXPECT_TRUE(fs::exists(out / f)) << f;
    }
  }
}

TEST_F(CliTest, WorkBeyondTheLimitsIsRefusedByValidateWithTheNumberItImplies) {
  const std::string e1 = kScenarios + "/experiment1_ideal.yaml";
  expect_error(run({"validate", e1, "--set", "integrator.step=5e-324"}), 2,
               "integrator.step: a step of 5e-324 s over 40 s (simulation.duration) implies more "
               "than 1.8e308 integrator steps, above limits.steps = 100000000");
  expect_error(run({"validate", e1, "--set", "team.count=30000", "--set", "graph={type: complete}",
                    "--set", "limits.robots=30000", "--set", "team.initial.random.min_separation=0"}),
               2, "graph: a complete graph on 30000 robots implies 449985000 edges");
  const Outcome raised = run({"validate", e1, "--set", "simulation.output_rate_hz=1e4", "--set",
                              "limits.steps=1e9", "--set", "limits.output_rows=1e8"});
  EXPECT_EQ(raised.code, 0) << raised.err;
}

TEST_F(CliTest, ErrorLinesCapAndEscapeTheValuesTheyEcho) {
  std::string big = "controller.k_c=";
  big += std::string(100000, 'x');  // one argument may hold at most 128 KiB
  const Outcome o = run({"validate", kScenarios + "/experiment1_ideal.yaml", "--set", big});
  expect_error(o, 2, "controller.k_c: expected a number, got 'xxxx");
  EXPECT_LT(o.err.size(), 300u);
  const fs::path bin = write("binary.yaml", std::string("name: x\nteam: {count: \"\xff\x01\"}\n"));
  const Outcome b = run({"validate", bin.string()});
  EXPECT_EQ(b.code, 2) << b.err;
  EXPECT_EQ(b.err.find('\xff'), std::string::npos) << b.err;
  EXPECT_EQ(b.err.find('\x01'), std::string::npos) << b.err;
  expect_error(run({"validate", write("two.yaml", "name: x\n---\nname: y\n").string()}), 2,
               "two.yaml:2:1: a second YAML document");
}

// ---------------------------------------------------------------------------
// Output folders: replaced as a whole, never mixed, never half-written
// ---------------------------------------------------------------------------

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST_F(CliTest, RunReplacesAnEarlierRunsFolderAsAWhole) {
  const fs::path out = tmp_ / "e1";
  const std::string e1 = kScenarios + "/experiment1_ideal.yaml";
  ASSERT_EQ(run({"run", e1, "--out", out.string(), "--set", "simulation.duration=2"}).code, 0);
  // What an earlier plotted run leaves: the report and figures of that run.
  std::ofstream(out / "report.html") << "<p>rendezvous at 4.85 s</p>";
  fs::create_directories(out / "figures");
  std::ofstream(out / "figures" / "trajectories.png") << "old";
  const Outcome o = run({"run", e1, "--out", out.string(), "--set", "simulation.duration=3"});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(entries(out),
            (std::vector<std::string>{"robots.csv", "scenario.yaml", "summary.json", "timeseries.csv"}));
  EXPECT_EQ(nlohmann::json::parse(read(out / "summary.json"))["end_time_s"], 3.0);
  EXPECT_EQ(entries(tmp_), (std::vector<std::string>{"e1", "stderr.txt", "stdout.txt"}));
}

TEST_F(CliTest, RunRefusesAFolderThatIsNotAnEarlierRunUnlessForced) {
  const fs::path out = tmp_ / "mine";
  fs::create_directories(out);
  std::ofstream(out / "notes.txt") << "keep me";
  const std::string e1 = kScenarios + "/experiment1_ideal.yaml";
  expect_error(run({"run", e1, "--out", out.string(), "--set", "simulation.duration=1"}), 5,
               "'" + out.string() +
                   "' is not empty and is not an earlier run's output (it holds "
                   "'notes.txt'); choose another --out, or pass --force to replace it and everything "
                   "in it");
  EXPECT_EQ(read(out / "notes.txt"), "keep me");
  const Outcome forced =
      run({"run", e1, "--out", out.string(), "--set", "simulation.duration=1", "--force"});
  ASSERT_EQ(forced.code, 0) << forced.err;
  EXPECT_FALSE(fs::exists(out / "notes.txt"));
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  // sweep: the same rule.
  const fs::path sw = tmp_ / "sweep_mine";
  fs::create_directories(sw);
  std::ofstream(sw / "notes.txt") << "keep me";
  expect_error(run({"sweep", kScenarios + "/robustness.yaml", "--out", sw.string(), "-q", "--no-plots"}),
               5, "is not empty and is not an earlier sweep's output (it holds 'notes.txt')");
  expect_error(run({"sweep", kScenarios + "/robustness.yaml", "--out", out.string(), "-q",
                    "--no-plots"}),
               5, "is not an earlier sweep's output (it holds a run's output)");
}

TEST_F(CliTest, AFullDiskLeavesTheEarlierRunIntactAndNoStagingFolder) {
  const fs::path out = tmp_ / "e1";
  const std::string e1 = kScenarios + "/experiment1_ideal.yaml";
  ASSERT_EQ(run({"run", e1, "--out", out.string(), "--set", "simulation.duration=1"}).code, 0);
  const std::string before = read(out / "summary.json");
  // Files may grow to 64 KiB only (EFBIG, as on a full disk; SIGXFSZ ignored).
  const Outcome o = run({"run", e1, "--out", out.string(), "--set", "simulation.duration=20"}, false,
                        "trap '' XFSZ; ulimit -f 64;");
  expect_error(o, 5, "File too large");
  EXPECT_EQ(read(out / "summary.json"), before);
  EXPECT_EQ(entries(tmp_), (std::vector<std::string>{"e1", "stderr.txt", "stdout.txt"}));
}

TEST_F(CliTest, ASigtermDuringTheRunLeavesTheEarlierRunIntactAndNoStagingFolder) {
  const fs::path out = tmp_ / "e1";
  const std::string e1 = kScenarios + "/experiment1_ideal.yaml";
  ASSERT_EQ(run({"run", e1, "--out", out.string(), "--set", "simulation.duration=1"}).code, 0);
  const std::string before = read(out / "summary.json");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::freopen("/dev/null", "w", stdout);
    std::freopen("/dev/null", "w", stderr);
    execl(kCli.c_str(), kCli.c_str(), "run", e1.c_str(), "--out", out.c_str(), "--no-plots", "--set",
          "simulation.duration=10000", static_cast<char*>(nullptr));
    _exit(127);
  }
  // The staging folder exists from before the simulation starts.
  const fs::path staging = tmp_ / (".e1.partial-" + std::to_string(pid));
  for (int k = 0; k < 2000 && !fs::exists(staging); ++k) usleep(5000);
  EXPECT_TRUE(fs::exists(staging));
  kill(pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << status;
  EXPECT_FALSE(fs::exists(staging));
  EXPECT_EQ(read(out / "summary.json"), before);
}

// ---------------------------------------------------------------------------
// Figures: `run` plots by default, `plot DIR` again; plotting problems never lose
// the run's data.
// ---------------------------------------------------------------------------

TEST_F(CliTest, RunWritesFiguresAndReportByDefault) {
  const fs::path out = tmp_ / "e1";
  const Outcome o = run({"run", kScenarios + "/experiment1_ideal.yaml", "--out", out.string(), "--set",
                         "simulation.duration=5"},
                        /*plots=*/true);
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_TRUE(fs::exists(out / "report.html"));
  EXPECT_TRUE(fs::exists(out / "figures" / "trajectories.png"));
  EXPECT_TRUE(fs::exists(out / "figures" / "total_distance.svg"));
}

TEST_F(CliTest, RunWithoutMatplotlibWarnsOnceAndStillSucceeds) {
  // A PYTHONPATH entry whose `matplotlib` cannot be imported stands in for a
  // machine without python3-matplotlib.
  const fs::path block = tmp_ / "block" / "matplotlib";
  fs::create_directories(block);
  std::ofstream(block / "__init__.py") << "raise ImportError('matplotlib blocked by the test')\n";
  const fs::path out = tmp_ / "e1";
  const Outcome o = run({"run", kScenarios + "/experiment1_ideal.yaml", "--out", out.string(), "--set",
                         "simulation.duration=2"},
                        /*plots=*/true, "PYTHONPATH=" + quote((tmp_ / "block").string()));
  EXPECT_EQ(o.code, 0) << o.err;
  // "making figures ..." and one warning.
  EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 2) << o.err;
  EXPECT_NE(o.err.find("rendezvous run: making figures"), std::string::npos) << o.err;
  EXPECT_EQ(o.err.find("warning"), o.err.rfind("warning")) << o.err;
  EXPECT_NE(o.err.find("warning"), std::string::npos) << o.err;
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "robots.csv"));
  EXPECT_FALSE(fs::exists(out / "report.html"));
  // `plot` itself reports the missing dependency with its own exit code.
  const Outcome p = run({"plot", out.string()}, false, "PYTHONPATH=" + quote((tmp_ / "block").string()));
  EXPECT_EQ(p.code, 6) << p.err;
}

TEST_F(CliTest, SweepFindsThePlottingPackageAsPlotDoes) {
  // The sweep's figures come from the package `rendezvous plot` uses, found the same
  // way ($RENDEZVOUS_PLOT_PYTHONPATH here): a stand-in package records its arguments.
  const fs::path pkg = tmp_ / "pkg" / "rendezvous_plot";
  fs::create_directories(pkg);
  std::ofstream(pkg / "__init__.py") << "";
  std::ofstream(pkg / "sweep.py") << "import sys\nopen(sys.argv[1] + '/plotted.txt', 'w').write("
                                     "' '.join(sys.argv[1:]))\n";
  const fs::path out = tmp_ / "sw";
  const std::vector<std::string> args{"sweep", kScenarios + "/experiment1_ideal.yaml",
                                      "--set", "simulation.duration=0.5",
                                      "--set", "sweep.seeds=2",
                                      "--out", out.string(),
                                      "-q"};
  const Outcome o = run(args, true, "RENDEZVOUS_PLOT_PYTHONPATH=" + quote((tmp_ / "pkg").string()));
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(read(out / "plotted.txt"), out.string() + " -q");
  EXPECT_EQ(o.err, "");
  // A package that fails: a warning, and the sweep still succeeds with its files.
  std::ofstream(pkg / "sweep.py") << "raise SystemExit(1)\n";
  std::vector<std::string> again = args;
  again[7] = (tmp_ / "sw2").string();  // the --out
  const Outcome f = run(again, true, "RENDEZVOUS_PLOT_PYTHONPATH=" + quote((tmp_ / "pkg").string()));
  EXPECT_EQ(f.code, 0) << f.err;
  EXPECT_NE(f.err.find("rendezvous sweep: warning: plotting failed"), std::string::npos) << f.err;
  EXPECT_NE(f.err.find("exited with status 1"), std::string::npos) << f.err;
  EXPECT_TRUE(fs::exists(tmp_ / "sw2" / "runs.csv"));
  EXPECT_TRUE(fs::exists(tmp_ / "sw2" / "summary.csv"));
}

TEST_F(CliTest, PlotRemakesFiguresAndRejectsADirectoryThatIsNotARun) {
  const fs::path out = tmp_ / "e1";
  ASSERT_EQ(run({"run", kScenarios + "/experiment1_ideal.yaml", "--out", out.string(), "--set",
                 "simulation.duration=3"})
                .code,
            0);
  EXPECT_FALSE(fs::exists(out / "report.html"));
  const Outcome p = run({"plot", out.string(), "--no-animation"});
  EXPECT_EQ(p.code, 0) << p.err;
  EXPECT_TRUE(fs::exists(out / "report.html"));
  EXPECT_TRUE(fs::exists(out / "figures" / "rendezvous_flag.png"));
  const Outcome bad = run({"plot", tmp_.string()});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("is not a rendezvous run output"), std::string::npos) << bad.err;
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
}

}  // namespace
