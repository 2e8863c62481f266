#include "rendezvous/io/run_output.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <charconv>
#include <limits>
#include <optional>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/io/output_folder.hpp"
#include "rendezvous/sim/simulator.hpp"
#include "test_util.hpp"

namespace rendezvous {
namespace {

namespace fs = std::filesystem;

// Two unicycles and a planar point mass: padded columns and empty cells show up.
const std::string kScenario = R"(
name: small
robots:
  - {name: u0, model: {type: unicycle}, initial_pose: [0, 0, 0]}
  - {name: u1, model: {type: unicycle}, initial_pose: [2, 0, 1.5]}
  - {name: p2, model: {type: point_mass}, initial_pose: [1, 2]}
graph: {type: ring}
simulation: {duration: 1, output_rate_hz: 10}
)";

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

class RunOutputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("rendezvous_io_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    scenario_ = parse_scenario_text(kScenario);
    result_ = Simulator(scenario_.setup).run();
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
  Scenario scenario_;
  RunResult result_;
};

TEST_F(RunOutputTest, TimeseriesHasTheDocumentedColumnsAndOneRowPerSample) {
  write_run_output(dir_.string(), scenario_, result_);
  const std::vector<std::string> rows = lines(read(dir_ / "timeseries.csv"));
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows[0],
            "t,total_distance_m,rendezvous_flag,active_edges,spread_m,V,V_distance,V_kinetic,"
            "V_estimation,V_dot,min_clearance_m");
  ASSERT_FALSE(result_.samples.empty());
  EXPECT_EQ(rows.size(), result_.samples.size() + 1);
  EXPECT_EQ(rows[1].substr(0, 2), "0,");
  for (std::size_t k = 1; k < rows.size(); ++k) EXPECT_EQ(split(rows[k]).size(), 11u) << rows[k];
}

