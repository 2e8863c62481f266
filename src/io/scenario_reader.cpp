// The reading primitives of the scenario parser (scenario_reader.hpp).
#include "scenario_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>

namespace rendezvous::io_detail {

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
  // Values are quoted short by quoted(); the cap here bounds a long key path.
  throw ScenarioError(printable(path.empty() ? reason : path + ": " + reason, 1000));
}

/// A user value in a message: quoted, escaped and cut to 80 bytes (printable()).
std::string quoted(const std::string& value) {
  // Appended, not "'" + s: GCC 12's -Wrestrict misfires on operator+(const char*, string&&).
  std::string out = "'";
  out += printable(value);
  out += '\'';
  return out;
}

std::string child(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

std::string item(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

std::string join(const std::vector<std::string>& words) {
  std::string out;
  for (std::size_t k = 0; k < words.size(); ++k) {
    if (k > 0) out += ", ";
    out += words[k];
  }
  return out;
}

/// What a node is, for "expected X, got Y".
std::string kind(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "null";
    case YAML::NodeType::Scalar: return quoted(n.Scalar());
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Undefined: break;
  }
  return "nothing";
}

bool present(const YAML::Node& n) { return n.IsDefined() && !n.IsNull(); }

std::optional<double> parse_double(std::string s) {
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  if (s.empty() || s[0] == '+') return std::nullopt;
  double v = 0.0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v, std::chars_format::general);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

double read_double(const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) fail(path, "expected a number, got " + kind(n));
  const std::optional<double> v = parse_double(n.Scalar());
  if (!v) fail(path, "expected a number, got " + quoted(n.Scalar()));
  if (!std::isfinite(*v)) fail(path, "must be finite, got " + n.Scalar());
  return *v;
}

long long read_int(const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) fail(path, "expected an integer, got " + kind(n));
  const std::optional<long long> v = parse_integer<long long>(n.Scalar());
  if (!v) fail(path, "expected an integer, got " + quoted(n.Scalar()));
  return *v;
}

std::uint64_t read_uint64(const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) fail(path, "expected a non-negative integer, got " + kind(n));
  const std::optional<std::uint64_t> v = parse_integer<std::uint64_t>(n.Scalar());
  if (!v) fail(path, "expected a non-negative integer below 2^64, got " + quoted(n.Scalar()));
  return *v;
}

bool read_bool(const YAML::Node& n, const std::string& path) {
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  fail(path, "expected true or false, got " + kind(n));
}

std::string read_string(const YAML::Node& n, const std::string& path) {
  if (!n.IsScalar()) fail(path, "expected a string, got " + kind(n));
  return n.Scalar();
}

/// Index of the scalar in `options`; `noun` words the error ("unknown <noun> 'x'").
std::size_t read_enum(const YAML::Node& n, const std::string& path,
                      const std::vector<std::string>& options, const std::string& noun) {
  if (!n.IsScalar()) fail(path, "expected one of: " + join(options) + "; got " + kind(n));
  const auto it = std::find(options.begin(), options.end(), n.Scalar());
  if (it == options.end()) {
    fail(path, "unknown " + noun + " " + quoted(n.Scalar()) + did_you_mean(n.Scalar(), options) +
                   " (expected one of: " + join(options) + ")");
  }
  return static_cast<std::size_t>(it - options.begin());
}

std::vector<double> read_numbers(const YAML::Node& n, const std::string& path,
                                 std::optional<std::size_t> expected, const std::string& meaning) {
  const std::string what = expected ? "a list of " + std::to_string(*expected) + " numbers" +
                                          (meaning.empty() ? "" : " " + meaning)
                                    : "a list of numbers";
  if (!n.IsSequence()) fail(path, "expected " + what + ", got " + kind(n));
  if (expected && n.size() != *expected) {
    fail(path, "expected " + what + ", got " + std::to_string(n.size()) +
                   (n.size() == 1 ? " entry" : " entries"));
  }
  std::vector<double> out;
  for (std::size_t k = 0; k < n.size(); ++k) out.push_back(read_double(n[k], item(path, k)));
  return out;
}

Eigen::VectorXd to_vector(const std::vector<double>& v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  for (std::size_t k = 0; k < v.size(); ++k) out[static_cast<Eigen::Index>(k)] = v[k];
  return out;
}

void require_map(const YAML::Node& n, const std::string& path) {
  if (!n.IsMap()) fail(path.empty() ? "scenario" : path, "expected a map, got " + kind(n));
}

/// The keys accepted at `path` (for `variant`, the type that selects the list).
const std::vector<std::string>& keys_at(std::string_view path, std::string_view variant) {
  for (const ScenarioKeySet& s : scenario_key_sets()) {
    if (s.path == path && s.variant == variant) return s.keys;
  }
  throw std::logic_error("scenario parser: no key set for '" + std::string(path) + "' (" +
                         std::string(variant) + ")");
}

YAML::Node num(double v) { return YAML::Node(format_double(v)); }
YAML::Node integer(long long v) { return YAML::Node(std::to_string(v)); }
YAML::Node unsigned_integer(std::uint64_t v) { return YAML::Node(std::to_string(v)); }
YAML::Node boolean(bool v) { return YAML::Node(std::string(v ? "true" : "false")); }
YAML::Node word(const std::string& s) { return YAML::Node(s); }
YAML::Node str(const std::string& s) {
  YAML::Node n(s);
  n.SetTag(kStringTag);
  return n;
}
YAML::Node numbers(const Eigen::VectorXd& v) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (Eigen::Index k = 0; k < v.size(); ++k) n.push_back(num(v[k]));
  return n;
}

// Assigning a std::string sets the node's scalar in place (YAML::Node::Assign).
void put_num(YAML::Node slot, double v) { slot = format_double(v); }
void put_integer(YAML::Node slot, long long v) { slot = std::to_string(v); }
void put_str(YAML::Node slot, const std::string& s) {
  slot = s;
  slot.SetTag(kStringTag);
}
void put_numbers(YAML::Node slot, const Eigen::VectorXd& v) {
  if (v.size() == 0) slot = YAML::Node(YAML::NodeType::Sequence);  // [], not null
  for (Eigen::Index k = 0; k < v.size(); ++k) put_num(slot[static_cast<std::size_t>(k)], v[k]);
}
void put_tree(YAML::Node slot, const YAML::Node& source) {
  switch (source.Type()) {
    case YAML::NodeType::Scalar:
      slot = source.Scalar();
      if (source.Tag() == kStringTag) slot.SetTag(kStringTag);
      return;
    case YAML::NodeType::Map:
      if (source.size() == 0) break;
      for (auto it = source.begin(); it != source.end(); ++it)
        put_tree(slot[it->first.Scalar()], it->second);
      return;
    case YAML::NodeType::Sequence:
      if (source.size() == 0) break;
      for (std::size_t k = 0; k < source.size(); ++k) put_tree(slot[k], source[k]);
      return;
    default: break;
  }
  slot = YAML::Node(source.Type());  // null, {} or []
}

}  // namespace rendezvous::io_detail
