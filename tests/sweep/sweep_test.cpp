#include "rendezvous/sweep/sweep.hpp"

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "rendezvous/fast/fast_simulator.hpp"

#include "rendezvous/io/output_folder.hpp"
#include "rendezvous/io/run_output.hpp"
#include "rendezvous/io/scenario.hpp"

namespace rendezvous {
namespace {

namespace fs = std::filesystem;

// A small, fast base: 4 velocity-commanded Burgers on a ring, 6 s at most.
const char* const kBase = R"(
name: tiny_sweep
seed: 11
team:
  count: 4
  model: {type: unicycle, preset: turtlebot3_burger}
  initial:
    random: {min: [-1, -1], max: [1, 1], heading: [-3.14, 3.14], min_separation: 0.4}
graph: {type: ring}
sensing: {delta: 0.3}
integrator: {type: rk4, step: 0.002}
simulation: {duration: 6, stop_after_rendezvous_s: 0.5}
realism:
  actuation: {command: velocity, max_speed: 0.22, max_turn_rate: 2.84}
  sensing: {sample_rate_hz: 50}
sweep:
  seeds: 3
  grid:
    realism.sensing.noise_std_deg: [0, 5]
    realism.sensing.latency_s: [0, 0.1]
)";

fs::path scratch(const std::string& name) {
  const fs::path p = fs::path(RENDEZVOUS_BINARY_DIR) / "test-scratch" / "sweep" / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "(no error)";
}

/// The CSV without the wall-time column (the only field that differs between runs).
std::vector<std::string> rows_without_wall_time(const fs::path& csv, std::size_t keys) {
  std::vector<std::string> out;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    RunRow r = parse_csv_row(line, keys);
    r.wall_time = 0.0;
    out.push_back(csv_row(r));
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Sweep, ExpandsTheGridTimesTheSeedsWithDeterministicSeeds) {
  const SweepSpec spec = parse_sweep_text(kBase, {}, "tiny.yaml");
  EXPECT_EQ(spec.num_points(), 4);
  EXPECT_EQ(spec.num_runs(), 12);
  const std::vector<RunSpec> runs = expand_runs(spec);
  ASSERT_EQ(runs.size(), 12u);
  EXPECT_EQ(runs[5].point, 1);
  EXPECT_EQ(runs[5].replicate, 2);
  EXPECT_EQ(runs[5].values, (std::vector<std::string>{"0", "0.1"}));
  // common random numbers: replicate r has the same seed at every grid point
  EXPECT_EQ(runs[2].seed, runs[5].seed);
  EXPECT_NE(runs[0].seed, runs[1].seed);
  EXPECT_EQ(runs[0].seed, replicate_seed(11, 0));
  // shards partition the runs
  std::set<long> ids;
  for (int k = 1; k <= 3; ++k)
    for (const RunSpec& r : expand_runs(spec, parse_shard(std::to_string(k) + "/3")))
      EXPECT_TRUE(ids.insert(r.run_id).second);
  EXPECT_EQ(ids.size(), 12u);
}

TEST(Sweep, BadInputGivesOneClearError) {
  EXPECT_EQ(error_of([] { parse_shard("3/2"); }), "--shard: expected 1 <= K <= N, got 3/2");
  EXPECT_EQ(error_of([] { parse_shard("0/2"); }), "--shard: expected 1 <= K <= N, got 0/2");
  EXPECT_EQ(error_of([] { parse_shard("two"); }), "--shard: expected K/N (e.g. 2/8), got 'two'");
  EXPECT_EQ(error_of([] { parse_sweep_text(kBase, {"sweep.grid={}"}, "t.yaml"); }),
            "sweep.grid: empty (give at least one key with a list of values, e.g. "
            "realism.sensing.noise_std_deg: [0, 5, 10], or leave grid out to sweep seeds only)");
  EXPECT_EQ(error_of([] {
              parse_sweep_text(kBase, {"sweep.grid={realism.sensing.latency_s: []}"}, "t.yaml");
            }),
            "sweep.grid.realism.sensing.latency_s: expected a non-empty list of values");
  EXPECT_EQ(error_of([] {
              parse_sweep_text(kBase, {"sweep.grid={realism.sensing.noise_std_deg: [1, -2]}"}, "t.yaml");
            }),
            "sweep grid point 1 (realism.sensing.noise_std_deg=-2): "
            "realism.sensing.noise_std_deg: must be >= 0, got -2");
  EXPECT_EQ(error_of([] {
              parse_sweep_text(kBase, {"sweep.grid={realism.sensing.latency_s: [0.03]}"}, "t.yaml");
            }),
            "sweep grid point 0 (realism.sensing.latency_s=0.03): realism.sensing.latency_s: "
            "0.03 s is not a whole number of sensor periods (0.02 s, i.e. 1 / sample_rate_hz "
            "or the integrator step); use a multiple such as 0.04 s");
  EXPECT_EQ(error_of([] { parse_sweep_text(kBase, {"sweep.seeds=0"}, "t.yaml"); }),
            "sweep.seeds: expected a whole number >= 1, got '0'");
}

TEST(Sweep, InterruptedSweepResumesToTheSameRows) {
  const SweepSpec spec = parse_sweep_text(kBase, {}, "tiny.yaml");
  const fs::path full = scratch("full"), part = scratch("part");
  SweepOptions o;
  o.out_dir = full.string();
  o.threads = 2;
  const SweepOutcome a = run_sweep(spec, o);
  EXPECT_TRUE(a.complete);
  EXPECT_EQ(a.ran, 12);
  EXPECT_TRUE(fs::exists(full / "summary.csv"));

  // Interrupt after 5 runs, then tear the CSV as a kill mid-write would, and add
  // a finished-but-unjournaled row.
  o.out_dir = part.string();
  o.max_runs = 5;
  const SweepOutcome b = run_sweep(spec, o);
  EXPECT_FALSE(b.complete);
  EXPECT_EQ(b.done, 5);
  EXPECT_FALSE(fs::exists(part / "summary.csv"));
  {
    std::ofstream csv(part / "runs.csv", std::ios::app);
    csv << "11,3,2,123,5,0.1,ok,1,1,2.5";  // torn: no newline, too few fields
  }
  // Without --resume the directory is refused.
  o.max_runs = -1;
  EXPECT_NE(error_of([&] { run_sweep(spec, o); }).find("pass --resume"), std::string::npos);
  o.resume = true;
  const SweepOutcome c = run_sweep(spec, o);
  EXPECT_TRUE(c.complete);
  EXPECT_EQ(c.resumed, 5);
  EXPECT_EQ(c.ran, 7);
  EXPECT_EQ(rows_without_wall_time(full / "runs.csv", 2), rows_without_wall_time(part / "runs.csv", 2));
  EXPECT_EQ(slurp(full / "summary.csv"), slurp(part / "summary.csv"));
  // A journal of another sweep is refused.
  const SweepSpec other = parse_sweep_text(kBase, {"sweep.seeds=2"}, "tiny.yaml");
  EXPECT_NE(error_of([&] { run_sweep(other, o); }).find("belongs to another sweep"), std::string::npos);
}

TEST(Sweep, EachRunIsJournaledAsItFinishes) {
  // One worker, reference runs: stopping after the first journaled run leaves exactly
  // that run done (before, the worker journaled its whole chunk of 12 at its end, so
  // a kill lost them all). The base's velocity path would run optimised, as one batch.
  const SweepSpec spec = parse_sweep_text(kBase, {}, "tiny.yaml");
  const fs::path dir = scratch("journal_each");
  std::atomic<bool> stop{false};
  SweepOptions o;
  o.out_dir = dir.string();
  o.threads = 1;
  o.engine = EngineKind::kReference;
  o.stop = &stop;
  std::vector<long> journaled_at_progress;
  o.progress = [&](long done, long) {
    std::ifstream j(dir / "journal.txt");
    long lines = -1;  // the header
    for (std::string line; std::getline(j, line);) ++lines;
    journaled_at_progress.push_back(lines);
    if (done == 1) stop = true;
  };
  const SweepOutcome out = run_sweep(spec, o);
  EXPECT_EQ(out.done, 1);
  EXPECT_FALSE(out.complete);
  EXPECT_EQ(journaled_at_progress, std::vector<long>{1});
}

TEST(Sweep, ReplacesAnEarlierSweepAsAWholeAndRefusesOtherFolders) {
  const SweepSpec spec =
      parse_sweep_text(kBase, {"sweep.seeds=1", "sweep.grid={controller.k_c: [5]}"}, "tiny.yaml");
  const fs::path dir = scratch("replace");
  SweepOptions o;
  o.out_dir = dir.string();
  o.threads = 1;
  ASSERT_TRUE(run_sweep(spec, o).complete);
  fs::create_directories(dir / "figures");  // a stale figure of an earlier sweep
  std::ofstream(dir / "figures" / "sweep_old_key.png") << "stale";
  const SweepOutcome again = run_sweep(spec, o);  // a finished sweep: replaced whole
  EXPECT_TRUE(again.complete);
  EXPECT_EQ(again.saved_in, dir.string());
  EXPECT_FALSE(fs::exists(dir / "figures"));
  EXPECT_TRUE(fs::exists(dir / "summary.csv"));
  EXPECT_FALSE(fs::exists(fs::path(staging_path(dir.string(), ".partial-sweep"))));

  // A folder holding anything else is refused unless force.
  const fs::path other = scratch("other");
  fs::create_directories(other);
  std::ofstream(other / "notes.txt") << "mine";
  o.out_dir = other.string();
  try {
    run_sweep(spec, o);
    ADD_FAILURE() << "no error";
  } catch (const OutputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "'" + other.string() +
                  "' is not empty and is not an earlier sweep's output (it "
                  "holds 'notes.txt'); choose another --out, or pass --force to replace it and "
                  "everything in it");
  }
  EXPECT_TRUE(fs::exists(other / "notes.txt"));
  o.force = true;
  EXPECT_TRUE(run_sweep(spec, o).complete);
  EXPECT_FALSE(fs::exists(other / "notes.txt"));
  EXPECT_TRUE(fs::exists(other / "journal.txt"));
}

