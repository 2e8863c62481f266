#include "rendezvous/io/run_output.hpp"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <future>
#include <memory>
#include <span>
#include <stdexcept>
#include <string_view>
#include <system_error>

#include "number_format.hpp"
#include "rendezvous/io/output_folder.hpp"

namespace rendezvous {
namespace {

namespace fs = std::filesystem;
using io_detail::append_double;
using io_detail::append_int;

/// Sizes of the padded column groups of robots.csv (docs/file-formats.md).
struct Widths {
  int D = 0, U = 0, P = 0, S = 0;
};

Widths widths(const SimulationSetup& setup) {
  Widths w;
  for (const RobotSetup& r : setup.robots) {
    w.D = std::max(w.D, r.model->num_dofs());
    w.U = std::max(w.U, r.model->num_inputs());
    w.P = std::max(w.P, r.model->num_params());
    w.S = std::max(w.S, r.model->num_states());
  }
  return w;
}

void append_group(std::vector<std::string>& columns, const char* prefix, int n) {
  for (int k = 0; k < n; ++k) columns.push_back(prefix + std::to_string(k));
}

void append_optional(std::string& out, const std::optional<double>& v) {
  out += ',';
  if (v) append_double(out, *v);
}

void append_header(std::string& out, const std::vector<std::string>& columns) {
  for (std::size_t k = 0; k < columns.size(); ++k) {
    if (k > 0) out += ',';
    out += columns[k];
  }
  out += '\n';
}

std::string os_reason(int err) { return std::strerror(err); }

/// A file written through a buffer; every failure is an OutputError naming the path.
/// Text is appended, or written in place: reserve() room, write through the pointer,
/// commit() the end (robots.csv's rows, with no per-cell growth of a string).
class OutputFile {
 public:
  explicit OutputFile(fs::path path) : path_(std::move(path)) {
    file_ = std::fopen(path_.c_str(), "wb");
    if (file_ == nullptr) fail(errno);
  }
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  ~OutputFile() {
    if (file_ != nullptr) std::fclose(file_);
  }

  void append(std::string_view text) {
    if (text.size() > kChunk) {  // written as it is, not copied into the buffer first
      flush();
      if (std::fwrite(text.data(), 1, text.size(), file_) != text.size()) fail(errno);
      return;
    }
    char* p = reserve(text.size());
    std::memcpy(p, text.data(), text.size());
    commit(p + text.size());
  }
  /// Room for `bytes` more bytes, written through the returned pointer and ended by
  /// commit(); what is already buffered is written to the file first when short of room.
  char* reserve(std::size_t bytes) {
    if (size_ + bytes > capacity_) {
      flush();
      if (bytes > capacity_) {
        capacity_ = std::max(bytes, kChunk);
        data_ = std::make_unique_for_overwrite<char[]>(capacity_);
      }
    }
    return data_.get() + size_;
  }
  /// Keeps what was written since reserve(), up to `end`.
  void commit(const char* end) { size_ = static_cast<std::size_t>(end - data_.get()); }
  void close() {
    flush();
    std::FILE* f = file_;
    file_ = nullptr;
    if (std::fclose(f) != 0) fail(errno);
  }

 private:
  static constexpr std::size_t kChunk = std::size_t{1} << 20;

  void flush() {
    if (size_ > 0 && std::fwrite(data_.get(), 1, size_, file_) != size_) fail(errno);
    size_ = 0;
  }
  [[noreturn]] void fail(int err) const {
    throw OutputError("cannot write '" + path_.string() + "': " + os_reason(err));
  }

