#include "rendezvous/sweep/sweep_files.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "rendezvous/io/printable.hpp"
#include "sweep_text.hpp"

namespace rendezvous {

namespace fs = std::filesystem;

namespace sweep_text {

// Escaped and capped (printable()): messages echo user values.
[[noreturn]] void fail(const std::string& what) { throw SweepError(printable(what, 1000)); }

std::string fmt(double v) {
  if (std::isnan(v)) return "nan";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t k = 0; k < line.size(); ++k) {
    const char c = line[k];
    if (quoted) {
      if (c == '"' && k + 1 < line.size() && line[k + 1] == '"') {
        cur += '"';
        ++k;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (quoted) fail("runs.csv: unterminated quoted field");
  out.push_back(cur);
  return out;
}

double to_double(const std::string& s, const char* what) {
  if (s == "nan") return std::nan("");
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size())
    fail(std::string("runs.csv: bad ") + what + " '" + s + "'");
  return v;
}

void write_file_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail(tmp.string() + ": cannot write");
    out << text;
    if (!out) fail(tmp.string() + ": write failed");
  }
  fs::rename(tmp, path);
}
}  // namespace sweep_text

using namespace sweep_text;

namespace {
template <typename Int>
Int to_int(const std::string& s, const char* what) {
  Int v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size())
    fail(std::string("runs.csv: bad ") + what + " '" + s + "'");
  return v;
}

}  // namespace

SweepJournal read_journal(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) fail(path.string() + ": cannot read the journal");
  std::string line;
  std::getline(in, line);
  std::istringstream head(line);
  std::string magic1, magic2, w1, w2, w3, shard;
  SweepJournal j;
  head >> magic1 >> magic2 >> w1 >> j.fingerprint >> w2 >> shard >> w3 >> j.runs;
  if (magic1 + " " + magic2 != kJournalMagic || w1 != "fingerprint" || w2 != "shard" || w3 != "runs") {
    fail(path.string() + ": not a rendezvous sweep journal");
  }
  j.shard = parse_shard(shard);
  while (std::getline(in, line)) {
    // a line is complete only with its newline; getline cannot tell, so a torn
    // last line parses to a partial number at worst, which the CSV check rejects.
    if (line.rfind("done ", 0) == 0) {
      try {
        j.done.insert(to_int<long>(line.substr(5), "journal run id"));
      } catch (const SweepError&) {
      }
    }
  }
  return j;
}

/// Rows of runs.csv whose run_id is journaled (first occurrence); torn or
/// unjournaled lines are dropped.
std::vector<RunRow> journaled_rows(const fs::path& csv, const std::set<long>& done, std::size_t num_keys,
                                   std::string* header) {
  std::vector<RunRow> rows;
  std::ifstream in(csv);
  if (!in) return rows;
  std::string line;
  if (!std::getline(in, line)) return rows;
  if (header) *header = line;
  std::set<long> seen;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    RunRow r;
    try {
      r = parse_csv_row(line, num_keys);
    } catch (const SweepError&) {
      continue;  // torn by a kill mid-write; the run is redone
    }
    if (!done.count(r.run_id) || !seen.insert(r.run_id).second) continue;
    rows.push_back(std::move(r));
  }
  return rows;
}

Shard parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  Shard s;
  bool ok = slash != std::string::npos;
  if (ok) {
    const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
    const auto ra = std::from_chars(a.data(), a.data() + a.size(), s.index);
    const auto rb = std::from_chars(b.data(), b.data() + b.size(), s.count);
    ok = !a.empty() && !b.empty() && ra.ec == std::errc() && ra.ptr == a.data() + a.size() &&
         rb.ec == std::errc() && rb.ptr == b.data() + b.size();
  }
  if (!ok) fail("--shard: expected K/N (e.g. 2/8), got '" + text + "'");
  if (s.count < 1 || s.index < 1 || s.index > s.count)
    fail("--shard: expected 1 <= K <= N, got " + text);
  return s;
}

namespace {
const char* const kColumnsAfterKeys =
    "status,success,rendezvous_reached,rendezvous_time_s,final_spread_m,final_total_distance_m,"
    "peak_head_speed_mps,peak_linear_speed_mps,peak_angular_speed_radps,max_theta_hat_norm,"
    "control_effort_N2s,sensing_disconnected,collisions,first_collision_time_s,contact_time_s,"
    "min_clearance_m,safety_interventions,safety_infeasible,end_time_s,wall_time_s,overrides";
constexpr std::size_t kNumFixedColumns = 4 + 21;
}  // namespace

std::string csv_header(const std::vector<std::string>& grid_keys) {
  std::string h = "run_id,point,replicate,seed";
  for (const std::string& k : grid_keys) h += "," + csv_field(k);
  return h + "," + kColumnsAfterKeys;
}