TEST(Sweep, ARunThatOverflowsIsJournaledAsDivergedAndTheSweepGoesOn) {
  // Point masses with one tiny mass: its acceleration overflows within a step. On
  // the reference engine that used to throw and abort the whole sweep.
  const std::string text = R"(
name: overflow_sweep
robots:
  - {name: a, model: {type: point_mass}, initial_pose: [0, 0]}
  - {name: b, model: {type: point_mass}, initial_pose: [1, 0.5]}
graph: {type: path}
simulation: {duration: 2}
sweep:
  grid:
    robots[0].model.mass: [1, 1e-300]
)";
  const SweepSpec spec = parse_sweep_text(text, {}, "overflow.yaml");
  for (const bool reference : {true, false}) {
    SCOPED_TRACE(reference ? "reference" : "optimised");
    const fs::path dir = scratch(reference ? "overflow_ref" : "overflow_fast");
    SweepOptions o;
    o.out_dir = dir.string();
    o.threads = 1;
    o.engine = reference ? EngineKind::kReference : EngineKind::kAuto;
    const SweepOutcome out = run_sweep(spec, o);
    EXPECT_TRUE(out.complete);
    const std::vector<RunRow> rows = read_sweep_rows(dir.string(), nullptr);
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[0].status, "ok");
    EXPECT_EQ(rows[1].status, "diverged");
  }
}