TEST_F(RunOutputTest, RobotsHasPaddedColumnsAndOneRowPerRobotPerSample) {
  write_run_output(dir_.string(), scenario_, result_);
  const std::vector<std::string> rows = lines(read(dir_ / "robots.csv"));
  // D = 2, U = 2, P = 2 (unicycle [m, I/l^2]), S = 5 (unicycle state).
  EXPECT_EQ(rows[0],
            "t,robot,name,model,q_0,q_1,qd_0,qd_1,speed_mps,heading_rad,v_mps,omega_radps,"
            "tau_0,tau_1,u_0,u_1,theta_hat_0,theta_hat_1,theta_0,theta_1,x_0,x_1,x_2,x_3,x_4");
  EXPECT_EQ(rows.size(), 3 * result_.samples.size() + 1);
  const std::vector<std::string> header = split(rows[0]);
  const std::vector<std::string> u0 = split(rows[1]);
  const std::vector<std::string> p2 = split(rows[3]);
  ASSERT_EQ(u0.size(), header.size());
  ASSERT_EQ(p2.size(), header.size());
  EXPECT_EQ(u0[1], "0");
  EXPECT_EQ(u0[2], "u0");
  EXPECT_EQ(u0[3], "unicycle");
  EXPECT_EQ(p2[2], "p2");
  EXPECT_EQ(p2[3], "point_mass");
  const auto col = [&header](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  EXPECT_FALSE(u0[col("heading_rad")].empty());
  EXPECT_TRUE(p2[col("heading_rad")].empty());  // not applicable to a point mass
  EXPECT_TRUE(p2[col("v_mps")].empty());
  EXPECT_TRUE(p2[col("theta_1")].empty());  // a point mass has one parameter
  EXPECT_TRUE(p2[col("x_4")].empty());      // and four states
  EXPECT_EQ(p2[col("theta_0")], "1");
  EXPECT_EQ(p2[col("x_0")], "1");
  EXPECT_EQ(u0[col("theta_1")], "0.245");  // I / l^2 of the Burger
}

/// The keys of a JSON value in document order, depth first (an array: its first element).
void collect_keys(const nlohmann::ordered_json& j, std::vector<std::string>& out) {
  if (j.is_object()) {
    for (const auto& [key, value] : j.items()) {
      out.push_back(key);
      collect_keys(value, out);
    }
  } else if (j.is_array() && !j.empty()) {
    collect_keys(j.front(), out);
  }
}

std::string doc_text(const std::string& name) {
  return read(fs::path(RENDEZVOUS_SOURCE_DIR) / "docs" / name);
}

/// The keys of the summary.json block of docs/file-formats.md, in order.
std::vector<std::string> file_formats_summary_keys() {
  const std::string doc = doc_text("file-formats.md");
  const std::size_t section = doc.find("## `DIR/summary.json`");
  const std::size_t open = doc.find("```json", section);
  const std::size_t close = doc.find("```", open + 7);
  EXPECT_NE(section, std::string::npos);
  EXPECT_NE(open, std::string::npos);
  const std::string block = doc.substr(open, close - open);
  std::vector<std::string> keys;
  static const std::regex key(R"re("(\w+)"\s*:)re");
  for (auto it = std::sregex_iterator(block.begin(), block.end(), key); it != std::sregex_iterator();
       ++it) {
    keys.push_back((*it)[1]);
  }
  return keys;
}

/// A run with an event and a sensing range that splits the sensed graph.
RunResult run_with_event_and_range(Scenario& sc) {
  sc = parse_scenario_text(kScenario, {"events=[{time: 0.5, relocate: {robot: p2, pose: [1, 2]}}]",
                                       "realism.sensing.range=2.0"});
  return Simulator(sc.setup).run();
}

TEST_F(RunOutputTest, SummaryHasTheKeysDocsFileFormatsNamesInItsOrder) {
  Scenario sc;
  const RunResult r = run_with_event_and_range(sc);
  write_run_output(dir_.string(), sc, r);
  const auto written = nlohmann::ordered_json::parse(read(dir_ / "summary.json"));
  std::vector<std::string> keys;
  collect_keys(written, keys);
  EXPECT_EQ(keys, file_formats_summary_keys());
}

TEST_F(RunOutputTest, SummaryWritesTheFieldsDocsRealismNames) {
  Scenario sc;
  const RunResult r = run_with_event_and_range(sc);
  write_run_output(dir_.string(), sc, r);
  const auto j = nlohmann::ordered_json::parse(read(dir_ / "summary.json"));
  // The fields of the table headed "`summary.json` field" in docs/realism.md.
  const std::string doc = doc_text("realism.md");
  const std::size_t table = doc.find("| `summary.json` field |");
  ASSERT_NE(table, std::string::npos);
  std::vector<std::string> fields;
  std::istringstream rows(doc.substr(table));
  std::string row;
  std::getline(rows, row);  // header
  std::getline(rows, row);  // separator
  static const std::regex first_cell(R"(^\| `(\w+)` \|)");
  while (std::getline(rows, row) && row.starts_with("|")) {
    std::smatch m;
    ASSERT_TRUE(std::regex_search(row, m, first_cell)) << row;
    fields.push_back(m[1]);
  }
  EXPECT_GE(fields.size(), 5u);
  for (const std::string& f : fields) EXPECT_TRUE(j.contains(f)) << f << " is not in summary.json";
  for (const char* f : {"sensing_disconnected", "peak_linear_speed_mps", "peak_angular_speed_radps"}) {
    EXPECT_NE(std::find(fields.begin(), fields.end(), f), fields.end()) << f;
  }
  // The values are the run's: the 2 m range leaves p2 (2.2 m from both unicycles)
  // unseen, the unicycles (1.9 m apart) move and have peaks of v and omega, the
  // point mass has no v or omega.
  EXPECT_EQ(j["sensing_disconnected"], r.summary.sensing_disconnected);
  EXPECT_TRUE(j["sensing_disconnected"].get<bool>());
  EXPECT_TRUE(j["first_disconnected_time_s"].is_number());
  EXPECT_EQ(j["max_sensing_components"], r.summary.max_sensing_components);
  EXPECT_GT(j["sensor_samples"].get<long>(), 0);
  EXPECT_EQ(j["peak_linear_speed_mps"][0], r.summary.peak_linear_speed[0]);
  EXPECT_GT(j["peak_linear_speed_mps"][0].get<double>(), 0.0);
  EXPECT_EQ(j["peak_angular_speed_radps"][1], r.summary.peak_angular_speed[1]);
  EXPECT_TRUE(j["peak_linear_speed_mps"][2].is_null());
  EXPECT_TRUE(j["peak_angular_speed_radps"][2].is_null());
  EXPECT_EQ(j["peak_input"].size(), 3u);
}

TEST_F(RunOutputTest, SummaryDescribesTheRun) {
  write_run_output(dir_.string(), scenario_, result_);
  const auto j = nlohmann::ordered_json::parse(read(dir_ / "summary.json"));
  EXPECT_EQ(j["format_version"], 1);
  EXPECT_EQ(j["scenario"], "small");
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["complete"], true);
  EXPECT_TRUE(j["wall_time_s"].is_number());
  EXPECT_EQ(j["peak_speed_mps"].size(), 3u);
  EXPECT_EQ(j["robots"][2]["model"], "point_mass");
  EXPECT_EQ(j["robots"][0]["param_names"], nlohmann::ordered_json::array({"m", "I/l^2"}));
  EXPECT_EQ(j["graph"]["num_nodes"], 3);
  EXPECT_EQ(j["graph"]["edges"].size(), 3u);
  EXPECT_EQ(j["graph"]["edges"][0].size(), 3u);
  EXPECT_EQ(read(dir_ / "scenario.yaml"), emit_resolved(scenario_));
}

