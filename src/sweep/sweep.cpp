#include "rendezvous/sweep/sweep.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <span>
#include <sstream>
#include <thread>

#include <yaml-cpp/yaml.h>

#include "rendezvous/fast/fast_simulator.hpp"
#include "rendezvous/io/output_folder.hpp"
#include "rendezvous/io/printable.hpp"
#include "rendezvous/io/run_output.hpp"
#include "rendezvous/io/scenario.hpp"
#include "rendezvous/sensing/bearing_noise.hpp"
#include "rendezvous/sim/simulator.hpp"
#include "sweep_text.hpp"

namespace rendezvous {

using namespace sweep_text;

namespace {

namespace fs = std::filesystem;

std::uint64_t fnv1a(std::uint64_t h, const std::string& s) {
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ULL;
  return (h ^ 0xff) * 0x100000001b3ULL;  // separator
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path + ": cannot read the sweep scenario");
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string journal_header(const SweepSpec& spec, const Shard& shard) {
  std::ostringstream os;
  os << kJournalMagic << " fingerprint " << spec.fingerprint_hex() << " shard " << shard.index << "/"
     << shard.count << " runs " << spec.num_runs();
  return os.str();
}

}  // namespace

// ---------------------------------------------------------------------------
// Spec
// ---------------------------------------------------------------------------

int SweepSpec::num_points() const {
  int n = 1;
  for (const SweepAxis& a : grid) n *= static_cast<int>(a.values.size());
  return n;
}

std::vector<std::string> SweepSpec::point_values(int point) const {
  std::vector<std::string> v(grid.size());
  for (int a = static_cast<int>(grid.size()) - 1; a >= 0; --a) {
    const int m = static_cast<int>(grid[a].values.size());
    v[a] = grid[a].values[point % m];
    point /= m;
  }
  return v;
}

std::uint64_t SweepSpec::fingerprint() const {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  h = fnv1a(h, base_text);
  for (const std::string& o : overrides) h = fnv1a(h, o);
  for (const SweepAxis& a : grid) {
    h = fnv1a(h, a.key);
    for (const std::string& v : a.values) h = fnv1a(h, v);
  }
  h = fnv1a(h, std::to_string(seeds));
  h = fnv1a(h, random_graph_extra_edge_probability ? fmt(*random_graph_extra_edge_probability) : "-");
  return h;
}

std::string SweepSpec::fingerprint_hex() const {
  std::ostringstream os;
  os << std::hex << fingerprint();
  return os.str();
}

SweepSpec parse_sweep_text(const std::string& text, const std::vector<std::string>& overrides,
                           const std::string& origin) {
  SweepSpec spec;
  spec.origin = origin;
  spec.base_text = text;
  spec.overrides = overrides;
  YAML::Node root;
  try {
    root = apply_overrides(load_scenario_yaml(text, origin), overrides);
  } catch (const YAML::Exception& e) {
    fail(origin + ": malformed YAML: " + e.msg);
  }
  const YAML::Node sweep = root["sweep"];
  if (!sweep.IsDefined() || sweep.IsNull())
    fail(origin + ": no sweep block (expected sweep: {seeds: N, grid: {key: [values]}})");
  if (!sweep.IsMap()) fail("sweep: expected a map");
  for (auto it = sweep.begin(); it != sweep.end(); ++it) {
    const std::string k = it->first.as<std::string>();
    if (k != "seeds" && k != "grid" && k != "random_graph")
      fail("sweep." + k + ": unknown key (expected one of: seeds, grid, random_graph)");
  }
  if (sweep["seeds"]) {
    const std::string s = sweep["seeds"].as<std::string>();
    long n = 0;
    const auto r = std::from_chars(s.data(), s.data() + s.size(), n);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size() || n < 1 || n > 100000000)
      fail("sweep.seeds: expected a whole number >= 1, got '" + s + "'");
    spec.seeds = static_cast<int>(n);
  }
  if (sweep["grid"]) {
    const YAML::Node g = sweep["grid"];
    if (!g.IsMap() || g.size() == 0)
      fail(
          "sweep.grid: empty (give at least one key with a list of values, e.g. "
          "realism.sensing.noise_std_deg: [0, 5, 10], or leave grid out to sweep seeds only)");
    for (auto it = g.begin(); it != g.end(); ++it) {
      SweepAxis axis;
      axis.key = it->first.as<std::string>();
      const YAML::Node vals = it->second;
      if (!vals.IsSequence() || vals.size() == 0)
        fail("sweep.grid." + axis.key + ": expected a non-empty list of values");
      for (const YAML::Node& v : vals) {
        if (!v.IsScalar()) fail("sweep.grid." + axis.key + ": values must be numbers or words");
        axis.values.push_back(v.Scalar());
      }
      spec.grid.push_back(std::move(axis));
    }
  }
  if (sweep["random_graph"]) {
    const YAML::Node r = sweep["random_graph"];
    if (!r.IsMap() || !r["extra_edge_probability"] || r.size() != 1)
      fail("sweep.random_graph: expected {extra_edge_probability: p}");
    const double p = to_double(r["extra_edge_probability"].Scalar(), "probability");
    if (!(p >= 0.0 && p <= 1.0))
      fail("sweep.random_graph.extra_edge_probability: must be in [0, 1], got " + fmt(p));
    spec.random_graph_extra_edge_probability = p;
  }
  // The base scenario and every grid point must parse (errors name the point).
  const Scenario base = parse_scenario(root, {}, origin);
  spec.base_seed = base.seed;
  for (int p = 0; p < spec.num_points(); ++p) {
    RunSpec probe = expand_runs(spec).at(static_cast<std::size_t>(p) * spec.seeds);
    try {
      parse_scenario(YAML::Load(text), probe.run_overrides(), origin);
    } catch (const InvalidArgument& e) {
      std::string where;
      for (std::size_t a = 0; a < spec.grid.size(); ++a)
        where += (a ? ", " : "") + spec.grid[a].key + "=" + probe.values[a];
      fail("sweep grid point " + std::to_string(p) + " (" + where + "): " + e.what());
    }
  }
  return spec;
}