TEST(Sweep, ShardsMergeToTheUnshardedSweep) {
  const SweepSpec spec = parse_sweep_text(kBase, {"sweep.seeds=2"}, "tiny.yaml");
  const fs::path whole = scratch("whole"), s1 = scratch("s1"), s2 = scratch("s2"),
                 merged = scratch("merged");
  SweepOptions o;
  o.threads = 2;
  o.out_dir = whole.string();
  run_sweep(spec, o);
  o.out_dir = s1.string();
  o.shard = parse_shard("1/2");
  EXPECT_EQ(run_sweep(spec, o).total, 4);
  EXPECT_NE(error_of([&] { merge_sweeps({s1.string()}, merged.string()); }).find("4 of 8 runs"),
            std::string::npos);
  o.out_dir = s2.string();
  o.shard = parse_shard("2/2");
  run_sweep(spec, o);
  const SweepOutcome m = merge_sweeps({s1.string(), s2.string()}, merged.string());
  EXPECT_TRUE(m.complete);
  EXPECT_EQ(rows_without_wall_time(whole / "runs.csv", 2),
            rows_without_wall_time(merged / "runs.csv", 2));
  EXPECT_EQ(slurp(whole / "summary.csv"), slurp(merged / "summary.csv"));
  EXPECT_NE(error_of([&] {
              merge_sweeps({s1.string(), s1.string()}, merged.string());
            }).find("appears in more than one input"),
            std::string::npos);
}