TEST_F(RunOutputTest, IdenticalRunsGiveByteIdenticalFilesWithTimingOff) {
  const fs::path other = dir_.string() + "_again";
  write_run_output(dir_.string(), scenario_, result_, {.timing = false});
  const RunResult again = Simulator(parse_scenario_text(kScenario).setup).run();
  write_run_output(other.string(), scenario_, again, {.timing = false});
  for (const char* f : {"timeseries.csv", "robots.csv", "summary.json", "scenario.yaml"}) {
    EXPECT_EQ(read(dir_ / f), read(other / f)) << f;
  }
  EXPECT_TRUE(nlohmann::json::parse(read(dir_ / "summary.json"))["wall_time_s"].is_null());
  fs::remove_all(other);
}

/// The oracle of the CSV cells: every number as std::to_chars writes its shortest
/// round-trip text, every cell appended one by one.
std::string oracle_number(double v) {
  char buffer[64];
  return std::string(buffer, std::to_chars(buffer, buffer + sizeof buffer, v).ptr);
}
std::string oracle_optional(const std::optional<double>& v) {
  return "," + (v ? oracle_number(*v) : "");
}
std::string oracle_cells(const Eigen::VectorXd& v, Eigen::Index width) {
  std::string out;
  for (Eigen::Index k = 0; k < width; ++k) out += "," + (k < v.size() ? oracle_number(v[k]) : "");
  return out;
}

/// robots.csv as docs/file-formats.md lays it out, cell by cell (widths 2, 2, 2, 5).
std::string oracle_robots(const Scenario& sc, const RunResult& r) {
  std::string out =
      "t,robot,name,model,q_0,q_1,qd_0,qd_1,speed_mps,heading_rad,v_mps,omega_radps,"
      "tau_0,tau_1,u_0,u_1,theta_hat_0,theta_hat_1,theta_0,theta_1,x_0,x_1,x_2,x_3,x_4\n";
  for (const TeamSample& s : r.samples) {
    for (std::size_t i = 0; i < s.robots.size(); ++i) {
      const RobotSample& rs = s.robots[i];
      const RobotSetup& setup = sc.setup.robots[i];
      out += oracle_number(s.t) + "," + std::to_string(i) + "," + setup.name + "," + setup.model->name();
      out += oracle_cells(rs.q, 2) + oracle_cells(rs.qd, 2) + "," + oracle_number(rs.speed);
      out += oracle_optional(rs.heading) + oracle_optional(rs.v) + oracle_optional(rs.omega);
      out += oracle_cells(rs.tau, 2) + oracle_cells(rs.u, 2) + oracle_cells(rs.theta_hat, 2);
      out += oracle_cells(setup.model->theta(), 2) + oracle_cells(rs.x, 5) + "\n";
    }
  }
  return out;
}