  fs::path path_;
  std::FILE* file_ = nullptr;
  std::unique_ptr<char[]> data_;
  std::size_t size_ = 0, capacity_ = 0;
};

void write_text(const fs::path& path, const std::string& text) {
  OutputFile f(path);
  f.append(text);
  f.close();
}

void write_timeseries(const fs::path& path, const RunResult& result) {
  OutputFile f(path);
  std::string out;
  append_header(out, timeseries_columns());
  f.append(out);
  for (const TeamSample& s : result.samples) {
    out.clear();
    append_double(out, s.t);
    out += ',';
    append_double(out, s.total_distance);
    out += s.rendezvous ? ",1," : ",0,";
    append_int(out, s.active_edges);
    for (double v : {s.spread, s.V.total, s.V.distance, s.V.kinetic, s.V.estimation, s.V_dot}) {
      out += ',';
      append_double(out, v);
    }
    append_optional(out, s.min_clearance);
    out += '\n';
    f.append(out);
  }
  f.close();
}

/// One number cell of a robot's previous row: its value's bits and text, copied when
/// the value repeats bit for bit (a robot at rest, an estimate that stopped adapting).
struct CellMemo {
  std::uint64_t bits = 0;
  std::uint8_t size = 0;  ///< 0: nothing remembered yet
  char text[io_detail::kMaxDouble];
};

/// The cells of robots.csv rows, written into reserved room (OutputFile::reserve):
/// every number as io_detail::write_double writes it. The cells that repeat across rows
/// (t within a sample; name, model and theta of a robot) are formatted once and copied;
/// a number bit-equal to the same cell of the robot's previous row copies that text,
/// and so does a cell of u or x bit-equal to an earlier cell of its row that is
/// remembered (q, qd, heading, v, omega, tau): x holds q and qd of a point mass or an
/// arm and phi, v, omega of a unicycle; u is tau for a fully actuated robot.
class RobotRowWriter {
 public:
  explicit RobotRowWriter(char* p) : p_(p) {}
  char* end() const { return p_; }
  /// A new row, with the robot's memo of its previous row (one CellMemo per number cell
  /// after t, in column order); forgets the optional() cells of the previous row.
  void start_row(CellMemo* memo) {
    memo_ = memo;
    num_known_ = 0;
  }

  void text(std::string_view s) {
    std::memcpy(p_, s.data(), s.size());
    p_ += s.size();
  }
  void comma() { *p_++ = ','; }
  /// A number cell of the row (the next CellMemo).
  void number(double v) {
    CellMemo& m = *memo_++;
    const std::uint64_t bits = std::bit_cast<std::uint64_t>(v);
    if (m.size > 0 && m.bits == bits) {
      text(std::string_view(m.text, m.size));
      return;
    }
    char* start = p_;
    p_ = io_detail::write_double(p_, v);
    m.bits = bits;
    m.size = static_cast<std::uint8_t>(p_ - start);
    std::memcpy(m.text, start, m.size);
  }
  /// ",v0,v1,..." padded with empty cells to `width`.
  void cells(const Eigen::VectorXd& v, int width) {
    for (int k = 0; k < width; ++k) {
      comma();
      if (k < v.size()) number(v[k]);
      else ++memo_;
    }
  }
  /// cells() remembered for copying_cells().
  void remembered_cells(const Eigen::VectorXd& v, int width) {
    for (int k = 0; k < width; ++k) {
      comma();
      if (k < v.size()) remembered_number(v[k]);
      else ++memo_;
    }
  }
  /// "," then the value, empty if absent; remembered for copying_cells().
  void optional(const std::optional<double>& v) {
    comma();
    if (!v) {
      ++memo_;
      return;
    }
    remembered_number(*v);
  }
  /// cells() where a value bit-equal to a remembered cell of the row copies its text.
  void copying_cells(const Eigen::VectorXd& x, int width) {
    for (int k = 0; k < width; ++k) {
      comma();
      const Known* hit = nullptr;
      if (k < x.size()) {
        const std::uint64_t bits = std::bit_cast<std::uint64_t>(x[k]);
        for (int j = 0; j < num_known_ && !hit; ++j)
          if (known_[j].bits == bits) hit = &known_[j];
      }
      if (k >= x.size()) ++memo_;
      else if (hit) {
        text(std::string_view(hit->begin, static_cast<std::size_t>(hit->end - hit->begin)));
        ++memo_;
      } else {
        number(x[k]);
      }
    }
  }

 private:
  struct Known {
    std::uint64_t bits;
    const char* begin;
    const char* end;
  };
  /// number(), remembered while there is room (a cell not remembered is only not copied).
  void remembered_number(double v) {
    const char* start = p_;
    number(v);
    if (num_known_ < kKnown) known_[num_known_++] = {std::bit_cast<std::uint64_t>(v), start, p_};
  }

  static constexpr int kKnown = 24;  // q, qd, tau (up to 6 each), heading, v, omega
  char* p_;
  CellMemo* memo_ = nullptr;
  Known known_[kKnown] = {};
  int num_known_ = 0;
};

/// What every robots.csv row of a setup shares: the column widths, per robot the text
/// ",index,name,model" and the true theta's cells, and a bound on one row's bytes.
struct RobotsLayout {
  Widths w;
  std::vector<std::string> identity, theta;
  std::size_t row_bound = 0;