SweepSpec load_sweep(const std::string& path, const std::vector<std::string>& overrides) {
  return parse_sweep_text(read_text(path), overrides, path);
}

std::uint64_t replicate_seed(std::uint64_t base_seed, int replicate) {
  return derive_seed(base_seed, 0x5eedULL, static_cast<std::uint64_t>(replicate));
}

std::vector<std::string> RunSpec::run_overrides() const {
  std::vector<std::string> o = fixed;
  o.push_back("seed=" + std::to_string(seed));
  if (random_graph)
    o.push_back("graph={type: random, extra_edge_probability: " + fmt(*random_graph) + "}");
  for (std::size_t a = 0; a < grid_keys.size(); ++a) o.push_back(grid_keys[a] + "=" + values[a]);
  return o;
}

std::vector<RunSpec> expand_runs(const SweepSpec& spec, const Shard& shard) {
  std::vector<RunSpec> runs;
  std::vector<std::string> keys;
  for (const SweepAxis& a : spec.grid) keys.push_back(a.key);
  for (int p = 0; p < spec.num_points(); ++p) {
    const std::vector<std::string> values = spec.point_values(p);
    for (int r = 0; r < spec.seeds; ++r) {
      const long id = static_cast<long>(p) * spec.seeds + r;
      if (!shard.contains(id)) continue;
      RunSpec run;
      run.run_id = id;
      run.point = p;
      run.replicate = r;
      run.seed = replicate_seed(spec.base_seed, r);
      run.values = values;
      run.grid_keys = keys;
      run.fixed = spec.overrides;
      run.random_graph = spec.random_graph_extra_edge_probability;
      runs.push_back(std::move(run));
    }
  }
  return runs;
}

// ---------------------------------------------------------------------------
// One run
// ---------------------------------------------------------------------------