TEST(Sweep, ARunRedoneAloneFromItsRowReproducesTheRow) {
  const SweepSpec spec = parse_sweep_text(kBase, {}, "tiny.yaml");
  const fs::path dir = scratch("rerun");
  SweepOptions o;
  o.out_dir = dir.string();
  run_sweep(spec, o);
  std::vector<std::string> keys;
  const std::vector<RunRow> rows = read_sweep_rows(dir.string(), &keys);
  ASSERT_EQ(rows.size(), 12u);
  const RunRow& row = rows[10];  // point 3 (noise 5, latency 0.1), replicate 1
  ASSERT_EQ(row.run_id, 10);
  // What `rendezvous run tiny.yaml --set <overrides>` does: the scenario alone.
  std::vector<std::string> overrides;
  std::stringstream ss(row.overrides);
  for (std::string o; std::getline(ss, o, ';');) overrides.push_back(o);
  const Scenario sc = parse_scenario_text(kBase, overrides, "tiny.yaml");
  RunSpec alone;
  alone.run_id = row.run_id;
  alone.point = row.point;
  alone.replicate = row.replicate;
  alone.seed = sc.seed;
  alone.values = row.values;
  alone.grid_keys = keys;
  RunRow again = run_one(spec, alone);
  again.wall_time = row.wall_time;
  EXPECT_EQ(csv_row(again), csv_row(row));
  EXPECT_EQ(sc.setup.realism.sensing.noise_std_deg, 5.0);
  EXPECT_EQ(sc.setup.realism.sensing.latency_s, 0.1);
}