std::string oracle_timeseries(const RunResult& r) {
  std::string out =
      "t,total_distance_m,rendezvous_flag,active_edges,spread_m,V,V_distance,V_kinetic,"
      "V_estimation,V_dot,min_clearance_m\n";
  for (const TeamSample& s : r.samples) {
    out += oracle_number(s.t) + "," + oracle_number(s.total_distance) + (s.rendezvous ? ",1," : ",0,");
    out += std::to_string(s.active_edges);
    for (double v : {s.spread, s.V.total, s.V.distance, s.V.kinetic, s.V.estimation, s.V_dot})
      out += "," + oracle_number(v);
    out += oracle_optional(s.min_clearance) + "\n";
  }
  return out;
}

// WriteOptions::threads > 1 forms scenario.yaml's text and writes robots.csv on a second
// thread: the same bytes in every file, and summary.json still ends complete.
TEST_F(RunOutputTest, ThreadedWriteGivesTheSameFiles) {
  const fs::path other = dir_.string() + "_threads";
  write_run_output(dir_.string(), scenario_, result_, {.timing = false});
  write_run_output(other.string(), scenario_, result_, {.timing = false, .threads = 2});
  for (const char* f : {"timeseries.csv", "robots.csv", "summary.json", "scenario.yaml"}) {
    EXPECT_EQ(read(dir_ / f), read(other / f)) << f;
    EXPECT_FALSE(read(other / f).empty()) << f;
  }
  EXPECT_TRUE(nlohmann::json::parse(read(other / "summary.json"))["complete"].get<bool>());
  fs::remove_all(other);
}

TEST_F(RunOutputTest, CsvCellsAreTheShortestRoundTripTextOfEverySampleValue) {
  // Over a megabyte of robots.csv (the output buffer is written out part-way), and
  // values that test the writer's shortcuts: a state bit-equal to q, qd, heading, v or
  // omega, an input bit-equal to tau, or a cell bit-equal to the robot's previous row,
  // copies that text, so -0
  // next to 0, NaN, infinities, subnormals and the longest texts must each stay their own.
  const Scenario sc =
      parse_scenario_text(kScenario, {"simulation.duration=20", "simulation.output_rate_hz=100"});
  RunResult r = Simulator(sc.setup).run();
  ASSERT_GT(r.samples.size(), 2000u);
  const double odd[] = {-0.0,
                        0.0,
                        std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity(),
                        -std::numeric_limits<double>::infinity(),
                        std::numeric_limits<double>::denorm_min(),
                        -2.2250738585072014e-308,
                        -1.7976931348623157e308,
                        1e22,
                        1e21,
                        123456789012345680.0,
                        1e-7,
                        0.1};
  std::size_t k = 0;
  for (TeamSample& s : r.samples) {
    RobotSample& u0 = s.robots[0];
    u0.x[2] = odd[k % std::size(odd)];
    u0.heading = odd[(k + 1) % std::size(odd)];  // equal to x[2] for no odd value
    u0.x[3] = *u0.v;                             // bit-equal: the text is copied
    u0.x[4] = -*u0.omega;
    s.robots[1].q[0] = odd[(k + 3) % std::size(odd)];
    // A cell equal to the robot's previous row copies its text: -0 after 0 must not.
    s.robots[1].qd[0] = k % 2 == 0 ? 0.0 : -0.0;
    s.robots[1].theta_hat[0] = k < 500 ? 0.1 : 0.30000000000000004;
    // A cell of u or x bit-equal to an earlier cell of its row (q, qd, tau) copies its
    // text (the point mass p2's x is [q; qd] and its u is tau): neighbours in `odd`
    // (-0 and 0, NaN and infinities) must each stay their own.
    RobotSample& p2 = s.robots[2];
    p2.q[1] = odd[(k + 6) % std::size(odd)];
    p2.x[1] = odd[(k + 7) % std::size(odd)];
    p2.tau[1] = odd[(k + 8) % std::size(odd)];
    s.robots[1].tau[0] = odd[(k + 9) % std::size(odd)];
    s.robots[1].u[0] = odd[(k + 10) % std::size(odd)];
    s.spread = odd[(k + 5) % std::size(odd)];
    ++k;
  }
  write_run_output(dir_.string(), sc, r, {.timing = false});
  ASSERT_GT(fs::file_size(dir_ / "robots.csv"), 1u << 20);
  EXPECT_EQ(read(dir_ / "robots.csv"), oracle_robots(sc, r));
  EXPECT_EQ(read(dir_ / "timeseries.csv"), oracle_timeseries(r));
}