std::string csv_row(const RunRow& r) {
  std::ostringstream os;
  os << r.run_id << ',' << r.point << ',' << r.replicate << ',' << r.seed;
  for (const std::string& v : r.values) os << ',' << csv_field(v);
  os << ',' << r.status << ',' << (r.success ? 1 : 0) << ',' << (r.rendezvous_reached ? 1 : 0) << ','
     << (r.rendezvous_time ? fmt(*r.rendezvous_time) : "") << ',' << fmt(r.final_spread) << ','
     << fmt(r.final_total_distance) << ',' << fmt(r.peak_head_speed) << ',' << fmt(r.peak_linear_speed)
     << ',' << fmt(r.peak_angular_speed) << ',' << fmt(r.max_theta_hat_norm) << ','
     << (r.control_effort ? fmt(*r.control_effort) : "") << ',' << (r.sensing_disconnected ? 1 : 0)
     << ',' << r.collisions << ',' << (r.first_collision_time ? fmt(*r.first_collision_time) : "") << ','
     << fmt(r.contact_time) << ',' << (r.min_clearance ? fmt(*r.min_clearance) : "") << ','
     << r.safety_interventions << ',' << r.safety_infeasible << ',' << fmt(r.end_time) << ','
     << fmt(r.wall_time) << ',' << csv_field(r.overrides);
  return os.str();
}

RunRow parse_csv_row(const std::string& line, std::size_t num_keys) {
  const std::vector<std::string> f = split_csv(line);
  if (f.size() != kNumFixedColumns + num_keys)
    fail("runs.csv: expected " + std::to_string(kNumFixedColumns + num_keys) + " fields, got " +
         std::to_string(f.size()));
  RunRow r;
  std::size_t k = 0;
  r.run_id = to_int<long>(f[k++], "run_id");
  r.point = to_int<int>(f[k++], "point");
  r.replicate = to_int<int>(f[k++], "replicate");
  r.seed = to_int<std::uint64_t>(f[k++], "seed");
  for (std::size_t a = 0; a < num_keys; ++a) r.values.push_back(f[k++]);
  r.status = f[k++];
  if (r.status.empty()) fail("runs.csv: empty status");
  r.success = f[k++] == "1";
  r.rendezvous_reached = f[k++] == "1";
  if (!f[k].empty()) r.rendezvous_time = to_double(f[k], "rendezvous_time_s");
  ++k;
  r.final_spread = to_double(f[k++], "final_spread_m");
  r.final_total_distance = to_double(f[k++], "final_total_distance_m");
  r.peak_head_speed = to_double(f[k++], "peak_head_speed_mps");
  r.peak_linear_speed = to_double(f[k++], "peak_linear_speed_mps");
  r.peak_angular_speed = to_double(f[k++], "peak_angular_speed_radps");
  r.max_theta_hat_norm = to_double(f[k++], "max_theta_hat_norm");
  if (!f[k].empty()) r.control_effort = to_double(f[k], "control_effort_N2s");
  ++k;
  r.sensing_disconnected = f[k++] == "1";
  r.collisions = to_int<long>(f[k++], "collisions");
  if (!f[k].empty()) r.first_collision_time = to_double(f[k], "first_collision_time_s");
  ++k;
  r.contact_time = to_double(f[k++], "contact_time_s");
  if (!f[k].empty()) r.min_clearance = to_double(f[k], "min_clearance_m");
  ++k;
  r.safety_interventions = to_int<long>(f[k++], "safety_interventions");
  r.safety_infeasible = to_int<long>(f[k++], "safety_infeasible");
  r.end_time = to_double(f[k++], "end_time_s");
  r.wall_time = to_double(f[k++], "wall_time_s");
  r.overrides = f[k++];
  return r;
}

std::vector<RunRow> read_sweep_rows(const std::string& d, std::vector<std::string>* grid_keys) {
  const fs::path dir(d);
  const SweepJournal j = read_journal(dir / "journal.txt");
  std::ifstream in(dir / "runs.csv");
  std::string header;
  if (!in || !std::getline(in, header)) fail(d + ": no runs.csv");
  std::vector<std::string> cols = split_csv(header);
  if (cols.size() < kNumFixedColumns) fail(d + "/runs.csv: not a sweep CSV");
  std::vector<std::string> keys(cols.begin() + 4, cols.end() - (kNumFixedColumns - 4));
  if (grid_keys) *grid_keys = keys;
  std::vector<RunRow> rows = journaled_rows(dir / "runs.csv", j.done, keys.size(), nullptr);
  std::sort(rows.begin(), rows.end(),
            [](const RunRow& a, const RunRow& b) { return a.run_id < b.run_id; });
  return rows;
}

}  // namespace rendezvous