  /// The number cells after t: q, qd; speed, heading, v, omega; tau, u, theta_hat, x.
  std::size_t number_cells() const { return 3 * static_cast<std::size_t>(w.D) + 4 + w.U + w.P + w.S; }

  explicit RobotsLayout(const SimulationSetup& setup) : w(widths(setup)) {
    const std::size_t n = setup.robots.size();
    identity.resize(n);
    theta.resize(n);
    std::size_t fixed = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const RobotSetup& rs = setup.robots[i];
      identity[i] = ',';
      append_int(identity[i], static_cast<long long>(i));
      identity[i] += ',' + rs.name + ',' + rs.model->name();
      const Eigen::VectorXd& th = rs.model->theta();
      for (int k = 0; k < w.P; ++k) {
        theta[i] += ',';
        if (k < th.size()) append_double(theta[i], th[k]);
      }
      fixed = std::max(fixed, identity[i].size() + theta[i].size());
    }
    // t, then the number cells: every one at most kMaxDouble characters and its comma; "\n".
    row_bound = fixed + (1 + number_cells()) * (io_detail::kMaxDouble + 1) + 1;
  }
};

/// The robots.csv rows of `samples` into `f`.
void format_robot_rows(const RobotsLayout& layout, std::span<const TeamSample> samples, OutputFile& f) {
  const Widths& w = layout.w;
  std::vector<CellMemo> memo(layout.identity.size() * layout.number_cells());
  std::string t_text;
  for (const TeamSample& s : samples) {
    t_text.clear();
    append_double(t_text, s.t);
    const std::size_t rows = std::min(s.robots.size(), layout.identity.size());
    RobotRowWriter cells(f.reserve(rows * layout.row_bound));
    for (std::size_t i = 0; i < rows; ++i) {
      const RobotSample& r = s.robots[i];
      cells.start_row(memo.data() + i * layout.number_cells());
      cells.text(t_text);
      cells.text(layout.identity[i]);
      cells.remembered_cells(r.q, w.D);
      cells.remembered_cells(r.qd, w.D);
      cells.comma();
      cells.number(r.speed);
      cells.optional(r.heading);
      cells.optional(r.v);
      cells.optional(r.omega);
      cells.remembered_cells(r.tau, w.D);
      cells.copying_cells(r.u, w.U);
      cells.cells(r.theta_hat, w.P);
      cells.text(layout.theta[i]);
      cells.copying_cells(r.x, w.S);
      cells.text("\n");
    }
    f.commit(cells.end());
  }
}

void write_robots(const fs::path& path, const SimulationSetup& setup, const RunResult& result) {
  const RobotsLayout layout(setup);
  OutputFile f(path);
  {
    std::string header;
    append_header(header, robots_columns(setup));
    f.append(header);
  }
  format_robot_rows(layout, result.samples, f);
  f.close();
}

/// summary.json's text with "complete": true, from its text with false: the top-level
/// key is the only one at an indent of 2 (nested keys have 4 or more, and a string's
/// newline is written as the two characters \n), so this is the text dump(2) writes
/// after setting it to true, without dumping the summary (47 MB for 10^5 robots) again.
std::string completed(std::string text) {
  static constexpr std::string_view kFalse = "\n  \"complete\": false";
  const std::size_t at = text.find(kFalse);
  if (at == std::string::npos) throw std::logic_error("summary.json has no top-level \"complete\"");
  text.replace(at + kFalse.size() - 5, 5, "true");
  return text;
}

nlohmann::ordered_json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

}  // namespace

std::vector<std::string> timeseries_columns() {
  return {"t",          "total_distance_m", "rendezvous_flag", "active_edges", "spread_m",       "V",
          "V_distance", "V_kinetic",        "V_estimation",    "V_dot",        "min_clearance_m"};
}

std::vector<std::string> robots_columns(const SimulationSetup& setup) {
  const Widths w = widths(setup);
  std::vector<std::string> c = {"t", "robot", "name", "model"};
  append_group(c, "q_", w.D);
  append_group(c, "qd_", w.D);
  c.insert(c.end(), {"speed_mps", "heading_rad", "v_mps", "omega_radps"});
  append_group(c, "tau_", w.D);
  append_group(c, "u_", w.U);
  append_group(c, "theta_hat_", w.P);
  append_group(c, "theta_", w.P);
  append_group(c, "x_", w.S);
  return c;
}