TEST(Sweep, ScenariosInTheFastSubsetRunOnTheOptimisedEngineAndAgreeWithTheReference) {
  // Experiment 1's law without realism: the fast engine's subset.
  const char* const ideal = R"(
name: ideal_sweep
seed: 5
team:
  count: 5
  model: {type: unicycle, preset: turtlebot3_burger}
  initial:
    random: {min: [-2, -2], max: [2, 2], heading: [-3.14, 3.14], min_separation: 0.8}
graph: {type: ring}
controller: {k_c: 5, gamma: 0.5}
sensing: {delta: 0.6}
integrator: {type: rk4, step: 0.001}
simulation: {duration: 4}
sweep:
  seeds: 2
  grid:
    controller.k_c: [2, 5]
)";
  const SweepSpec spec = parse_sweep_text(ideal, {}, "ideal.yaml");
  const Scenario sc = parse_scenario_text(ideal, {}, "ideal.yaml");
  ASSERT_TRUE(fast::FastSimulator::supports(sc.setup).supported)
      << fast::FastSimulator::supports(sc.setup).reason;
  const std::vector<RunSpec> runs = expand_runs(spec);
  ASSERT_EQ(runs.size(), 4u);
  for (const RunSpec& run : runs) {
    const RunRow f = run_one(spec, run), r = run_one(spec, run, EngineKind::kReference);
    EXPECT_EQ(f.status, r.status);
    EXPECT_EQ(f.success, r.success);
    EXPECT_EQ(f.rendezvous_reached, r.rendezvous_reached);
    ASSERT_EQ(f.rendezvous_time.has_value(), r.rendezvous_time.has_value());
    if (r.rendezvous_time) EXPECT_NEAR(*f.rendezvous_time, *r.rendezvous_time, 1e-12);
    EXPECT_NEAR(f.final_spread, r.final_spread, 1e-9);
    EXPECT_NEAR(f.final_total_distance, r.final_total_distance, 1e-9);
    EXPECT_NEAR(f.peak_head_speed, r.peak_head_speed, 1e-9);
    EXPECT_NEAR(f.peak_linear_speed, r.peak_linear_speed, 1e-9);
    EXPECT_GT(r.peak_linear_speed, 0.0);
    EXPECT_NEAR(f.peak_angular_speed, r.peak_angular_speed, 1e-9);
    EXPECT_NEAR(f.max_theta_hat_norm, r.max_theta_hat_norm, 1e-9);
    EXPECT_EQ(f.end_time, r.end_time);
    // runs.csv's control_effort_N2s: the continuous law's on both engines.
    ASSERT_TRUE(f.control_effort && r.control_effort);
    EXPECT_NEAR(*f.control_effort, *r.control_effort, 1e-9 * *r.control_effort);
    // The collision and connectivity columns: the same report on both engines' states.
    EXPECT_EQ(f.sensing_disconnected, r.sensing_disconnected);
    EXPECT_EQ(f.collisions, r.collisions);
    ASSERT_EQ(f.first_collision_time.has_value(), r.first_collision_time.has_value());
    if (r.first_collision_time) EXPECT_NEAR(*f.first_collision_time, *r.first_collision_time, 1e-9);
    EXPECT_NEAR(f.contact_time, r.contact_time, 1e-9);
    ASSERT_EQ(f.min_clearance.has_value(), r.min_clearance.has_value());
    if (r.min_clearance) EXPECT_NEAR(*f.min_clearance, *r.min_clearance, 1e-9);
    EXPECT_EQ(f.safety_interventions, r.safety_interventions);
    EXPECT_EQ(f.safety_infeasible, r.safety_infeasible);
  }
  // The same runs as one batch (run_chunk -> fast::run_batch): bit for bit the rows of
  // the runs one by one, except the wall time.
  const std::vector<RunRow> batch = run_chunk(spec, runs);
  ASSERT_EQ(batch.size(), runs.size());
  for (std::size_t k = 0; k < runs.size(); ++k) {
    RunRow one = run_one(spec, runs[k]), b = batch[k];
    one.wall_time = b.wall_time = 0.0;
    EXPECT_EQ(csv_row(b), csv_row(one)) << "run " << k;
  }
  // summary.csv's median_control_effort_N2s of each grid point (k_c = 2, 5: two seeds each).
  const auto points = summarize({"controller.k_c"}, batch);
  ASSERT_EQ(points.size(), 2u);
  for (const auto& p : points) {
    ASSERT_TRUE(p.median_control_effort.has_value());
    EXPECT_GT(*p.median_control_effort, 0.0);
  }
  // Runs the batch cannot take together (here: different gains are fine, different
  // graphs are not) fall back to one by one, with the same rows.
  const SweepSpec mixed =
      parse_sweep_text(ideal, {"sweep.random_graph={extra_edge_probability: 0.3}"}, "ideal.yaml");
  const std::vector<RunSpec> mruns = expand_runs(mixed);
  const std::vector<RunRow> mb = run_chunk(mixed, mruns);
  ASSERT_EQ(mb.size(), mruns.size());
  for (std::size_t k = 0; k < mruns.size(); ++k) {
    RunRow one = run_one(mixed, mruns[k]), b = mb[k];
    one.wall_time = b.wall_time = 0.0;
    EXPECT_EQ(csv_row(b), csv_row(one)) << "run " << k;
  }
}

TEST(Sweep, SummaryCountsSuccessAndPercentiles) {
  EXPECT_EQ(*percentile({1, 2, 3, 4}, 50), 2.5);
  EXPECT_NEAR(*percentile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 90), 9.1, 1e-12);
  EXPECT_FALSE(percentile({}, 50));
  std::vector<RunRow> rows(4);
  for (int k = 0; k < 4; ++k) {
    rows[k].point = 0;
    rows[k].values = {"1"};
    rows[k].status = k == 3 ? "diverged" : "ok";
    rows[k].success = k < 2;
    rows[k].rendezvous_time = 10.0 + k;
    rows[k].sensing_disconnected = k == 2;
  }
  const auto s = summarize({"x"}, rows);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].successes, 2);
  EXPECT_EQ(s[0].success_rate, 0.5);
  EXPECT_EQ(*s[0].median_time, 10.5);
  EXPECT_EQ(s[0].diverged, 1);
  EXPECT_EQ(s[0].disconnected, 1);
}

