#include "rendezvous_deploy/fleet_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "rendezvous/error.hpp"
#include "rendezvous/io/run_output.hpp"
#include "rendezvous_deploy/agent_core.hpp"

namespace rendezvous::deploy {
namespace {

/// A numeric CSV log of the fleet (header line, then rows of numbers).
struct Table {
  std::map<std::string, std::size_t> column;
  std::vector<std::vector<double>> rows;
  double at(std::size_t row, const std::string& name) const { return rows[row][column.at(name)]; }
};

Table read_table(const std::string& path) {
  std::ifstream in(path);
  require(in.good(), "fleet run: cannot read ", path);
  Table t;
  std::string line;
  std::size_t width = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;  // logs of earlier versions had '#' lines
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (t.column.empty()) {
      for (std::size_t k = 0; k < cells.size(); ++k) t.column[cells[k]] = k;
      width = cells.size();
      continue;
    }
    if (cells.size() != width) continue;  // a row cut by a kill: not a sample
    std::vector<double> row(width);
    for (std::size_t k = 0; k < width; ++k) row[k] = std::strtod(cells[k].c_str(), nullptr);
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace

RunResult read_fleet_run(const FleetConfig& config, double wall_start,
                         const std::vector<SentRelocation>& events) {
  const Table service = read_table(config.log_dir + "/bearing_service.csv");
  require(!service.rows.empty(), "fleet run: ", config.log_dir, "/bearing_service.csv has no rows");
  const std::string sim_path = config.log_dir + "/simulator.csv";
  const bool have_sim = config.simulator.enabled && std::filesystem::exists(sim_path);
  const Table sim = have_sim ? read_table(sim_path) : Table{};
  const auto model = agent_structure(config.agent);
  const int n = config.num_robots();
  const double nan = std::numeric_limits<double>::quiet_NaN();

  RunResult result;
  RunSummary& s = result.summary;
  s.peak_speed.assign(n, 0.0);
  std::size_t sim_row = 0;
  for (std::size_t k = 0; k < service.rows.size(); ++k) {
    const double wall = service.at(k, "wall_time");
    TeamSample ts;
    ts.t = wall - wall_start;
    ts.total_distance = service.at(k, "total_distance");
    ts.rendezvous = service.at(k, "rendezvous") == 1.0;
    ts.active_edges = static_cast<int>(service.at(k, "active_edges"));
    ts.V = {nan, nan, nan, nan};
    ts.V_dot = nan;
    while (have_sim && sim_row + 1 < sim.rows.size() && sim.at(sim_row + 1, "wall_time") <= wall)
      ++sim_row;
    const bool sim_here = have_sim && !sim.rows.empty() && sim.at(sim_row, "wall_time") <= wall;
    for (int i = 0; i < n; ++i) {
      const std::string& r = config.robots[i];
      RobotSample rs;
      rs.q = Eigen::Vector2d(service.at(k, r + "_x"), service.at(k, r + "_y"));
      if (sim_here) {
        rs.x.resize(5);
        int c = 0;
        for (const char* f : {"x", "y", "phi", "v", "omega"}) rs.x[c++] = sim.at(sim_row, r + "_" + f);
        rs.qd = model->qd(rs.x);
        rs.heading = rs.x[2];
        rs.v = rs.x[3];
        rs.omega = rs.x[4];
      } else if (k > 0) {
        const double dt = wall - service.at(k - 1, "wall_time");
        const Eigen::Vector2d prev(service.at(k - 1, r + "_x"), service.at(k - 1, r + "_y"));
        rs.qd = dt > 0.0 ? Eigen::VectorXd((rs.q - prev) / dt) : Eigen::VectorXd::Zero(2);
      } else {
        rs.qd = Eigen::VectorXd::Zero(2);
      }
      rs.speed = rs.qd.norm();
      s.peak_speed[i] = std::max(s.peak_speed[i], rs.speed);
      ts.robots.push_back(std::move(rs));
    }
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j)
        ts.spread = std::max(ts.spread, (ts.robots[i].q - ts.robots[j].q).norm());
    }
    result.samples.push_back(std::move(ts));
  }

  const auto& samples = result.samples;
  for (const TeamSample& ts : samples) {
    if (ts.rendezvous && !s.rendezvous_reached) {
      s.rendezvous_reached = true;
      s.rendezvous_time = ts.t;
    }
  }
  s.status = RunStatus::kOk;
  s.end_time = samples.back().t;
  s.rendezvous_at_end = samples.back().rendezvous;
  s.final_total_distance = samples.back().total_distance;
  s.final_spread = samples.back().spread;
  for (const SentRelocation& e : events) {
    EventOutcome o;
    o.time = e.time;
    o.robot = config.index_of(e.robot);
    // Lost: Delta = 1 at the last sample before sending began and 0 at some sample from
    // then to a second after the acknowledgement (the fleet sees the jump one mocap
    // frame and one status after the simulator applies it, somewhere in between).
    const double started = e.started >= 0.0 ? e.started : e.time;
    auto before = std::find_if(samples.rbegin(), samples.rend(),
                               [&](const TeamSample& t) { return t.t < started; });
    const bool was = before != samples.rend() && before->rendezvous;
    auto lost_at = std::find_if(samples.begin(), samples.end(), [&](const TeamSample& t) {
      return t.t >= started && t.t <= e.time + 1.0 && !t.rendezvous;
    });
    o.lost = was && lost_at != samples.end();
    auto from = o.lost ? lost_at
                       : std::find_if(samples.begin(), samples.end(),
                                      [&](const TeamSample& t) { return t.t >= e.time; });
    auto regained = std::find_if(from, samples.end(), [](const TeamSample& t) { return t.rendezvous; });
    if (regained != samples.end()) o.regained_time = regained->t;
    s.events.push_back(o);
  }
  return result;
}

void write_fleet_run(const FleetConfig& config, const RunResult& run) {
  Scenario scenario;
  scenario.name = config.name;
  for (const auto& r : config.robots) {
    RobotSetup rs;
    rs.name = r;
    rs.model = agent_structure(config.agent);
    scenario.setup.robots.push_back(std::move(rs));
  }
  scenario.setup.graph = std::make_shared<const SensingGraph>(config.graph());
  scenario.setup.sensing.delta = config.sensing.delta;
  WriteOptions options;
  options.timing = false;
  options.scenario_file = false;
  // Not measured by the fleet: no integrator steps, no theta_hat or Lyapunov samples.
  options.summary_overrides = {{"source", "rendezvous-fleet"},
                               {"max_theta_hat_norm", nullptr},
                               {"lyapunov_nonincreasing_without_switch", nullptr},
                               {"lyapunov_max_increase", nullptr},
                               {"edge_switches", nullptr},
                               {"steps", nullptr},
                               {"rejected_steps", nullptr}};
  // Into the fleet's own log folder, beside the processes' logs (not a folder that
  // write_run_output would replace as a whole).
  write_run_files(config.log_dir, scenario, run, options);
}

std::string describe_fleet_outcome(const RunSummary& s) {
  char buf[256];
  if (s.rendezvous_reached) {
    std::snprintf(buf, sizeof buf,
                  "rendezvous reached at t = %.2f s; %s at the end (t = %.2f s, total distance %.3f m)",
                  *s.rendezvous_time, s.rendezvous_at_end ? "held" : "NOT held", s.end_time,
                  s.final_total_distance);
  } else {
    std::snprintf(buf, sizeof buf, "rendezvous NOT reached in %.2f s (final total distance %.3f m)",
                  s.end_time, s.final_total_distance);
  }
  return buf;
}

}  // namespace rendezvous::deploy