namespace {

/// The setup of one run from `base`, the tree of spec.base_text: parse_scenario_setup()
/// leaves base as it is (its overrides go to a copy), so one tree serves every run of a
/// chunk. Each chunk loads its own: yaml-cpp nodes are not shared between threads.
SimulationSetup setup_of(const SweepSpec& spec, const YAML::Node& base, const RunSpec& run) {
  SimulationSetup s = parse_scenario_setup(base, run.run_overrides(), spec.origin).setup;
  s.output.record = false;
  return s;
}

RunRow row_of(const RunSpec& run, const RunSummary& s, double wall_time) {
  RunRow row;
  row.run_id = run.run_id;
  row.point = run.point;
  row.replicate = run.replicate;
  row.seed = run.seed;
  row.values = run.values;
  const std::vector<std::string> o = run.run_overrides();
  for (std::size_t k = 0; k < o.size(); ++k) row.overrides += (k ? ";" : "") + o[k];
  row.status = to_string(s.status);
  row.rendezvous_reached = s.rendezvous_reached;
  row.success = s.status == RunStatus::kOk && s.rendezvous_at_end;
  row.rendezvous_time = s.rendezvous_time;
  row.final_spread = s.final_spread;
  row.final_total_distance = s.final_total_distance;
  for (double v : s.peak_speed) row.peak_head_speed = std::max(row.peak_head_speed, v);
  for (double v : s.peak_linear_speed) row.peak_linear_speed = std::max(row.peak_linear_speed, v);
  for (double v : s.peak_angular_speed) row.peak_angular_speed = std::max(row.peak_angular_speed, v);
  for (double v : s.max_theta_hat_norm) row.max_theta_hat_norm = std::max(row.max_theta_hat_norm, v);
  row.control_effort = s.control_effort;
  row.sensing_disconnected = s.sensing_disconnected;
  row.collisions = s.collisions;
  row.first_collision_time = s.first_collision_time;
  row.contact_time = s.contact_time;
  row.min_clearance = s.min_clearance;
  row.safety_interventions = s.safety_interventions;
  row.safety_infeasible = s.safety_infeasible;
  row.end_time = s.end_time;
  row.wall_time = wall_time;
  return row;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

RunRow run_one(const SweepSpec& spec, const RunSpec& run, EngineKind engine) {
  return run_chunk(spec, std::span<const RunSpec>(&run, 1), engine).front();
}

std::vector<RunRow> run_chunk(const SweepSpec& spec, std::span<const RunSpec> runs, EngineKind engine,
                              std::string* engine_note, const std::function<void(const RunRow&)>& on_row,
                              const std::atomic<bool>* stop) {
  // Every scenario is parsed once, whichever engine then runs it.
  std::vector<SimulationSetup> setups;
  std::vector<double> parse_time;
  auto t0 = std::chrono::steady_clock::now();
  const YAML::Node base = YAML::Load(spec.base_text);
  for (const RunSpec& r : runs) {
    setups.push_back(setup_of(spec, base, r));
    parse_time.push_back(seconds_since(t0));  // the first run's includes the tree's load
    t0 = std::chrono::steady_clock::now();
  }
  // One thread: the sweep's workers are the parallelism.
  EngineOptions options;
  options.kind = engine;
  bool whole_batch = engine != EngineKind::kReference;
  for (const SimulationSetup& s : setups) whole_batch = whole_batch && optimised_refusal(s).empty();
  std::vector<RunRow> rows;
  if (whole_batch) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<RunSummary> sums = run_simulations(setups, options, engine_note);
    const double each = seconds_since(t0) / static_cast<double>(runs.size());
    for (std::size_t k = 0; k < runs.size(); ++k) {
      rows.push_back(row_of(runs[k], sums[k], parse_time[k] + each));
      if (on_row) on_row(rows.back());
    }
    return rows;
  }
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (k > 0 && stop && stop->load()) break;  // the rest stay pending (--resume)
    const auto t0 = std::chrono::steady_clock::now();
    std::string note;
    const std::vector<RunSummary> sums =
        run_simulations(std::span<const SimulationSetup>(&setups[k], 1), options, &note);
    if (engine_note && engine_note->empty()) *engine_note = note;
    rows.push_back(row_of(runs[k], sums.front(), parse_time[k] + seconds_since(t0)));
    if (on_row) on_row(rows.back());  // journaled as it finishes
  }
  return rows;
}

// ---------------------------------------------------------------------------
// CSV
// ---------------------------------------------------------------------------

// ---------------------------------------------------------------------------
// Summary
// ---------------------------------------------------------------------------

std::optional<double> percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nullopt;
  std::sort(v.begin(), v.end());
  const double pos = p / 100.0 * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

std::vector<PointSummary> summarize(const std::vector<std::string>& grid_keys,
                                    const std::vector<RunRow>& rows) {
  (void)grid_keys;
  std::map<int, std::vector<const RunRow*>> by_point;
  for (const RunRow& r : rows) by_point[r.point].push_back(&r);
  std::vector<PointSummary> out;
  for (const auto& [point, list] : by_point) {
    PointSummary s;
    s.point = point;
    s.values = list.front()->values;
    std::vector<double> times, spreads, distances, peaks, efforts;
    for (const RunRow* r : list) {
      ++s.runs;
      s.successes += r->success;
      s.diverged += r->status == "diverged";
      s.disconnected += r->sensing_disconnected;
      if (r->success && r->rendezvous_time) times.push_back(*r->rendezvous_time);
      spreads.push_back(r->final_spread);
      distances.push_back(r->final_total_distance);
      peaks.push_back(r->peak_head_speed);
      if (r->control_effort) efforts.push_back(*r->control_effort);
      s.max_peak_linear_speed = std::max(s.max_peak_linear_speed, r->peak_linear_speed);
      s.max_peak_angular_speed = std::max(s.max_peak_angular_speed, r->peak_angular_speed);
    }
    s.success_rate = static_cast<double>(s.successes) / s.runs;
    s.median_time = percentile(times, 50);
    s.p90_time = percentile(times, 90);
    s.median_final_spread = *percentile(spreads, 50);
    s.median_final_total_distance = *percentile(distances, 50);
    s.median_peak_head_speed = *percentile(peaks, 50);
    s.median_control_effort = percentile(efforts, 50);
    out.push_back(std::move(s));
  }
  return out;
}