nlohmann::ordered_json summary_to_json(const Scenario& scenario, const RunSummary& summary,
                                       bool timing) {
  using json = nlohmann::ordered_json;
  const SimulationSetup& setup = scenario.setup;
  json j;
  j["format_version"] = 1;
  j["scenario"] = scenario.name;
  j["status"] = to_string(summary.status);
  j["complete"] = true;
  j["message"] = summary.message;
  j["failed_robot"] = summary.failed_robot ? json(*summary.failed_robot) : json(nullptr);
  j["failed_time_s"] = optional_json(summary.failed_time);
  j["end_time_s"] = summary.end_time;
  j["rendezvous_reached"] = summary.rendezvous_reached;
  j["rendezvous_time_s"] = optional_json(summary.rendezvous_time);
  j["rendezvous_at_end"] = summary.rendezvous_at_end;
  json events = json::array();
  for (const EventOutcome& e : summary.events) {
    json ev;
    ev["type"] = "relocate";
    ev["time_s"] = e.time;
    ev["robot"] = e.robot;
    ev["lost"] = e.lost;
    ev["regained_time_s"] = optional_json(e.regained_time);
    events.push_back(std::move(ev));
  }
  j["events"] = std::move(events);
  j["final_total_distance_m"] = summary.final_total_distance;
  j["final_spread_m"] = summary.final_spread;
  j["peak_speed_mps"] = summary.peak_speed;
  j["max_theta_hat_norm"] = summary.max_theta_hat_norm;
  // Peaks of the states v and omega (docs/realism.md): null for a robot whose model
  // has no such state, as an empty CSV cell in robots.csv.
  const auto per_model_state = [&setup](const std::vector<double>& peaks, const char* state) {
    json out = json::array();
    for (std::size_t i = 0; i < setup.robots.size(); ++i) {
      const std::vector<std::string> names = setup.robots[i].model->state_names();
      const bool has = std::find(names.begin(), names.end(), state) != names.end();
      out.push_back(has && i < peaks.size() ? json(peaks[i]) : json(nullptr));
    }
    return out;
  };
  j["peak_linear_speed_mps"] = per_model_state(summary.peak_linear_speed, "v");
  j["peak_angular_speed_radps"] = per_model_state(summary.peak_angular_speed, "omega");
  json peak_input = json::array();
  for (const Eigen::VectorXd& u : summary.peak_input) {
    peak_input.push_back(std::vector<double>(u.data(), u.data() + u.size()));
  }
  j["peak_input"] = std::move(peak_input);
  j["control_effort_N2s"] = optional_json(summary.control_effort);
  json laws = json::array();
  for (const RobotSetup& r : setup.robots) laws.push_back(r.law ? r.law->name() : "adaptive");
  j["laws"] = std::move(laws);
  j["sensing_disconnected"] = summary.sensing_disconnected;
  j["first_disconnected_time_s"] = optional_json(summary.first_disconnected_time);
  j["disconnected_duration_s"] = summary.disconnected_duration;
  j["max_sensing_components"] = summary.max_sensing_components;
  j["sensor_samples"] = summary.sensor_samples;
  j["lyapunov_nonincreasing_without_switch"] = summary.lyapunov_nonincreasing;
  j["lyapunov_max_increase"] = summary.lyapunov_max_increase;
  // Bodies (docs/bodies.md): every pair of robots, checked at every integrator step.
  const auto robot_name = [&setup](int i) {
    return i >= 0 && i < static_cast<int>(setup.robots.size()) ? json(setup.robots[i].name) : json(i);
  };
  j["collision_mode"] = to_string(setup.bodies.collision);
  j["collisions"] = summary.collisions;
  j["first_collision_time_s"] = optional_json(summary.first_collision_time);
  json pairs = json::array();
  for (const CollisionPair& p : summary.collision_pairs) {
    json pj;
    pj["robots"] = json::array({robot_name(p.a), robot_name(p.b)});
    pj["collisions"] = p.onsets;
    pj["first_time_s"] = p.first_time;
    pj["contact_time_s"] = p.contact_time;
    pj["max_penetration_m"] = p.max_penetration;
    pairs.push_back(std::move(pj));
  }
  j["collision_pairs"] = std::move(pairs);
  j["contact_time_s"] = summary.contact_time;
  j["max_penetration_m"] = summary.max_penetration;
  j["min_clearance_m"] = optional_json(summary.min_clearance);
  j["min_clearance_time_s"] = optional_json(summary.min_clearance_time);
  j["min_clearance_robots"] = summary.min_clearance_pair
                                  ? json::array({robot_name(summary.min_clearance_pair->first),
                                                 robot_name(summary.min_clearance_pair->second)})
                                  : json(nullptr);
  json footprints = json::array();
  for (const RobotSetup& r : setup.robots) footprints.push_back(r.footprint());
  j["footprint_m"] = std::move(footprints);
  // The safety filter (docs/safety.md).
  j["safety_filter"] = to_string(setup.safety.filter);
  j["safety_commands"] = summary.safety_commands;
  j["safety_interventions"] = summary.safety_interventions;
  j["safety_intervention_fraction"] = summary.safety_commands > 0
                                          ? json(static_cast<double>(summary.safety_interventions) /
                                                 static_cast<double>(summary.safety_commands))
                                          : json(nullptr);
  j["safety_intervention_time_s"] = summary.safety_intervention_time;
  j["safety_infeasible"] = summary.safety_infeasible;
  j["safety_max_correction_mps"] = summary.safety_max_correction;
  j["safety_mean_correction_mps"] = summary.safety_mean_correction;
  j["lidar_scans"] = summary.lidar_scans;
  j["edge_switches"] = summary.edge_switches;
  j["steps"] = summary.steps;
  j["rejected_steps"] = summary.rejected_steps;
  j["wall_time_s"] = timing ? json(summary.wall_time_s) : json(nullptr);
  j["delta_m"] = setup.sensing.delta;
  json robots = json::array();
  for (const RobotSetup& r : setup.robots) {
    json rj;
    rj["name"] = r.name;
    rj["model"] = r.model->name();
    rj["param_names"] = r.model->param_names();
    const Eigen::VectorXd& theta = r.model->theta();
    rj["theta"] = std::vector<double>(theta.data(), theta.data() + theta.size());
    rj["state_names"] = r.model->state_names();
    robots.push_back(std::move(rj));
  }
  j["robots"] = std::move(robots);
  json edges = json::array();
  for (const Edge& e : setup.graph->edges()) edges.push_back(json::array({e.i, e.j, e.weight}));
  j["graph"] = {{"num_nodes", setup.graph->num_nodes()}, {"edges", std::move(edges)}};
  return j;
}