TEST(Sweep, PlotsSuccessRateAndTimeAgainstEverySweptKey) {
  if (!fs::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3";
  const SweepSpec spec = parse_sweep_text(kBase, {"sweep.seeds=1"}, "tiny.yaml");
  const fs::path dir = scratch("plot");
  SweepOptions o;
  o.out_dir = dir.string();
  run_sweep(spec, o);
  const std::string cmd = "PYTHONPATH=" + std::string(RENDEZVOUS_SOURCE_DIR) +
                          "/python /usr/bin/python3 -m rendezvous_plot.sweep " + dir.string() + " -q";
  const int rc = std::system(cmd.c_str());
  if (WEXITSTATUS(rc) == 3) GTEST_SKIP() << "matplotlib missing for /usr/bin/python3";
  ASSERT_EQ(rc, 0);
  for (const char* f :
       {"sweep_realism.sensing.noise_std_deg.png", "sweep_realism.sensing.latency_s.png"}) {
    EXPECT_GT(fs::file_size(dir / "figures" / f), 10000u) << f;
  }
  // not a finished sweep: exit 2
  EXPECT_EQ(WEXITSTATUS(std::system(("PYTHONPATH=" + std::string(RENDEZVOUS_SOURCE_DIR) +
                                     "/python /usr/bin/python3 -m rendezvous_plot.sweep " +
                                     scratch("none").string() + " 2>/dev/null")
                                        .c_str())),
            2);
}

TEST(Sweep, ShippedRobustnessStudyParses) {
  const SweepSpec spec = load_sweep(std::string(RENDEZVOUS_SOURCE_DIR) + "/scenarios/robustness.yaml");
  EXPECT_GE(spec.seeds, 100);
  ASSERT_EQ(spec.grid.size(), 2u);
  EXPECT_EQ(spec.grid[0].values.front(), "0");
  EXPECT_EQ(spec.grid[0].values.back(), "10");
  EXPECT_EQ(spec.grid[1].values.back(), "0.2");
}

TEST(Sweep, ShippedLawComparisonRunsEveryLawOnTheSameSeeds) {
  // scenarios/compare_laws.yaml, shortened: one seed, 3 s.
  const SweepSpec spec = load_sweep(std::string(RENDEZVOUS_SOURCE_DIR) + "/scenarios/compare_laws.yaml",
                                    {"sweep.seeds=1", "simulation.duration=3"});
  EXPECT_GE(spec.seeds, 1);
  ASSERT_EQ(spec.grid.size(), 1u);
  EXPECT_EQ(spec.grid[0].key, "controller.law");
  const fs::path dir = scratch("compare_laws");
  SweepOptions o;
  o.out_dir = dir.string();
  ASSERT_TRUE(run_sweep(spec, o).complete);
  std::vector<std::string> keys;
  const std::vector<RunRow> rows = read_sweep_rows(dir.string(), &keys);
  ASSERT_EQ(rows.size(), 4u);
  const std::vector<std::string> laws = {"adaptive", "frozen", "known", "kinematic"};
  for (std::size_t k = 0; k < rows.size(); ++k) {
    SCOPED_TRACE(laws[k]);
    EXPECT_EQ(rows[k].values, std::vector<std::string>{laws[k]});
    EXPECT_EQ(rows[k].seed, rows[0].seed);  // common random numbers
    EXPECT_EQ(rows[k].status, "ok");
    EXPECT_GT(rows[k].peak_head_speed, 0.0);
    // Effort: a force law's is positive; the kinematic law has none.
    EXPECT_EQ(rows[k].control_effort.has_value(), laws[k] != "kinematic");
    if (rows[k].control_effort) EXPECT_GT(*rows[k].control_effort, 0.0);
  }
  // Different laws, different runs.
  EXPECT_NE(rows[0].final_total_distance, rows[1].final_total_distance);
  EXPECT_NE(rows[0].final_total_distance, rows[3].final_total_distance);
  std::ifstream in(dir / "summary.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_NE(header.find(",median_final_total_distance_m,median_peak_head_speed_mps,"
                        "median_control_effort_N2s"),
            std::string::npos)
      << header;
}

}  // namespace
}  // namespace rendezvous