std::string summary_csv(const std::vector<std::string>& grid_keys,
                        const std::vector<PointSummary>& points) {
  std::ostringstream os;
  os << "point";
  for (const std::string& k : grid_keys) os << ',' << csv_field(k);
  os << ",runs,successes,success_rate,median_rendezvous_time_s,p90_rendezvous_time_s,"
        "median_final_spread_m,diverged,sensing_disconnected,max_peak_linear_speed_mps,"
        "max_peak_angular_speed_radps,median_final_total_distance_m,median_peak_head_speed_mps,"
        "median_control_effort_N2s\n";
  for (const PointSummary& p : points) {
    os << p.point;
    for (const std::string& v : p.values) os << ',' << csv_field(v);
    os << ',' << p.runs << ',' << p.successes << ',' << fmt(p.success_rate) << ','
       << (p.median_time ? fmt(*p.median_time) : "") << ',' << (p.p90_time ? fmt(*p.p90_time) : "")
       << ',' << fmt(p.median_final_spread) << ',' << p.diverged << ',' << p.disconnected << ','
       << fmt(p.max_peak_linear_speed) << ',' << fmt(p.max_peak_angular_speed) << ','
       << fmt(p.median_final_total_distance) << ',' << fmt(p.median_peak_head_speed) << ','
       << (p.median_control_effort ? fmt(*p.median_control_effort) : "") << '\n';
  }
  return os.str();
}

std::string summary_table(const std::vector<std::string>& grid_keys,
                          const std::vector<PointSummary>& points, bool peak_v_omega) {
  std::ostringstream os;
  os << "|";
  for (const std::string& k : grid_keys) os << ' ' << k << " |";
  os << " runs | success | diverged | median t [s] | p90 t [s] | median final dist [m] |"
        " median peak speed | median effort |";
  if (peak_v_omega) os << " peak v [m/s] | peak w [rad/s] |";
  os << "\n|";
  for (std::size_t k = 0; k < grid_keys.size() + (peak_v_omega ? 10 : 8); ++k) os << "---|";
  os << '\n';
  char buf[256];
  for (const PointSummary& p : points) {
    os << "|";
    for (const std::string& v : p.values) os << ' ' << v << " |";
    std::snprintf(buf, sizeof buf, " %d | %.0f%% | %d | %s | %s |", p.runs, 100.0 * p.success_rate,
                  p.diverged,
                  p.median_time ? (std::to_string(*p.median_time).substr(0, 5)).c_str() : "-",
                  p.p90_time ? (std::to_string(*p.p90_time).substr(0, 5)).c_str() : "-");
    os << buf;
    char effort[32] = "-";  // N^2 s, to 4 significant digits (runs.csv keeps every digit)
    if (p.median_control_effort) std::snprintf(effort, sizeof effort, "%.4g", *p.median_control_effort);
    std::snprintf(buf, sizeof buf, " %.3f | %.3f | %s |", p.median_final_total_distance,
                  p.median_peak_head_speed, effort);
    os << buf;
    if (peak_v_omega) {
      std::snprintf(buf, sizeof buf, " %.3f | %.2f |", p.max_peak_linear_speed,
                    p.max_peak_angular_speed);
      os << buf;
    }
    os << '\n';
  }
  return os.str();
}

// ---------------------------------------------------------------------------
// Running, resuming, merging
// ---------------------------------------------------------------------------