TEST_F(RunOutputTest, UnwritableDirectoryThrowsOneLineNamingPathAndReason) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / "plain_file") << "x";
  const std::string bad = (dir_ / "plain_file" / "out").string();
  EXPECT_TRUE(testing::throws_with<OutputError>([&] { write_run_output(bad, scenario_, result_); },
                                                "cannot create output directory '" + bad +
                                                    "': Not a directory"));
}

TEST_F(RunOutputTest, AFailedWriteLeavesThePreviousRunIntact) {
  write_run_output(dir_.string(), scenario_, result_, {.timing = false});
  std::map<std::string, std::string> before;
  for (const char* f : {"timeseries.csv", "robots.csv", "summary.json", "scenario.yaml"}) {
    before[f] = read(dir_ / f);
  }
  // A longer run whose robots.csv exceeds a file-size limit: writing fails part-way
  // (EFBIG works even for root, unlike permissions).
  const Scenario longer = parse_scenario_text(kScenario, {"simulation.duration=5"});
  const RunResult big = Simulator(longer.setup).run();
  rlimit old{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit limited = old;
  limited.rlim_cur = 16 * 1024;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &limited), 0);
  bool threw = false;
  std::string message;
  try {
    write_run_output(dir_.string(), longer, big, {.timing = false});
  } catch (const OutputError& e) {
    threw = true;
    message = e.what();
  }
  setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, old_handler);
  ASSERT_TRUE(threw);
  const std::string staging = staging_path(dir_.string(), ".partial-" + std::to_string(::getpid()));
  EXPECT_NE(message.find(staging + "/robots.csv"), std::string::npos) << message;
  EXPECT_NE(message.find("File too large"), std::string::npos) << message;
  for (const auto& [f, text] : before) EXPECT_EQ(read(dir_ / f), text) << f;
  // The staging folder of the failed write is gone: nothing half-written is left.
  EXPECT_FALSE(fs::exists(staging));
  // The next successful write replaces everything.
  write_run_output(dir_.string(), longer, big, {.timing = false});
  EXPECT_EQ(nlohmann::json::parse(read(dir_ / "summary.json"))["end_time_s"], 5.0);
  EXPECT_FALSE(fs::exists(staging));
}

// summary.json's final text is its first ("complete": false) with the top-level key set
// to true (run_output.cpp's completed()): the same text as dumping the JSON again.
TEST_F(RunOutputTest, SummaryIsTheDumpOfItsJsonWithCompleteTrue) {
  Scenario sc;
  const RunResult r = run_with_event_and_range(sc);
  WriteOptions options;
  // A nested "complete": false ahead of the top-level key (an override keeps its place).
  options.summary_overrides["status"] = {{"complete", false}, {"note", "a \"complete\": false\n"}};
  write_run_output(dir_.string(), sc, r, options);
  const std::string text = read(dir_ / "summary.json");
  const auto j = nlohmann::ordered_json::parse(text);
  EXPECT_EQ(j["complete"], true);
  EXPECT_EQ(j["status"]["complete"], false);
  EXPECT_EQ(text, j.dump(2) + "\n");
}

}  // namespace
}  // namespace rendezvous