void write_run_files(const std::string& dir, const Scenario& scenario, const RunResult& result,
                     const WriteOptions& options) {
  const fs::path root(dir);
  // summary.json first as "incomplete", then the data, then the final summary.
  nlohmann::ordered_json summary = summary_to_json(scenario, result.summary, options.timing);
  summary["engine"] =
      result.engine.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(result.engine);
  summary["engine_note"] = result.engine_note;
  for (const auto& [key, value] : options.summary_overrides.items()) summary[key] = value;
  const bool threaded = options.threads > 1;
  // With threads: scenario.yaml's text is formed beside summary.json's (it reads the
  // scenario alone), and robots.csv is written beside timeseries.csv and scenario.yaml;
  // summary.json stays the first file and the last.
  std::future<std::string> yaml;
  if (options.scenario_file && threaded)
    yaml = std::async(std::launch::async, [&scenario] { return emit_resolved(scenario); });
  summary["complete"] = false;
  std::string text = summary.dump(2) + "\n";
  summary = nullptr;  // freed before the data files are formed
  write_text(root / "summary.json", text);
  std::future<void> robots;
  if (threaded) {
    robots = std::async(std::launch::async,
                        [&] { write_robots(root / "robots.csv", scenario.setup, result); });
  }
  write_timeseries(root / "timeseries.csv", result);
  if (!threaded) write_robots(root / "robots.csv", scenario.setup, result);
  if (options.scenario_file)
    write_text(root / "scenario.yaml", threaded ? yaml.get() : emit_resolved(scenario));
  if (threaded) robots.get();
  write_text(root / "summary.json", completed(std::move(text)));
}

void write_run_output(const std::string& dir, const Scenario& scenario, const RunResult& result,
                      const WriteOptions& options) {
  OutputFolder folder(dir, OutputKind::kRun, options.force);
  write_run_files(folder.staging(), scenario, result, options);
  folder.publish();
}

}  // namespace rendezvous