SweepOutcome run_sweep(const SweepSpec& spec, const SweepOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  if (options.out_dir.empty()) fail("--out: no output directory given");
  // A new sweep over a non-empty --out (an earlier sweep, or anything with --force)
  // runs in a sibling staging folder that replaces --out as a whole when the sweep
  // completes; --resume continues it there (docs/sweep.md).
  const std::string staged = staging_path(options.out_dir, ".partial-sweep");
  std::error_code ec;
  bool replace = false;
  if (options.resume && fs::exists(fs::path(staged) / "journal.txt", ec)) {
    replace = true;
  } else if (options.resume && fs::exists(fs::path(options.out_dir) / "journal.txt", ec)) {
    // continued in place below
  } else if (fs::is_directory(options.out_dir, ec) && !fs::is_empty(options.out_dir, ec)) {
    if (!options.force && is_output_of(options.out_dir, OutputKind::kSweep) &&
        !fs::exists(fs::path(options.out_dir) / "summary.csv", ec)) {
      fail(options.out_dir +
           " holds an unfinished sweep (journal.txt, no summary.csv); pass "
           "--resume to continue it, or --force to replace it");
    }
    const std::string why = output_folder_refusal(options.out_dir, OutputKind::kSweep, options.force);
    if (!why.empty()) throw OutputError(printable(why, 1000));
    replace = true;
    fs::remove_all(staged, ec);
  }
  const fs::path dir(replace ? staged : options.out_dir);
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) fail(dir.string() + ": cannot create the output directory");
  const fs::path csv = dir / "runs.csv", journal = dir / "journal.txt";
  std::vector<std::string> keys;
  for (const SweepAxis& a : spec.grid) keys.push_back(a.key);
  const std::string header = journal_header(spec, options.shard);

  std::vector<RunRow> rows;
  std::set<long> done;
  if (fs::exists(journal)) {  // only with --resume: a new sweep starts in an empty folder
    const SweepJournal j = read_journal(journal);
    if (j.fingerprint != spec.fingerprint_hex() || j.shard.index != options.shard.index ||
        j.shard.count != options.shard.count)
      fail(dir.string() + ": the journal belongs to another sweep or shard (" +
           "scenario, --set, grid, seeds and --shard must be the same to resume)");
    rows = journaled_rows(csv, j.done, keys.size(), nullptr);
    for (const RunRow& r : rows) done.insert(r.run_id);
  } else if (options.resume && fs::exists(csv)) {
    fail(dir.string() + ": runs.csv without journal.txt; cannot resume safely");
  }
  // Rewrite both files from the rows kept: torn and unjournaled lines go.
  {
    std::string text = csv_header(keys) + "\n";
    for (const RunRow& r : rows) text += csv_row(r) + "\n";
    write_file_atomically(csv, text);
    std::string jt = header + "\n";
    for (long id : done) jt += "done " + std::to_string(id) + "\n";
    write_file_atomically(journal, jt);
  }
  std::FILE* csv_out = std::fopen(csv.c_str(), "a");
  std::FILE* journal_out = std::fopen(journal.c_str(), "a");
  if (!csv_out || !journal_out) fail(dir.string() + ": cannot append to runs.csv / journal.txt");

  std::vector<RunSpec> pending;
  const std::vector<RunSpec> all = expand_runs(spec, options.shard);
  for (const RunSpec& r : all)
    if (!done.count(r.run_id)) pending.push_back(r);
  if (options.max_runs >= 0 && static_cast<long>(pending.size()) > options.max_runs)
    pending.resize(static_cast<std::size_t>(options.max_runs));

  SweepOutcome outcome;
  outcome.total = static_cast<long>(all.size());
  outcome.resumed = static_cast<long>(rows.size());
  std::mutex lock;
  std::atomic<std::size_t> next{0};
  long finished = outcome.resumed;
  std::string error;
  int threads =
      options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads =
      std::max(1, std::min<int>(threads, static_cast<int>(std::max<std::size_t>(1, pending.size()))));
  // kSweepChunk runs per worker at a time: a batch on the optimised engine, or run by
  // run on the reference, each run journaled as it finishes and a stop taking effect
  // between runs (run_chunk).
  const std::size_t chunk = kSweepChunk;
  auto worker = [&]() {
    for (;;) {
      if (options.stop && options.stop->load()) return;
      {
        std::lock_guard<std::mutex> g(lock);
        if (!error.empty()) return;
      }
      const std::size_t k = next.fetch_add(chunk);
      if (k >= pending.size()) return;
      const std::size_t e = std::min(pending.size(), k + chunk);
      // Each run is journaled as soon as its row is known (run_chunk): the row first,
      // then the journal entry, both flushed (a kill in between redoes the run).
      const auto journal_row = [&](const RunRow& row) {
        const std::string line = csv_row(row) + "\n";
        std::lock_guard<std::mutex> g(lock);
        std::fputs(line.c_str(), csv_out);
        std::fflush(csv_out);
        std::fprintf(journal_out, "done %ld\n", row.run_id);
        std::fflush(journal_out);
        rows.push_back(row);
        ++finished;
        ++outcome.ran;
        if (options.progress) options.progress(finished, outcome.total);
      };
      std::string note;
      try {
        run_chunk(spec, std::span<const RunSpec>(pending).subspan(k, e - k), options.engine, &note,
                  journal_row, options.stop);
      } catch (const std::exception& ex) {
        std::lock_guard<std::mutex> g(lock);
        if (error.empty())
          error = (e - k == 1 ? "run " + std::to_string(pending[k].run_id)
                              : "runs " + std::to_string(pending[k].run_id) + ".." +
                                    std::to_string(pending[e - 1].run_id)) +
                  ": " + ex.what();
        return;
      }
      std::lock_guard<std::mutex> g(lock);
      if (!note.empty() && outcome.engine_note.empty()) {
        outcome.engine_note = note;
        if (options.engine_note) options.engine_note(note);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int k = 0; k < threads; ++k) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  std::fclose(csv_out);
  std::fclose(journal_out);
  if (!error.empty()) fail(error);

  outcome.done = finished;
  outcome.complete = finished == outcome.total;
  outcome.interrupted = !outcome.complete;
  std::sort(rows.begin(), rows.end(),
            [](const RunRow& a, const RunRow& b) { return a.run_id < b.run_id; });
  outcome.summary = summarize(keys, rows);
  if (outcome.complete) {
    // Finished: runs.csv in run order (it was in order of completion).
    std::string text = csv_header(keys) + "\n";
    for (const RunRow& r : rows) text += csv_row(r) + "\n";
    write_file_atomically(csv, text);
    write_file_atomically(dir / "summary.csv", summary_csv(keys, outcome.summary));
    if (replace) replace_folder(dir.string(), options.out_dir);
  }
  outcome.saved_in = outcome.complete ? options.out_dir : dir.string();
  outcome.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return outcome;
}

SweepOutcome merge_sweeps(const std::vector<std::string>& inputs, const std::string& out_dir,
                          bool allow_incomplete) {
  if (inputs.empty()) fail("sweep merge: no input directories");
  std::string fingerprint;
  long runs = -1;
  std::vector<std::string> keys;
  std::vector<RunRow> rows;
  std::set<long> ids;
  for (const std::string& in : inputs) {
    const SweepJournal j = read_journal(fs::path(in) / "journal.txt");
    if (fingerprint.empty()) {
      fingerprint = j.fingerprint;
      runs = j.runs;
    } else if (j.fingerprint != fingerprint || j.runs != runs) {
      fail("sweep merge: " + in + " belongs to another sweep (fingerprint " + j.fingerprint +
           ", expected " + fingerprint + ")");
    }
    std::vector<std::string> k;
    for (RunRow& r : read_sweep_rows(in, &k)) {
      if (!ids.insert(r.run_id).second)
        fail("sweep merge: run " + std::to_string(r.run_id) + " appears in more than one input");
      rows.push_back(std::move(r));
    }
    keys = k;
  }
  SweepOutcome outcome;
  outcome.total = runs;
  outcome.done = static_cast<long>(rows.size());
  outcome.complete = outcome.done == runs;
  if (!outcome.complete && !allow_incomplete)
    fail("sweep merge: " + std::to_string(outcome.done) + " of " + std::to_string(runs) +
         " runs present; some shards are missing or unfinished (resume them, or pass "
         "--allow-incomplete)");
  std::sort(rows.begin(), rows.end(),
            [](const RunRow& a, const RunRow& b) { return a.run_id < b.run_id; });
  fs::create_directories(out_dir);
  std::string text = csv_header(keys) + "\n";
  std::string jt = std::string(kJournalMagic) + " fingerprint " + fingerprint + " shard 1/1 runs " +
                   std::to_string(runs) + "\n";
  for (const RunRow& r : rows) {
    text += csv_row(r) + "\n";
    jt += "done " + std::to_string(r.run_id) + "\n";
  }
  write_file_atomically(fs::path(out_dir) / "runs.csv", text);
  write_file_atomically(fs::path(out_dir) / "journal.txt", jt);
  outcome.summary = summarize(keys, rows);
  write_file_atomically(fs::path(out_dir) / "summary.csv", summary_csv(keys, outcome.summary));
  return outcome;
}

}  // namespace rendezvous
