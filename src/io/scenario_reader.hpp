#pragma once

// The reading primitives of the scenario parser (private to src/io): one error line
// per bad value, named by its key path ("robots[2].model.mass: must be > 0, got -1"),
// maps whose keys are checked against the documented list (scenario_key_sets(),
// docs/scenario-format.md), and the nodes of the resolved tree, whose doubles are the
// shortest round-trip text. scenario.cpp and each model's scenario glue
// (model_scenario.hpp, src/io/models/) read through them.

#include <charconv>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <Eigen/Dense>
#include <yaml-cpp/yaml.h>

#include "number_format.hpp"
#include "rendezvous/error.hpp"
#include "rendezvous/io/did_you_mean.hpp"
#include "rendezvous/io/printable.hpp"
#include "rendezvous/io/scenario.hpp"

namespace rendezvous::io_detail {

// Messages and paths
/// Throws the ScenarioError "<path>: <reason>".
[[noreturn]] void fail(const std::string& path, const std::string& reason);
/// A user value in a message: quoted, escaped and cut to 80 bytes (printable()).
std::string quoted(const std::string& value);
std::string child(const std::string& path, const std::string& key);
std::string item(const std::string& path, std::size_t i);
std::string join(const std::vector<std::string>& words);
/// What a node is, for "expected X, got Y".
std::string kind(const YAML::Node& n);
bool present(const YAML::Node& n);

// Scalars
std::optional<double> parse_double(std::string s);
template <typename Int>
std::optional<Int> parse_integer(std::string s) {
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  if (s.empty() || s[0] == '+') return std::nullopt;
  Int v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}
double read_double(const YAML::Node& n, const std::string& path);
long long read_int(const YAML::Node& n, const std::string& path);
std::uint64_t read_uint64(const YAML::Node& n, const std::string& path);
bool read_bool(const YAML::Node& n, const std::string& path);
std::string read_string(const YAML::Node& n, const std::string& path);
/// Index of the scalar in `options`; `noun` words the error ("unknown <noun> 'x'").
std::size_t read_enum(const YAML::Node& n, const std::string& path,
                      const std::vector<std::string>& options, const std::string& noun = "value");
std::vector<double> read_numbers(const YAML::Node& n, const std::string& path,
                                 std::optional<std::size_t> expected, const std::string& meaning = "");
Eigen::VectorXd to_vector(const std::vector<double>& v);
void require_map(const YAML::Node& n, const std::string& path);

/// The keys accepted at `path` (for `variant`, the type that selects the list).
const std::vector<std::string>& keys_at(std::string_view path, std::string_view variant = "");

/// A YAML map whose keys are checked against an allowed list up front, so an
/// unknown or misspelt key is reported with its full path.
class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string path, std::vector<std::string> allowed,
            const std::string& context = "")
      : node_(node), path_(std::move(path)) {
    require_map(node, path_);
    std::set<std::string> seen;
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      if (!it->first.IsScalar()) fail(path_, "map keys must be words, got " + kind(it->first));
      const std::string key = it->first.Scalar();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        fail(child(path_, printable(key, 40)), "unknown key" + (context.empty() ? "" : " " + context) +
                                                   did_you_mean(key, allowed) +
                                                   " (expected one of: " + join(allowed) + ")");
      }
      if (!seen.insert(key).second) fail(child(path_, key), "duplicate key");
    }
  }

  bool has(const std::string& key) const { return present(node_[key]); }
  YAML::Node get(const std::string& key) const { return node_[key]; }
  std::string at(const std::string& key) const { return child(path_, key); }
  const std::string& path() const { return path_; }

  YAML::Node required(const std::string& key, const std::string& hint = "") const {
    if (!has(key)) fail(at(key), "missing" + (hint.empty() ? "" : " (" + hint + ")"));
    return get(key);
  }

  double number(const std::string& key, double fallback) const {
    return has(key) ? read_double(get(key), at(key)) : fallback;
  }
  double positive(const std::string& key, double fallback) const {
    const double v = number(key, fallback);
    if (!(v > 0.0)) fail(at(key), "must be > 0, got " + format_double(v));
    return v;
  }
  double nonnegative(const std::string& key, double fallback) const {
    const double v = number(key, fallback);
    if (!(v >= 0.0)) fail(at(key), "must be >= 0, got " + format_double(v));
    return v;
  }
  bool flag(const std::string& key, bool fallback) const {
    return has(key) ? read_bool(get(key), at(key)) : fallback;
  }
  std::string text(const std::string& key, const std::string& fallback) const {
    return has(key) ? read_string(get(key), at(key)) : fallback;
  }
  std::size_t choice(const std::string& key, const std::vector<std::string>& options,
                     std::size_t fallback, const std::string& noun = "value") const {
    return has(key) ? read_enum(get(key), at(key), options, noun) : fallback;
  }

 private:
  const YAML::Node node_;
  std::string path_;
};

// The resolved tree: scalars are text written by us, so doubles are the shortest
// round-trip form and strings are tagged to be quoted on emission.
inline const char* const kStringTag = "tag:yaml.org,2002:str";
YAML::Node num(double v);
YAML::Node integer(long long v);
YAML::Node unsigned_integer(std::uint64_t v);
YAML::Node boolean(bool v);
YAML::Node word(const std::string& s);
YAML::Node str(const std::string& s);
YAML::Node numbers(const Eigen::VectorXd& v);
/// The same scalars and lists written into `slot`, a node of the tree (`map["key"]`,
/// `list[i]`): its text is set in place, where assigning a YAML::Node built apart merges
/// that node's memory into the tree's, which for 10^5 robots took most of resolve()
/// (bench/README.md session 12).
void put_num(YAML::Node slot, double v);
void put_integer(YAML::Node slot, long long v);
void put_str(YAML::Node slot, const std::string& s);
void put_numbers(YAML::Node slot, const Eigen::VectorXd& v);
/// A copy of the tree `source` (a model's resolved block) written into `slot` the same way.
void put_tree(YAML::Node slot, const YAML::Node& source);

/// Runs `make` (a model's or a graph's constructor), turning its InvalidArgument into the
/// error line of `path`.
template <typename Make>
auto construct(const std::string& path, Make make) -> decltype(make()) {
  try {
    return make();
  } catch (const ScenarioError&) {
    throw;
  } catch (const InvalidArgument& e) {
    fail(path, e.what());
  }
}

}  // namespace rendezvous::io_detail
