#include "rendezvous/io/scenario.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <typeinfo>
#include <unordered_map>

#include <yaml-cpp/eventhandler.h>

#include "number_format.hpp"
#include "model_scenario.hpp"
#include "resolved_text.hpp"
#include "scenario_reader.hpp"
#include "rendezvous/io/did_you_mean.hpp"
#include "rendezvous/io/printable.hpp"
#include "rendezvous/io/yaml_text.hpp"
#include "rendezvous/control/law_registry.hpp"
#include "rendezvous/graph/generators.hpp"
#include "rendezvous/model/unicycle.hpp"  // the MuJoCo plant reads the wheels of robots[0]
#ifdef RENDEZVOUS_WITH_MUJOCO
#include "rendezvous/mujoco/mujoco_plant.hpp"
#endif

namespace rendezvous {
namespace {

using namespace io_detail;  // the reading primitives (scenario_reader.hpp)

// ---------------------------------------------------------------------------
// Limits on the work a scenario asks for (ScenarioLimits)
// ---------------------------------------------------------------------------

/// A count for a message: a whole number below 1e15, else three digits.
std::string amount(double v) {
  if (!std::isfinite(v)) return "more than 1.8e308";
  char buf[48];
  if (v < 1e15) {
    std::snprintf(buf, sizeof buf, "%.0f", std::ceil(v));
  } else {
    std::snprintf(buf, sizeof buf, "%.3g", v);
  }
  return buf;
}

/// Largest team.count, whatever limits.robots says (robot indices are int).
constexpr long long kMaxRobots = 10'000'000;

/// Refuses `implied` above limits.<key>, naming what implies it and the override.
void check_limit(const std::string& path, const std::string& what, double implied,
                 const std::string& noun, const char* key, double limit) {
  if (implied <= limit) return;
  fail(path, what + " implies " + amount(implied) + " " + noun + ", above limits." + key + " = " +
                 amount(limit) + "; raise limits." + key + " (docs/scenario-format.md) if you mean it");
}

// ---------------------------------------------------------------------------
// The keys of every map the parser reads: the one list each MapReader checks
// against, and what scenario_key_sets() reports (docs/scenario-format.md).
// ---------------------------------------------------------------------------

const std::vector<std::string> kGraphTypes = {"ring",   "path", "star", "complete",
                                              "random", "knn",  "edges"};

std::vector<ScenarioKeySet> make_key_sets() {
  std::vector<ScenarioKeySet> k = {
      {"",
       "",
       {"name", "description", "seed", "team", "robots", "graph", "controller", "sensing", "integrator",
        "simulation", "events", "realism", "bodies", "safety", "plant", "limits",
        "sweep"}},  // sweep: read by rendezvous sweep (docs/sweep.md), ignored here
      {"gains", "", {"k_c", "gamma"}},
      {"robots[]",
       "",
       {"name", "model", "initial_pose", "initial_state", "theta_hat", "gains", "footprint"}},
      {"team", "", {"count", "name_prefix", "model", "initial", "theta_hat", "gains", "footprint"}},
      {"team.initial", "", {"random", "poses"}},
      {"controller", "", {"k_c", "gamma", "timing", "rate_hz", "isolated", "law"}},
      {"sensing", "", {"delta", "coincidence", "coincidence_radius"}},
      {"integrator", "", {"type", "step", "rtol", "atol", "min_step", "max_step"}},
      {"simulation", "", {"duration", "output_rate_hz", "stop_after_rendezvous_s", "divergence_bound"}},
      {"events[]", "", {"time", "relocate"}},
      {"events[].relocate", "", {"robot", "pose"}},
      {"realism", "", {"sensing", "actuation", "plant", "theta_projection"}},
      {"realism.sensing",
       "",
       {"noise_std_deg", "bias_std_deg", "rate", "rate_cutoff_hz", "sample_rate_hz", "latency_s",
        "dropout_probability", "dropout", "range", "fov_deg"}},
      {"realism.actuation",
       "",
       {"command", "max_force", "max_torque", "max_speed", "max_turn_rate", "time_constant",
        "virtual_mass", "virtual_inertia"}},
      {"realism.plant",
       "",
       {"linear_friction", "angular_friction", "linear_offset", "angular_offset", "mass_scale"}},
      {"realism.theta_projection", "", {"enabled", "lower", "upper"}},
      {"bodies", "", {"collision", "stiffness", "damping", "friction", "slip_speed"}},
      {"safety",
       "",
       {"filter", "margin", "alpha", "sectors", "lidar_rate_hz", "beams", "range_min", "range_max"}},
      {"limits", "", {"steps", "output_rows", "robots", "edges"}},
      {"plant",
       "",
       {"type", "model", "timestep", "motor_gain", "motor_gain_std", "motor_bias", "motor_bias_std",
        "wheel_radius_scale", "wheel_radius_std", "floor_friction", "payload"}},
      {"plant.payload[]", "", {"time", "robot", "mass"}},
  };
  // Each model's keys (model_scenario.hpp), and team.initial.random's for it: the box,
  // plus the heading range for a model whose pose ends in a heading.
  for (const ModelScenario* m : model_scenarios()) {
    k.push_back({"model", m->type, m->keys});
    std::vector<std::string> keys = {"min", "max", "min_separation", "max_attempts"};
    if (m->random_heading) keys.insert(keys.begin() + 2, "heading");
    k.push_back({"team.initial.random", m->type, keys});
  }
  // graph: the common keys, plus those of its type.
  const std::vector<std::vector<std::string>> graph_extra = {
      {}, {}, {"center"}, {}, {"extra_edge_probability", "seed"}, {"k"}, {"edges"}};
  for (std::size_t t = 0; t < kGraphTypes.size(); ++t) {
    std::vector<std::string> keys = {"type", "weight", "allow_disconnected"};
    keys.insert(keys.end(), graph_extra[t].begin(), graph_extra[t].end());
    k.push_back({"graph", kGraphTypes[t], keys});
  }
  return k;
}

// ---------------------------------------------------------------------------
// Names
// ---------------------------------------------------------------------------

void check_name(const std::string& name, const std::string& path) {
  if (name.empty()) fail(path, "must not be empty");
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) {
      fail(path, "may contain only letters, digits, '_', '-' and '.', got " + quoted(name));
    }
  }
  if (name[0] == '.') fail(path, "must not start with '.', got " + quoted(name));
}

std::string stem_of(const std::string& origin) {
  std::string base = origin;
  const auto slash = base.find_last_of('/');
  if (slash != std::string::npos) base = base.substr(slash + 1);
  for (const char* ext : {".yaml", ".yml"}) {
    const std::size_t n = std::strlen(ext);
    if (base.size() > n && base.compare(base.size() - n, n, ext) == 0) {
      return base.substr(0, base.size() - n);
    }
  }
  return "scenario";
}

// ---------------------------------------------------------------------------
// Models
// ---------------------------------------------------------------------------

/// A parsed `model` map: the model and its registry entry.
struct ModelBuild {
  std::shared_ptr<const RobotModel> model;
  const ModelScenario* type = nullptr;
};

ModelBuild parse_model(const YAML::Node& node, const std::string& path) {
  require_map(node, path);
  const std::vector<std::string> types = model_types();
  if (!present(node["type"])) {
    fail(child(path, "type"), "missing (expected one of: " + join(types) + ")");
  }
  ModelBuild b;
  b.type = model_scenarios()[read_enum(node["type"], child(path, "type"), types, "model type")];
  const MapReader r(node, path, b.type->keys, "for model type " + b.type->type);
  b.model = construct(path, [&] { return b.type->parse(r); });
  return b;
}

std::string pose_meaning(const RobotModel& m) { return model_scenario_of(m).pose_meaning; }

std::string list_meaning(const std::vector<std::string>& names) { return "[" + join(names) + "]"; }

// ---------------------------------------------------------------------------
// Robots
// ---------------------------------------------------------------------------

struct RobotBuild {
  RobotSetup setup;
};

Eigen::VectorXd read_theta_hat(const MapReader& r, const RobotModel& m) {
  const int p = m.num_params();
  if (!r.has("theta_hat")) return Eigen::VectorXd::Zero(p);
  const YAML::Node n = r.get("theta_hat");
  if (n.IsScalar() && n.Scalar() == "zeros") return Eigen::VectorXd::Zero(p);
  if (!n.IsSequence()) {
    fail(r.at("theta_hat"), "expected 'zeros' or a list of " + std::to_string(p) + " numbers " +
                                list_meaning(m.param_names()) + ", got " + kind(n));
  }
  return to_vector(
      read_numbers(n, r.at("theta_hat"), static_cast<std::size_t>(p), list_meaning(m.param_names())));
}

ControllerGains read_gains(const MapReader& r, const ControllerGains& defaults) {
  if (!r.has("gains")) return defaults;
  const MapReader g(r.get("gains"), r.at("gains"), keys_at("gains"));
  ControllerGains out;
  out.k_c = g.positive("k_c", defaults.k_c);
  out.gamma = g.positive("gamma", defaults.gamma);
  return out;
}

/// footprint: the body's radius (docs/bodies.md); absent: the model's default.
std::optional<double> read_footprint(const MapReader& r) {
  if (!r.has("footprint")) return std::nullopt;
  const double v = read_double(r.get("footprint"), r.at("footprint"));
  if (!(std::isfinite(v) && v > 0.0)) {
    fail(r.at("footprint"), "must be a radius > 0 (the body's disc or sphere), got " + format_double(v));
  }
  return v;
}

Eigen::VectorXd state_from_pose(const RobotModel& m, const std::vector<double>& pose,
                                const std::string& path) {
  try {
    return m.rest_state(to_vector(pose));
  } catch (const InvalidArgument& e) {
    fail(path, e.what());
  }
}

RobotBuild parse_listed_robot(const YAML::Node& node, const std::string& path, std::size_t index,
                              const ControllerGains& defaults) {
  const MapReader r(node, path, keys_at("robots[]"));
  RobotBuild b;
  b.setup.name = r.text("name", "robot_" + std::to_string(index));
  check_name(b.setup.name, r.at("name"));
  ModelBuild mb =
      parse_model(r.required("model", "a map with a type: " + join(model_types())), r.at("model"));
  const RobotModel& m = *mb.model;
  if (r.has("initial_pose") && r.has("initial_state")) {
    fail(r.at("initial_state"), "give either initial_pose or initial_state, not both");
  }
  if (r.has("initial_state")) {
    b.setup.initial_state =
        to_vector(read_numbers(r.get("initial_state"), r.at("initial_state"),
                               static_cast<std::size_t>(m.num_states()), list_meaning(m.state_names())));
  } else if (r.has("initial_pose")) {
    const std::vector<double> pose =
        read_numbers(r.get("initial_pose"), r.at("initial_pose"), static_cast<std::size_t>(m.num_pose()),
                     pose_meaning(m));
    b.setup.initial_state = state_from_pose(m, pose, r.at("initial_pose"));
  } else {
    fail(path, "missing initial_pose " + pose_meaning(m) + " or initial_state " +
                   list_meaning(m.state_names()));
  }
  b.setup.initial_theta_hat = read_theta_hat(r, m);
  b.setup.gains = read_gains(r, defaults);
  b.setup.footprint_radius = read_footprint(r);
  b.setup.model = mb.model;
  return b;
}

/// The accepted points of a random draw, hashed into cells of side min_sep on
/// their first three coordinates, so that a candidate is compared only with the
/// points of its own and the adjacent cells (any point closer than min_sep is
/// there: the projection does not lengthen distances). The accept decision is the
/// same as comparing with every accepted point, in linear time for a bounded
/// density; min_sep = 0 accepts every point without comparing.
class SeparationGrid {
 public:
  explicit SeparationGrid(double min_sep) : min_sep_(min_sep) {}

  /// Adds q and returns true when it is at least min_sep from every point added.
  bool try_add(const Eigen::VectorXd& q) {
    if (!(min_sep_ > 0.0)) return true;
    const Key home = key(q);
    const int dims = static_cast<int>(std::min<Eigen::Index>(q.size(), 3));
    int neighbours = 1;
    for (int d = 0; d < dims; ++d) neighbours *= 3;
    for (int code = 0; code < neighbours; ++code) {
      Key k = home;
      for (int d = 0, rest = code; d < dims; ++d, rest /= 3) k[d] += rest % 3 - 1;
      const auto it = cells_.find(k);
      if (it == cells_.end()) continue;
      for (const std::size_t p : it->second) {
        if ((q - points_[p]).norm() < min_sep_) return false;
      }
    }
    cells_[home].push_back(points_.size());
    points_.push_back(q);
    return true;
  }

 private:
  using Key = std::array<std::int64_t, 3>;
  struct KeyHash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = 0x9e3779b97f4a7c15ULL;
      for (const std::int64_t c : k) h = (h ^ static_cast<std::uint64_t>(c)) * 0x100000001b3ULL;
      return static_cast<std::size_t>(h);
    }
  };
  Key key(const Eigen::VectorXd& q) const {
    // Clamped before the conversion (undefined beyond int64); clamping is monotone,
    // so points in adjacent cells stay in adjacent (or the same) cells.
    constexpr double kMax = 0x1.0p50;
    Key k{0, 0, 0};
    for (Eigen::Index d = 0; d < std::min<Eigen::Index>(q.size(), 3); ++d) {
      k[static_cast<std::size_t>(d)] =
          static_cast<std::int64_t>(std::clamp(std::floor(q[d] / min_sep_), -kMax, kMax));
    }
    return k;
  }

  double min_sep_;
  std::vector<Eigen::VectorXd> points_;
  std::unordered_map<Key, std::vector<std::size_t>, KeyHash> cells_;
};

std::vector<std::vector<double>> draw_random_poses(const YAML::Node& node, const std::string& path,
                                                   const ModelBuild& mb, std::size_t count,
                                                   std::uint64_t seed) {
  const RobotModel& m = *mb.model;
  const std::size_t box_dims = static_cast<std::size_t>(mb.type->random_heading ? 2 : m.num_pose());
  const MapReader r(node, path, keys_at("team.initial.random", m.name()), "for model type " + m.name());
  const std::string box_meaning = mb.type->random_heading ? "[x_o, y_o]" : pose_meaning(m);
  const std::vector<double> lo = read_numbers(r.required("min"), r.at("min"), box_dims, box_meaning);
  const std::vector<double> hi = read_numbers(r.required("max"), r.at("max"), box_dims, box_meaning);
  for (std::size_t k = 0; k < box_dims; ++k) {
    if (!(hi[k] >= lo[k])) {
      fail(item(r.at("max"), k), "must be >= min[" + std::to_string(k) + "] = " + format_double(lo[k]) +
                                     ", got " + format_double(hi[k]));
    }
  }
  std::vector<double> heading = {-std::numbers::pi, std::numbers::pi};
  if (mb.type->random_heading && r.has("heading")) {
    heading = read_numbers(r.get("heading"), r.at("heading"), 2, "[min, max]");
    if (!(heading[1] >= heading[0])) {
      fail(r.at("heading"), "max must be >= min, got [" + format_double(heading[0]) + ", " +
                                format_double(heading[1]) + "]");
    }
  }
  const double min_sep = r.nonnegative("min_separation", 0.0);
  long long max_attempts = 10000;
  if (r.has("max_attempts")) {
    max_attempts = read_int(r.get("max_attempts"), r.at("max_attempts"));
    if (max_attempts < 1) {
      fail(r.at("max_attempts"), "must be >= 1, got " + std::to_string(max_attempts));
    }
  }

  // docs/scenario-format.md: std::mt19937_64 seeded with `seed`; a uniform double
  // in [0, 1) is (rng() >> 11) * 2^-53 (identical on every standard library).
  std::mt19937_64 rng(seed);
  const auto uniform = [&rng](double a, double b) {
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    return a + (b - a) * u;
  };
  std::vector<std::vector<double>> poses;
  poses.reserve(count);
  SeparationGrid accepted(min_sep);
  for (std::size_t i = 0; i < count; ++i) {
    bool placed = false;
    for (long long attempt = 0; attempt < max_attempts && !placed; ++attempt) {
      std::vector<double> pose;
      for (std::size_t k = 0; k < box_dims; ++k) pose.push_back(uniform(lo[k], hi[k]));
      if (mb.type->random_heading) pose.push_back(uniform(heading[0], heading[1]));
      placed = accepted.try_add(m.q(m.rest_state(to_vector(pose))));
      if (placed) poses.push_back(pose);
    }
    if (!placed) {
      fail(r.at("min_separation"), "could not place robot " + std::to_string(i) + " within " +
                                       std::to_string(max_attempts) + " draws at separation " +
                                       format_double(min_sep) +
                                       "; enlarge the box or lower min_separation");
    }
  }
  return poses;
}

std::vector<RobotBuild> parse_team(const YAML::Node& node, const std::string& path,
                                   const ControllerGains& defaults, std::uint64_t seed,
                                   const ScenarioLimits& limits) {
  const MapReader r(node, path, keys_at("team"));
  const long long count = read_int(r.required("count", "number of robots"), r.at("count"));
  if (count < 1) fail(r.at("count"), "must be >= 1, got " + std::to_string(count));
  check_limit(r.at("count"), "a team of " + std::to_string(count) + " robots",
              static_cast<double>(count), "robots", "robots", limits.robots);
  if (count > kMaxRobots) {
    fail(r.at("count"), "must be <= " + std::to_string(kMaxRobots) + ", got " + std::to_string(count));
  }
  const std::string prefix = r.text("name_prefix", "robot_");
  const ModelBuild mb =
      parse_model(r.required("model", "a map with a type: " + join(model_types())), r.at("model"));
  const RobotModel& m = *mb.model;
  const Eigen::VectorXd theta_hat = read_theta_hat(r, m);
  const ControllerGains gains = read_gains(r, defaults);
  const std::optional<double> footprint = read_footprint(r);

  const MapReader init(r.required("initial", "random: {min, max, ...} or poses: [...]"), r.at("initial"),
                       keys_at("team.initial"));
  std::vector<std::vector<double>> poses;
  const auto n = static_cast<std::size_t>(count);
  if (init.has("random") == init.has("poses")) {
    fail(init.path(), "give exactly one of random or poses");
  }
  if (init.has("random")) {
    poses = draw_random_poses(init.get("random"), init.at("random"), mb, n, seed);
  } else {
    const YAML::Node list = init.get("poses");
    if (!list.IsSequence() || list.size() != n) {
      fail(init.at("poses"),
           "expected a list of " + std::to_string(n) + " poses " + pose_meaning(m) +
               " (team.count), got " +
               (list.IsSequence() ? std::to_string(list.size()) + " entries" : kind(list)));
    }
    for (std::size_t i = 0; i < n; ++i) {
      poses.push_back(read_numbers(list[i], item(init.at("poses"), i),
                                   static_cast<std::size_t>(m.num_pose()), pose_meaning(m)));
    }
  }

  std::vector<RobotBuild> robots;
  for (std::size_t i = 0; i < n; ++i) {
    RobotBuild b;
    b.setup.name = prefix + std::to_string(i);
    check_name(b.setup.name, r.at("name_prefix"));
    b.setup.model = mb.model;
    b.setup.gains = gains;
    b.setup.initial_state = state_from_pose(m, poses[i], r.at("initial"));
    b.setup.initial_theta_hat = theta_hat;
    b.setup.footprint_radius = footprint;
    robots.push_back(std::move(b));
  }
  return robots;
}

/// Robot index from an index or a name.
int read_robot_ref(const YAML::Node& n, const std::string& path, const std::vector<RobotBuild>& robots) {
  if (!n.IsScalar()) fail(path, "expected a robot index or name, got " + kind(n));
  const int count = static_cast<int>(robots.size());
  if (const auto idx = parse_integer<long long>(n.Scalar())) {
    if (*idx < 0 || *idx >= count) {
      fail(path, "robot index " + n.Scalar() + " out of range [0, " + std::to_string(count) + ")");
    }
    return static_cast<int>(*idx);
  }
  for (int i = 0; i < count; ++i) {
    if (robots[static_cast<std::size_t>(i)].setup.name == n.Scalar()) return i;
  }
  fail(path, "no robot named " + quoted(n.Scalar()));
}

// ---------------------------------------------------------------------------
// Graph
// ---------------------------------------------------------------------------

std::uint64_t splitmix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::shared_ptr<const SensingGraph> parse_graph(const YAML::Node& node, const std::string& where,
                                                const std::vector<RobotBuild>& robots,
                                                std::uint64_t seed, const ScenarioLimits& limits) {
  require_map(node, where);
  if (!present(node["type"])) {
    fail(child(where, "type"), "missing (expected one of: " + join(kGraphTypes) + ")");
  }
  const std::size_t type = read_enum(node["type"], child(where, "type"), kGraphTypes, "graph type");
  const MapReader r(node, where, keys_at("graph", kGraphTypes[type]),
                    "for graph type " + kGraphTypes[type]);
  const double w = r.positive("weight", 1.0);
  const bool allow_disconnected = r.flag("allow_disconnected", false);
  const int n = static_cast<int>(robots.size());
  const SensingGraph::Options lenient{true};
  {  // the edges it implies, checked before any is made
    const double nn = n;
    const double pairs = nn * (nn - 1) / 2;
    double edges = nn - 1;  // path, star, and the tree of random
    std::string what = "a " + kGraphTypes[type] + " graph on " + std::to_string(n) + " robots";
    if (type == 0) edges = nn;
    if (type == 3) edges = pairs;
    if (type == 4 && r.has("extra_edge_probability")) {
      const double p = std::clamp(r.number("extra_edge_probability", 0.0), 0.0, 1.0);
      edges += p * (pairs - edges);
      what += " with extra_edge_probability " + format_double(p) + " (expected)";
    }
    if (type == 5 && r.has("k")) {
      const double k = std::max(0.0, read_double(r.get("k"), r.at("k")));
      edges = std::min(pairs, nn * k);
      what += " with k = " + format_double(k) + " (at most)";
    }
    if (type == 6 && r.has("edges") && r.get("edges").IsSequence()) {
      edges = static_cast<double>(r.get("edges").size());
      what = "a list of " + amount(edges) + " edges";
    }
    check_limit(where, what, edges, "edges", "edges", limits.edges);
  }

  const SensingGraph g = construct(where, [&]() -> SensingGraph {
    switch (type) {
      case 0: return ring(n, w);
      case 1: return path(n, w);
      case 2: {
        int center = 0;
        if (r.has("center")) center = read_robot_ref(r.get("center"), r.at("center"), robots);
        return star(n, center, w);
      }
      case 3: return complete(n, w);
      case 4: {
        const double p = r.number("extra_edge_probability", 0.0);
        if (!(p >= 0.0 && p <= 1.0)) {
          fail(r.at("extra_edge_probability"), "must be in [0, 1], got " + format_double(p));
        }
        const std::uint64_t graph_seed =
            r.has("seed") ? read_uint64(r.get("seed"), r.at("seed")) : splitmix64(seed);
        return random_connected(n, p, graph_seed, w);
      }
      case 5: {
        const long long k = read_int(r.required("k", "neighbours per robot"), r.at("k"));
        if (k < 1 || k > n - 1) {
          fail(r.at("k"),
               "must be in [1, " + std::to_string(n - 1) + "] (robots - 1), got " + std::to_string(k));
        }
        const int d = robots.front().setup.model->num_dofs();
        Eigen::MatrixXd positions(d, n);
        for (int i = 0; i < n; ++i) {
          const RobotSetup& rs = robots[static_cast<std::size_t>(i)].setup;
          positions.col(i) = rs.model->q(rs.initial_state);
        }
        return k_nearest(positions, static_cast<int>(k), w, lenient);
      }
      default: {
        const YAML::Node list = r.required("edges", "a list of [i, j] or [i, j, weight]");
        if (!list.IsSequence()) {
          fail(r.at("edges"), "expected a list of [i, j] or [i, j, weight], got " + kind(list));
        }
        std::vector<Edge> edges;
        for (std::size_t e = 0; e < list.size(); ++e) {
          const std::string at = item(r.at("edges"), e);
          const YAML::Node entry = list[e];
          if (!entry.IsSequence() || (entry.size() != 2 && entry.size() != 3)) {
            fail(at, "expected [i, j] or [i, j, weight], got " + kind(entry));
          }
          Edge edge{read_robot_ref(entry[0], item(at, 0), robots),
                    read_robot_ref(entry[1], item(at, 1), robots), w};
          if (entry.size() == 3) {
            edge.weight = read_double(entry[2], item(at, 2));
            if (!(edge.weight > 0.0)) {
              fail(item(at, 2), "weight must be > 0, got " + format_double(edge.weight));
            }
          }
          edges.push_back(edge);
        }
        return SensingGraph(n, std::move(edges), lenient);
      }
    }
  });
  if (!allow_disconnected && g.num_components() > 1) {
    fail(where, "disconnected graph (" + std::to_string(g.num_components()) +
                    " components); Assumption 1 requires a connected graph; set " +
                    child(where, "allow_disconnected") + ": true to opt in");
  }
  return std::make_shared<const SensingGraph>(
      construct(where, [&] { return SensingGraph(n, g.edges(), {allow_disconnected}); }));
}

// ---------------------------------------------------------------------------
// Settings sections
// ---------------------------------------------------------------------------

const std::vector<std::string> kTimings = {"continuous", "sampled"};
const std::vector<std::string> kIsolated = {"damp_to_rest", "zero_force"};
const std::vector<std::string> kCoincidence = {"refuse", "stop", "merge"};
const std::vector<std::string> kIntegrators = {"rk4", "dopri5"};

/// A section that may be absent (all defaults).
YAML::Node section(const MapReader& root, const std::string& key) {
  return root.has(key) ? root.get(key) : YAML::Node(YAML::NodeType::Map);
}

/// Reads `controller`; `law` receives controller.law (a name of registered_laws()).
void parse_controller(const YAML::Node& node, SimulationSetup& s, ControllerGains& gains,
                      std::string& law) {
  const MapReader r(node, "controller", keys_at("controller"));
  const std::vector<std::string> laws = law_names();
  law = laws[r.choice("law", laws, 0, "control law")];
  gains.k_c = r.positive("k_c", gains.k_c);
  gains.gamma = r.positive("gamma", gains.gamma);
  s.controller.mode =
      r.choice("timing", kTimings, 0) == 0 ? ControllerTiming::kContinuous : ControllerTiming::kSampled;
  s.controller.rate_hz = r.positive("rate_hz", s.controller.rate_hz);
  s.isolated =
      r.choice("isolated", kIsolated, 0) == 0 ? IsolatedPolicy::kDampToRest : IsolatedPolicy::kZeroForce;
}

void parse_sensing(const YAML::Node& node, SimulationSetup& s) {
  const MapReader r(node, "sensing", keys_at("sensing"));
  s.sensing.delta = r.nonnegative("delta", s.sensing.delta);
  s.sensing.coincidence = static_cast<CoincidencePolicy>(r.choice("coincidence", kCoincidence, 0));
  s.sensing.coincidence_radius = r.positive("coincidence_radius", s.sensing.coincidence_radius);
  if (s.sensing.delta == 0.0 && s.sensing.coincidence == CoincidencePolicy::kRefuse) {
    fail(r.at("delta"),
         "0 selects the ideal bearing (2), which is singular where two robots meet; use "
         "delta > 0 or set sensing.coincidence: stop or merge to run it anyway");
  }
}

void parse_integrator(const YAML::Node& node, SimulationSetup& s) {
  const MapReader r(node, "integrator", keys_at("integrator"));
  IntegratorSettings& i = s.integrator;
  i.kind = r.choice("type", kIntegrators, 0, "integrator type") == 0 ? IntegratorKind::kRk4
                                                                     : IntegratorKind::kDormandPrince54;
  i.step = r.positive("step", i.step);
  i.rtol = r.positive("rtol", i.rtol);
  i.atol = r.positive("atol", i.atol);
  i.min_step = r.positive("min_step", i.min_step);
  i.max_step = r.positive("max_step", i.max_step);
  if (i.min_step > i.max_step) {
    fail(r.at("min_step"),
         "must be <= max_step = " + format_double(i.max_step) + ", got " + format_double(i.min_step));
  }
}

void parse_simulation(const YAML::Node& node, SimulationSetup& s) {
  const MapReader r(node, "simulation", keys_at("simulation"));
  s.stop.duration = r.positive("duration", s.stop.duration);
  s.output.rate_hz = r.positive("output_rate_hz", s.output.rate_hz);
  if (r.has("stop_after_rendezvous_s")) {
    s.stop.rendezvous_hold_s = r.nonnegative("stop_after_rendezvous_s", 0.0);
  }
  s.stop.divergence_bound = r.positive("divergence_bound", s.stop.divergence_bound);
}

/// limits: {steps, output_rows, robots, edges} (ScenarioLimits).
ScenarioLimits parse_limits(const YAML::Node& node) {
  const MapReader r(node, "limits", keys_at("limits"));
  ScenarioLimits l;
  l.steps = r.positive("steps", l.steps);
  l.output_rows = r.positive("output_rows", l.output_rows);
  l.robots = r.positive("robots", l.robots);
  l.edges = r.positive("edges", l.edges);
  return l;
}

/// Refuses a run that implies more integrator steps or output rows than the limits:
/// every step, output sample, controller tick and sensor sample ends a step, so the
/// finest of them over the duration is a lower bound on the steps.
void check_work(const SimulationSetup& s, const ScenarioLimits& limits) {
  const double T = s.stop.duration;
  const std::string over = " over " + format_double(T) + " s (simulation.duration)";
  struct Source {
    std::string path, what;
    double steps;
  };
  std::vector<Source> sources;
  if (s.integrator.kind == IntegratorKind::kRk4) {
    sources.push_back({"integrator.step", "a step of " + format_double(s.integrator.step) + " s" + over,
                       T / s.integrator.step});
  } else {
    sources.push_back({"integrator.max_step",
                       "a largest step of " + format_double(s.integrator.max_step) + " s" + over,
                       T / s.integrator.max_step});
  }
  const auto rate = [&](const std::string& path, double hz) {
    sources.push_back({path, format_double(hz) + " Hz" + over, T * hz});
  };
  rate("simulation.output_rate_hz", s.output.rate_hz);
  if (s.controller.mode == ControllerTiming::kSampled) rate("controller.rate_hz", s.controller.rate_hz);
  if (s.realism.sensing.active() && s.realism.sensing.sample_rate_hz > 0.0) {
    rate("realism.sensing.sample_rate_hz", s.realism.sensing.sample_rate_hz);
  }
  const Source& finest =
      *std::max_element(sources.begin(), sources.end(),
                        [](const Source& a, const Source& b) { return a.steps < b.steps; });
  check_limit(finest.path, finest.what, finest.steps, "integrator steps", "steps", limits.steps);
  const double rows = (std::floor(T * s.output.rate_hz) + 2) * static_cast<double>(s.robots.size());
  check_limit("simulation.output_rate_hz",
              format_double(s.output.rate_hz) + " Hz" + over + " for " +
                  std::to_string(s.robots.size()) + " robots",
              rows, "rows of robots.csv", "output_rows", limits.output_rows);
}

const std::vector<std::string> kRateSources = {"exact", "estimated"};
const std::vector<std::string> kDropouts = {"hold", "absent"};
const std::vector<std::string> kCommands = {"force", "velocity"};

/// realism: sensing, actuation, plant, theta_projection (docs/realism.md). Value
/// checks are SimulationSetup::validate()'s, so messages are the same for a
/// scenario and for a setup built in code. An absent limit is off (infinite).
void parse_realism(const YAML::Node& node, SimulationSetup& s) {
  const MapReader r(node, "realism", keys_at("realism"));
  RealismSettings& re = s.realism;
  if (r.has("sensing")) {
    const MapReader n(r.get("sensing"), "realism.sensing", keys_at("realism.sensing"));
    SensingRealism& x = re.sensing;
    x.noise_std_deg = n.number("noise_std_deg", x.noise_std_deg);
    x.bias_std_deg = n.number("bias_std_deg", x.bias_std_deg);
    x.rate = n.choice("rate", kRateSources, 0) == 0 ? BearingRateSource::kExact
                                                    : BearingRateSource::kEstimated;
    x.rate_cutoff_hz = n.number("rate_cutoff_hz", x.rate_cutoff_hz);
    x.sample_rate_hz = n.number("sample_rate_hz", x.sample_rate_hz);
    x.latency_s = n.number("latency_s", x.latency_s);
    x.dropout_probability = n.number("dropout_probability", x.dropout_probability);
    x.dropout = n.choice("dropout", kDropouts, 0) == 0 ? DropoutPolicy::kHold : DropoutPolicy::kAbsent;
    x.range = n.number("range", x.range);
    x.fov_deg = n.number("fov_deg", x.fov_deg);
  }
  if (r.has("actuation")) {
    const MapReader n(r.get("actuation"), "realism.actuation", keys_at("realism.actuation"));
    ActuationRealism& x = re.actuation;
    x.command = n.choice("command", kCommands, 0) == 0 ? CommandPath::kForce : CommandPath::kVelocity;
    x.max_force = n.number("max_force", x.max_force);
    x.max_torque = n.number("max_torque", x.max_torque);
    x.max_speed = n.number("max_speed", x.max_speed);
    x.max_turn_rate = n.number("max_turn_rate", x.max_turn_rate);
    x.time_constant = n.number("time_constant", x.time_constant);
    x.virtual_mass = n.number("virtual_mass", x.virtual_mass);
    x.virtual_inertia = n.number("virtual_inertia", x.virtual_inertia);
  }
  if (r.has("plant")) {
    const MapReader n(r.get("plant"), "realism.plant", keys_at("realism.plant"));
    PlantMismatch& x = re.plant;
    x.linear_friction = n.number("linear_friction", x.linear_friction);
    x.angular_friction = n.number("angular_friction", x.angular_friction);
    x.linear_offset = n.number("linear_offset", x.linear_offset);
    x.angular_offset = n.number("angular_offset", x.angular_offset);
    x.mass_scale = n.number("mass_scale", x.mass_scale);
  }
  if (r.has("theta_projection")) {
    const MapReader n(r.get("theta_projection"), "realism.theta_projection",
                      keys_at("realism.theta_projection"));
    re.projection.enabled = n.flag("enabled", true);
    re.projection.bounds.lower = to_vector(
        read_numbers(n.required("lower", "one bound per parameter"), n.at("lower"), std::nullopt));
    re.projection.bounds.upper = to_vector(
        read_numbers(n.required("upper", "one bound per parameter"), n.at("upper"), std::nullopt));
  }
}

/// The realism block of the resolved scenario; absent when everything is off,
/// so that existing resolved scenarios are unchanged.
YAML::Node resolve_realism(const RealismSettings& re) {
  YAML::Node out(YAML::NodeType::Map);
  auto put_finite = [](YAML::Node& m, const char* key, double v) {
    if (std::isfinite(v)) m[key] = num(v);
  };
  if (re.sensing.active()) {
    const SensingRealism& x = re.sensing;
    YAML::Node n(YAML::NodeType::Map);
    n["noise_std_deg"] = num(x.noise_std_deg);
    n["bias_std_deg"] = num(x.bias_std_deg);
    n["rate"] = word(kRateSources[x.rate == BearingRateSource::kExact ? 0 : 1]);
    n["rate_cutoff_hz"] = num(x.rate_cutoff_hz);
    n["sample_rate_hz"] = num(x.sample_rate_hz);
    n["latency_s"] = num(x.latency_s);
    n["dropout_probability"] = num(x.dropout_probability);
    n["dropout"] = word(kDropouts[x.dropout == DropoutPolicy::kHold ? 0 : 1]);
    put_finite(n, "range", x.range);
    n["fov_deg"] = num(x.fov_deg);
    out["sensing"] = n;
  }
  if (re.actuation.active()) {
    const ActuationRealism& x = re.actuation;
    YAML::Node n(YAML::NodeType::Map);
    n["command"] = word(kCommands[x.command == CommandPath::kForce ? 0 : 1]);
    put_finite(n, "max_force", x.max_force);
    put_finite(n, "max_torque", x.max_torque);
    put_finite(n, "max_speed", x.max_speed);
    put_finite(n, "max_turn_rate", x.max_turn_rate);
    n["time_constant"] = num(x.time_constant);
    n["virtual_mass"] = num(x.virtual_mass);
    n["virtual_inertia"] = num(x.virtual_inertia);
    out["actuation"] = n;
  }
  if (re.plant.active()) {
    const PlantMismatch& x = re.plant;
    YAML::Node n(YAML::NodeType::Map);
    n["linear_friction"] = num(x.linear_friction);
    n["angular_friction"] = num(x.angular_friction);
    n["linear_offset"] = num(x.linear_offset);
    n["angular_offset"] = num(x.angular_offset);
    n["mass_scale"] = num(x.mass_scale);
    out["plant"] = n;
  }
  if (re.projection.enabled) {
    YAML::Node n(YAML::NodeType::Map);
    n["enabled"] = boolean(true);
    n["lower"] = numbers(re.projection.bounds.lower);
    n["upper"] = numbers(re.projection.bounds.upper);
    out["theta_projection"] = n;
  }
  return out;
}

const std::vector<std::string> kCollisionModes = {"ghost", "contact"};

/// bodies: {collision, stiffness, damping, friction, slip_speed} (docs/bodies.md).
void parse_bodies(const YAML::Node& node, SimulationSetup& s) {
  const MapReader r(node, "bodies", keys_at("bodies"));
  BodySettings& b = s.bodies;
  b.collision = r.choice("collision", kCollisionModes, 0, "collision mode") == 0
                    ? CollisionMode::kGhost
                    : CollisionMode::kContact;
  ContactParameters& k = b.contact;
  k.stiffness = r.positive("stiffness", k.stiffness);
  k.damping = r.nonnegative("damping", k.damping);
  k.friction = r.nonnegative("friction", k.friction);
  k.slip_speed = r.positive("slip_speed", k.slip_speed);
  const bool contact_keys =
      r.has("stiffness") || r.has("damping") || r.has("friction") || r.has("slip_speed");
  if (contact_keys && b.collision != CollisionMode::kContact) {
    fail(r.at("collision"),
         "the contact parameters (stiffness, damping, friction, slip_speed) "
         "need collision: contact");
  }
}

/// The bodies block of the resolved scenario; absent when it is the default.
YAML::Node resolve_bodies(const BodySettings& b) {
  YAML::Node n(YAML::NodeType::Map);
  n["collision"] = word(to_string(b.collision));
  if (b.collision == CollisionMode::kContact) {
    n["stiffness"] = num(b.contact.stiffness);
    n["damping"] = num(b.contact.damping);
    n["friction"] = num(b.contact.friction);
    n["slip_speed"] = num(b.contact.slip_speed);
  }
  return n;
}

const std::vector<std::string> kSafetyFilters = {"none", "cbf"};

/// safety: {filter, margin, alpha, sectors, lidar_rate_hz, beams, range_min, range_max}
/// (docs/safety.md).
void parse_safety(const YAML::Node& node, SimulationSetup& s) {
  const MapReader r(node, "safety", keys_at("safety"));
  SafetySettings& f = s.safety;
  f.filter = r.choice("filter", kSafetyFilters, 0, "safety filter") == 0 ? SafetyFilterKind::kNone
                                                                         : SafetyFilterKind::kCbf;
  f.margin = r.nonnegative("margin", f.margin);
  f.alpha = r.positive("alpha", f.alpha);
  const auto count = [&](const char* key, int fallback) {
    if (!r.has(key)) return fallback;
    const long long v = read_int(r.get(key), r.at(key));
    if (v < 1 || v > 100000) fail(r.at(key), "must be in [1, 100000], got " + std::to_string(v));
    return static_cast<int>(v);
  };
  f.sectors = count("sectors", f.sectors);
  f.beams = count("beams", f.beams);
  f.lidar_rate_hz = r.positive("lidar_rate_hz", f.lidar_rate_hz);
  f.range_min = r.nonnegative("range_min", f.range_min);
  f.range_max = r.positive("range_max", f.range_max);
  if (!(f.range_max > f.range_min)) {
    fail(r.at("range_max"),
         "must be > range_min = " + format_double(f.range_min) + ", got " + format_double(f.range_max));
  }
}

/// The safety block of the resolved scenario; absent when the filter is off.
YAML::Node resolve_safety(const SafetySettings& f) {
  YAML::Node n(YAML::NodeType::Map);
  n["filter"] = word(to_string(f.filter));
  n["margin"] = num(f.margin);
  n["alpha"] = num(f.alpha);
  n["sectors"] = integer(f.sectors);
  n["lidar_rate_hz"] = num(f.lidar_rate_hz);
  n["beams"] = integer(f.beams);
  n["range_min"] = num(f.range_min);
  n["range_max"] = num(f.range_max);
  return n;
}

/// Footprints that make rendezvous at delta impossible without contact: two bodies
/// whose centres are within delta of each other overlap when r_i + r_j > delta.
std::vector<std::string> body_warnings(const SimulationSetup& s) {
  std::vector<std::size_t> big;
  for (std::size_t i = 0; i < s.robots.size(); ++i)
    if (s.robots[i].footprint() > s.sensing.delta / 2.0) big.push_back(i);
  if (big.empty()) return {};
  std::ostringstream os;  // one line for the whole team
  os << item("robots", big.front())
     << ".footprint: " << format_double(s.robots[big.front()].footprint());
  if (big.size() > 1) os << " (and " << big.size() - 1 << " more robots' footprints)";
  os << " is larger than half of sensing.delta = " << format_double(s.sensing.delta)
     << ": rendezvous with that delta needs the bodies to touch (bodies overlap in ghost mode, "
        "push each other in contact mode)";
  return {os.str()};
}

void parse_events(const YAML::Node& node, SimulationSetup& s, const std::vector<RobotBuild>& robots) {
  if (!node.IsSequence()) fail("events", "expected a list of events, got " + kind(node));
  double last = 0.0;
  for (std::size_t k = 0; k < node.size(); ++k) {
    const std::string at = item("events", k);
    const MapReader r(node[k], at, keys_at("events[]"));
    RelocateEvent e;
    e.time = read_double(r.required("time", "seconds"), r.at("time"));
    if (!(e.time >= 0.0 && e.time <= s.stop.duration)) {
      fail(r.at("time"), "must be within [0, " + format_double(s.stop.duration) +
                             "] (simulation.duration), got " + format_double(e.time));
    }
    if (e.time < last) {
      fail(r.at("time"), "events must be sorted by time, got " + format_double(e.time) + " after " +
                             format_double(last));
    }
    last = e.time;
    const MapReader rel(r.required("relocate", "the only event type: {robot, pose}"), r.at("relocate"),
                        keys_at("events[].relocate"));
    e.robot = read_robot_ref(rel.required("robot", "index or name"), rel.at("robot"), robots);
    const RobotModel& m = *robots[static_cast<std::size_t>(e.robot)].setup.model;
    e.pose = to_vector(read_numbers(rel.required("pose", pose_meaning(m)), rel.at("pose"),
                                    static_cast<std::size_t>(m.num_pose()), pose_meaning(m)));
    s.events.push_back(std::move(e));
  }
}

/// plant: the robots' plant (docs/physics.md). Only `mujoco` exists besides the
/// model's own dynamics (no plant key). `model` is "default" (the installed Burger) or
/// an MJCF path, relative to the scenario file's folder. MuJoCo's own errors (a
/// missing file, a model without the wheel joints) come back as one line at plant.model.
void parse_plant(const YAML::Node& node, SimulationSetup& s, const std::vector<RobotBuild>& robots,
                 std::uint64_t seed, const std::string& origin) {
  const MapReader r(node, "plant", keys_at("plant"));
  r.choice("type", {"mujoco"}, 0, "plant type");
  if (!r.has("type")) fail(r.at("type"), "missing (the plant: mujoco)");
#ifdef RENDEZVOUS_WITH_MUJOCO
  MujocoPlantSettings p;
  const std::string model = r.text("model", "default");
  if (model == "default") {
    p.model_file = MujocoPlant::default_model_file();
  } else {
    std::filesystem::path file(model);
    const std::filesystem::path scenario_dir = std::filesystem::path(origin).parent_path();
    if (file.is_relative() && std::filesystem::is_regular_file(origin)) file = scenario_dir / file;
    p.model_file = file.lexically_normal().string();
  }
  p.timestep = r.positive("timestep", p.timestep);
  const auto pair = [&](const char* key, const Eigen::Vector2d& fallback) -> Eigen::Vector2d {
    if (!r.has(key)) return fallback;
    const std::vector<double> v = read_numbers(r.get(key), r.at(key), 2, "[left, right]");
    return Eigen::Vector2d(v[0], v[1]);
  };
  p.motor_gain = pair("motor_gain", p.motor_gain);
  p.motor_gain_std = r.nonnegative("motor_gain_std", 0.0);
  p.motor_bias = pair("motor_bias", p.motor_bias);
  p.motor_bias_std = r.nonnegative("motor_bias_std", 0.0);
  p.wheel_radius_scale = pair("wheel_radius_scale", p.wheel_radius_scale);
  p.wheel_radius_std = r.nonnegative("wheel_radius_std", 0.0);
  p.floor_friction = r.positive("floor_friction", p.floor_friction);
  if (r.has("payload")) {
    const YAML::Node list = r.get("payload");
    if (!list.IsSequence())
      fail(r.at("payload"), "expected a list of {time, robot, mass}, got " + kind(list));
    for (std::size_t k = 0; k < list.size(); ++k) {
      const std::string at = item(r.at("payload"), k);
      const MapReader e(list[k], at, keys_at("plant.payload[]"));
      PayloadChange c;
      c.time = read_double(e.required("time", "seconds"), e.at("time"));
      c.robot = read_robot_ref(e.required("robot", "index or name"), e.at("robot"), robots);
      c.mass = read_double(e.required("mass", "kg added, negative to unload"), e.at("mass"));
      p.payload.push_back(c);
    }
  }
  p.seed = seed;
  const auto* uni = dynamic_cast<const UnicycleModel*>(robots.front().setup.model.get());
  if (!uni)
    fail("plant",
         "mujoco drives unicycle robots only, robots[0] is " + robots.front().setup.model->name());
  p.drive.wheel_radius = uni->parameters().wheel_radius;
  p.drive.wheel_separation = uni->parameters().wheel_separation;
  try {
    p.validate(static_cast<int>(robots.size()));
  } catch (const InvalidArgument& e) {
    fail("plant", e.what());
  }
  try {
    s.plant = std::make_shared<const MujocoPlant>(p, static_cast<int>(robots.size()));
  } catch (const InvalidArgument& e) {
    fail(r.at("model"), e.what());
  }
#else
  (void)s;
  (void)robots;
  (void)seed;
  (void)origin;
  fail(r.at("type"),
       "mujoco: this build has no MuJoCo plant (install libmujoco-dev and "
       "configure with -DRENDEZVOUS_WITH_MUJOCO=ON)");
#endif
}

#ifdef RENDEZVOUS_WITH_MUJOCO
/// The plant block of the resolved scenario: the model as an absolute path (or
/// "default"), every impairment written out.
YAML::Node resolve_plant(const MujocoPlant& plant) {
  const MujocoPlantSettings& p = plant.settings();
  YAML::Node n(YAML::NodeType::Map);
  n["type"] = word("mujoco");
  n["model"] = p.model_file == MujocoPlant::default_model_file()
                   ? str("default")
                   : str(std::filesystem::absolute(p.model_file).string());
  n["timestep"] = num(p.timestep);
  n["motor_gain"] = numbers(p.motor_gain);
  n["motor_gain_std"] = num(p.motor_gain_std);
  n["motor_bias"] = numbers(p.motor_bias);
  n["motor_bias_std"] = num(p.motor_bias_std);
  n["wheel_radius_scale"] = numbers(p.wheel_radius_scale);
  n["wheel_radius_std"] = num(p.wheel_radius_std);
  n["floor_friction"] = num(p.floor_friction);
  YAML::Node payload(YAML::NodeType::Sequence);
  for (const PayloadChange& c : p.payload) {
    YAML::Node e(YAML::NodeType::Map);
    e["time"] = num(c.time);
    e["robot"] = integer(c.robot);
    e["mass"] = num(c.mass);
    payload.push_back(e);
  }
  n["payload"] = payload;
  return n;
}
#endif

// ---------------------------------------------------------------------------
// The resolved tree
// ---------------------------------------------------------------------------

const char* timing_name(ControllerTiming t) {
  return t == ControllerTiming::kContinuous ? "continuous" : "sampled";
}

/// The resolved tree of a scenario: what its file says, with every default and random
/// draw written out, read back from the setup itself (the models through their registry
/// entries), so a setup built in code has one as well (scenario_from_setup); `robots` and
/// `graph.edges` are ~, written from the setup (Scenario::resolved). `gains` are
/// controller.k_c and gamma (every robot's own are written too), `law` controller.law.
YAML::Node resolve(const Scenario& sc, const ControllerGains& gains, const std::string& law) {
  const SimulationSetup& s = sc.setup;
  YAML::Node root(YAML::NodeType::Map);
  root["name"] = str(sc.name);
  root["description"] = str(sc.description);
  root["seed"] = unsigned_integer(sc.seed);

  // The robots and the edges (10^5 and more entries) are left to the setup: emit_resolved()
  // writes them as text (resolved_text.hpp), resolved_tree() as nodes.
  root["robots"] = YAML::Node(YAML::NodeType::Null);
  YAML::Node graph = root["graph"];
  graph["type"] = word("edges");
  graph["edges"] = YAML::Node(YAML::NodeType::Null);
  graph["allow_disconnected"] = boolean(s.graph->options().allow_disconnected);

  YAML::Node c(YAML::NodeType::Map);
  c["k_c"] = num(gains.k_c);
  c["gamma"] = num(gains.gamma);
  c["timing"] = word(timing_name(s.controller.mode));
  c["rate_hz"] = num(s.controller.rate_hz);
  c["isolated"] = word(kIsolated[s.isolated == IsolatedPolicy::kDampToRest ? 0 : 1]);
  c["law"] = word(law);
  root["controller"] = c;

  YAML::Node sen(YAML::NodeType::Map);
  sen["delta"] = num(s.sensing.delta);
  sen["coincidence"] = word(kCoincidence[static_cast<std::size_t>(s.sensing.coincidence)]);
  sen["coincidence_radius"] = num(s.sensing.coincidence_radius);
  root["sensing"] = sen;

  YAML::Node in(YAML::NodeType::Map);
  in["type"] = word(s.integrator.kind == IntegratorKind::kRk4 ? "rk4" : "dopri5");
  in["step"] = num(s.integrator.step);
  in["rtol"] = num(s.integrator.rtol);
  in["atol"] = num(s.integrator.atol);
  in["min_step"] = num(s.integrator.min_step);
  in["max_step"] = num(s.integrator.max_step);
  root["integrator"] = in;

  YAML::Node sim(YAML::NodeType::Map);
  sim["duration"] = num(s.stop.duration);
  sim["output_rate_hz"] = num(s.output.rate_hz);
  sim["stop_after_rendezvous_s"] =
      s.stop.rendezvous_hold_s ? num(*s.stop.rendezvous_hold_s) : YAML::Node(YAML::NodeType::Null);
  sim["divergence_bound"] = num(s.stop.divergence_bound);
  root["simulation"] = sim;

  YAML::Node events(YAML::NodeType::Sequence);
  for (const RelocateEvent& e : s.events) {
    YAML::Node ev(YAML::NodeType::Map);
    ev["time"] = num(e.time);
    YAML::Node rel(YAML::NodeType::Map);
    rel["robot"] = integer(e.robot);
    rel["pose"] = numbers(e.pose);
    ev["relocate"] = rel;
    events.push_back(ev);
  }
  root["events"] = events;
  if (s.realism.active()) root["realism"] = resolve_realism(s.realism);
  if (!(s.bodies == BodySettings{})) root["bodies"] = resolve_bodies(s.bodies);
  if (s.safety.active()) root["safety"] = resolve_safety(s.safety);
#ifdef RENDEZVOUS_WITH_MUJOCO
  if (const auto* mj = dynamic_cast<const MujocoPlant*>(s.plant.get()))
    root["plant"] = resolve_plant(*mj);
#endif
  if (!(sc.limits == ScenarioLimits{})) {  // only raised or lowered limits are written
    YAML::Node lim(YAML::NodeType::Map);
    lim["steps"] = num(sc.limits.steps);
    lim["output_rows"] = num(sc.limits.output_rows);
    lim["robots"] = num(sc.limits.robots);
    lim["edges"] = num(sc.limits.edges);
    root["limits"] = lim;
  }
  return root;
}

// ---------------------------------------------------------------------------
// Overrides
// ---------------------------------------------------------------------------

struct PathStep {
  std::string key;  // empty for a pure index step
  std::optional<std::size_t> index;
};

std::vector<PathStep> parse_override_path(const std::string& path, const std::string& where) {
  std::vector<PathStep> steps;
  std::size_t pos = 0;
  const auto word_char = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  };
  while (true) {
    std::size_t start = pos;
    while (pos < path.size() && word_char(path[pos])) ++pos;
    if (pos == start) fail(where, "expected a key at position " + std::to_string(pos + 1));
    steps.push_back({path.substr(start, pos - start), std::nullopt});
    while (pos < path.size() && path[pos] == '[') {
      const std::size_t close = path.find(']', pos);
      if (close == std::string::npos) fail(where, "unclosed '['");
      const std::string digits = path.substr(pos + 1, close - pos - 1);
      const auto idx = parse_integer<std::size_t>(digits);
      if (!idx || digits.empty() || digits[0] == '+') {
        fail(where, "list index must be a non-negative integer, got " + quoted(digits));
      }
      steps.push_back({"", *idx});
      pos = close + 1;
    }
    if (pos == path.size()) break;
    if (path[pos] != '.') {
      fail(where, std::string("unexpected '") + path[pos] + "' at position " + std::to_string(pos + 1));
    }
    ++pos;
  }
  return steps;
}

void apply_override(YAML::Node& root, const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) {
    fail("--set " + text, "expected key.path=value (e.g. controller.k_c=2)");
  }
  const std::string path = text.substr(0, eq);
  const std::string where = "--set " + path;
  if (path.empty()) fail("--set " + text, "empty key path before '='");
  YAML::Node value;
  try {
    value = YAML::Load(text.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    fail(where, "malformed value " + quoted(text.substr(eq + 1)) + ": " + e.msg);
  }
  const std::vector<PathStep> steps = parse_override_path(path, where);

  YAML::Node cur;
  cur.reset(root);
  std::string walked;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const PathStep& step = steps[k];
    const bool last = k + 1 == steps.size();
    if (!step.index) {
      if (!present(cur)) cur = YAML::Node(YAML::NodeType::Map);
      if (!cur.IsMap()) {
        fail(where, (walked.empty() ? std::string("the scenario") : walked) + " is " + kind(cur) +
                        ", not a map");
      }
      walked = child(walked, step.key);
      if (last) {
        cur[step.key] = value;
        return;
      }
      YAML::Node next = cur[step.key];
      cur.reset(next);
    } else {
      const std::size_t i = *step.index;
      if (!present(cur)) {
        fail(where, walked + " does not exist, so it has no entry [" + std::to_string(i) + "]");
      }
      if (!cur.IsSequence()) {
        fail(where,
             walked + " is " + kind(cur) + ", not a list; cannot take [" + std::to_string(i) + "]");
      }
      if (i > cur.size()) {
        fail(where, "index " + std::to_string(i) + " out of range (" + walked + " has " +
                        std::to_string(cur.size()) + " entries)");
      }
      if (i == cur.size()) cur.push_back(YAML::Node(YAML::NodeType::Null));
      walked = item(walked, i);
      if (last) {
        cur[i] = value;
        return;
      }
      YAML::Node next = cur[i];
      cur.reset(next);
    }
  }
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot read scenario: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) fail(path, std::string("cannot read scenario: ") + std::strerror(errno));
  return ss.str();
}

}  // namespace

// ---------------------------------------------------------------------------
// Public API
// ---------------------------------------------------------------------------

const std::vector<ScenarioKeySet>& scenario_key_sets() {
  static const std::vector<ScenarioKeySet> sets = make_key_sets();
  return sets;
}

YAML::Node apply_overrides(const YAML::Node& root, const std::vector<std::string>& overrides) {
  YAML::Node tree = YAML::Clone(root);
  for (const std::string& o : overrides) apply_override(tree, o);
  return tree;
}

/// controller.law: every robot runs the registered law `law`. "adaptive" stays the
/// default (RobotSetup::law null), which the optimised engine also runs. "known" is
/// built with the robot's model parameters and starts theta_hat at them, so the
/// recorded theta_hat is the value the law uses.
void build_laws(const std::string& law, const SimulationSetup& s, std::vector<RobotBuild>& robots) {
  if (law == "adaptive") return;
  if (law == "kinematic") {
    if (s.realism.actuation.command != CommandPath::kVelocity)
      fail("controller.law",
           "'kinematic' commands a velocity, which only Section V's velocity "
           "path sends to a robot; set realism.actuation.command: velocity");
  }
  for (RobotBuild& b : robots) {
    const LawContext context{b.setup.model, b.setup.gains, s.isolated, b.setup.model->theta()};
    if (law == "known") b.setup.initial_theta_hat = b.setup.model->theta();
    b.setup.law = make_law(law, context);
  }
}

namespace {
/// parse_scenario() and parse_scenario_setup(): with_resolved says whether `resolved` is
/// written.
Scenario parse_tree(const YAML::Node& input, const std::vector<std::string>& overrides,
                    const std::string& origin, bool with_resolved) {
  const YAML::Node tree = apply_overrides(input, overrides);
  if (!present(tree)) fail(origin, "empty scenario (expected a map with team or robots)");
  if (!tree.IsMap()) fail(origin, "expected a map at the top level, got " + kind(tree));
  const MapReader root(tree, "", keys_at(""));
  Scenario sc;
  sc.name = root.text("name", stem_of(origin));
  check_name(sc.name, "name");
  sc.description = root.text("description", "");
  sc.seed = root.has("seed") ? read_uint64(root.get("seed"), "seed") : 0;

  SimulationSetup& s = sc.setup;
  sc.limits = parse_limits(section(root, "limits"));
  ControllerGains gains;
  std::string law;
  parse_controller(section(root, "controller"), s, gains, law);

  std::vector<RobotBuild> robots;
  if (root.has("team") && root.has("robots")) {
    fail("robots", "give either team (a generated team) or robots (an explicit list), not both");
  }
  if (root.has("team")) {
    robots = parse_team(root.get("team"), "team", gains, sc.seed, sc.limits);
  } else if (root.has("robots")) {
    const YAML::Node list = root.get("robots");
    if (!list.IsSequence() || list.size() == 0) {
      fail("robots", "expected a non-empty list of robots, got " + kind(list));
    }
    check_limit("robots", "a list of " + std::to_string(list.size()) + " robots",
                static_cast<double>(list.size()), "robots", "robots", sc.limits.robots);
    for (std::size_t i = 0; i < list.size(); ++i) {
      robots.push_back(parse_listed_robot(list[i], item("robots", i), i, gains));
    }
  } else {
    fail(origin, "missing team or robots (the robots of the scenario)");
  }
  std::map<std::string, std::size_t> names;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const auto [it, fresh] = names.emplace(robots[i].setup.name, i);
    if (!fresh) {
      fail(item("robots", i) + ".name",
           "duplicate name '" + it->first + "' (also robots[" + std::to_string(it->second) + "])");
    }
    const int d0 = robots.front().setup.model->num_dofs();
    const int d = robots[i].setup.model->num_dofs();
    if (d != d0) {
      fail(item("robots", i) + ".model",
           "has " + std::to_string(d) + " generalized coordinates but robots[0] has " +
               std::to_string(d0) + "; bearings of one team live in one R^d");
    }
  }

  s.graph = parse_graph(root.required("graph", "a map with type: " + join(kGraphTypes)), "graph", robots,
                        sc.seed, sc.limits);
  parse_sensing(section(root, "sensing"), s);
  parse_integrator(section(root, "integrator"), s);
  parse_simulation(section(root, "simulation"), s);
  if (root.has("events")) parse_events(root.get("events"), s, robots);
  if (root.has("realism")) parse_realism(root.get("realism"), s);
  if (root.has("bodies")) parse_bodies(root.get("bodies"), s);
  if (root.has("safety")) parse_safety(root.get("safety"), s);
  if (root.has("plant")) parse_plant(root.get("plant"), s, robots, sc.seed, origin);
  build_laws(law, s, robots);
  for (const RobotBuild& b : robots) s.robots.push_back(b.setup);
  s.realism.seed = sc.seed;  // noise, bias and dropout streams
  check_work(s, sc.limits);

  try {
    s.validate();
  } catch (const InvalidArgument& e) {
    throw ScenarioError(e.what());
  }
  if (with_resolved) sc.resolved = resolve(sc, gains, law);
  sc.warnings = body_warnings(s);
  return sc;
}
}  // namespace

Scenario parse_scenario(const YAML::Node& input, const std::vector<std::string>& overrides,
                        const std::string& origin) {
  return parse_tree(input, overrides, origin, true);
}

Scenario parse_scenario_setup(const YAML::Node& input, const std::vector<std::string>& overrides,
                              const std::string& origin) {
  return parse_tree(input, overrides, origin, false);
}

namespace {
/// controller.law of a setup built in code: the registered law every robot runs ("adaptive"
/// for robots without one), told by the law's type, not by its name() (a Python law may call
/// itself anything). Fails when the robots run different laws or one no scenario can name.
std::string law_of(const SimulationSetup& s) {
  std::optional<std::string> common;
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    const RobotSetup& r = s.robots[i];
    std::string name = "adaptive";
    if (r.law) {
      const LawContext context{r.model, r.gains, s.isolated, r.model->theta()};
      const auto same_type = [&](const LawRegistration& l) {
        try {
          const auto made = l.make(context);
          return made && typeid(*made) == typeid(*r.law);
        } catch (const InvalidArgument&) {  // a law this robot cannot run is not its law
          return false;
        }
      };
      const auto& laws = registered_laws();
      const auto it = std::find_if(laws.begin(), laws.end(), same_type);
      if (it == laws.end()) {
        fail(item("robots", i), "runs the law '" + printable(r.law->name(), 40) +
                                    "', which is not a registered law (" + join(law_names()) +
                                    "): no scenario file can name it");
      }
      name = it->name;
    }
    if (common && *common != name) {
      fail(item("robots", i), "runs the law '" + name + "' and robots[0] '" + *common +
                                  "': a scenario file gives every robot one controller.law");
    }
    common = name;
  }
  return common.value_or("adaptive");
}
}  // namespace

Scenario scenario_from_setup(SimulationSetup setup, std::string name, std::string description) {
  check_name(name, "name");
  try {
    setup.validate();
  } catch (const InvalidArgument& e) {
    throw ScenarioError(e.what());
  }
  Scenario sc;
  sc.name = std::move(name);
  sc.description = std::move(description);
  sc.seed = setup.realism.seed;
  sc.setup = std::move(setup);
  const std::string law = law_of(sc.setup);
  // controller.k_c and gamma: robots[0]'s (every robot's own gains are written as well).
  const ControllerGains gains = sc.setup.robots.front().gains;
  try {
    sc.resolved = resolve(sc, gains, law);
    const RobotModel* checked = nullptr;  // a generated team shares one model
    for (const RobotSetup& r : sc.setup.robots) {
      if (r.model.get() != checked) model_scenario_of(*r.model).resolve(*r.model);
      checked = r.model.get();
    }
  } catch (const std::logic_error& e) {  // a model its registry entry cannot write
    throw ScenarioError(std::string("scenario_from_setup: ") + e.what());
  }
  return sc;
}

namespace {
/// Where each document of a YAML stream starts, without building it. yaml-cpp 0.7's
/// LoadAll never returns on some malformed streams: a lone ',' is an endless run of
/// empty documents, all starting at the ',' (found by fuzz/scenario.cpp).
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& m) override { starts.push_back(m); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

std::string at_mark(const std::string& origin, const YAML::Mark& m) {
  return m.is_null() ? origin
                     : origin + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}
}  // namespace

YAML::Node load_scenario_yaml(const std::string& text, const std::string& origin) {
  DocumentStarts documents;
  YAML::Node first;
  try {
    // Two documents are enough to tell; one that starts where the previous one did
    // means the parser is stuck.
    std::istringstream in(text);
    YAML::Parser parser(in);
    while (documents.starts.size() < 2 && parser.HandleNextDocument(documents)) {
      const auto& s = documents.starts;
      if (s.size() == 2 && s[1].pos == s[0].pos) {
        const auto pos = static_cast<std::size_t>(std::max(s[1].pos, 0));
        throw ScenarioError(printable(at_mark(origin, s[1]) + ": malformed YAML: unexpected '" +
                                          text.substr(pos, 1) + "'",
                                      1000));
      }
    }
    if (documents.starts.size() == 1) first = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(printable(origin + ":" + std::to_string(e.mark.line + 1) + ":" +
                                      std::to_string(e.mark.column + 1) + ": malformed YAML: " + e.msg,
                                  1000));
  } catch (const YAML::Exception& e) {
    throw ScenarioError(printable(origin + ": malformed YAML: " + e.msg, 1000));
  }
  if (documents.starts.size() > 1) {
    fail(at_mark(origin, documents.starts[1]),
         "a second YAML document (a scenario file holds one; remove the '---' "
         "separator or split the file)");
  }
  return first;
}

Scenario parse_scenario_text(const std::string& text, const std::vector<std::string>& overrides,
                             const std::string& origin) {
  return parse_scenario(load_scenario_yaml(text, origin), overrides, origin);
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  return parse_scenario_text(read_file(path), overrides, path);
}

namespace {
/// The scenario whose resolved tree is written for `scenario`: itself, or, for one put
/// together in code (an empty `resolved`), scenario_from_setup() of its setup.
Scenario resolvable(const Scenario& scenario) {
  return scenario_from_setup(scenario.setup, scenario.name.empty() ? "in_code" : scenario.name,
                             scenario.description);
}

/// `map[key]` is there and ~: a list resolve() leaves to the setup.
bool left_to_setup(const YAML::Node& map, const char* key) {
  return map.IsMap() && map[key].IsDefined() && map[key].IsNull();
}

/// A copy of the scenario's resolved tree with the lists left to the setup put in.
YAML::Node filled(const Scenario& scenario) {
  YAML::Node tree = YAML::Clone(scenario.resolved);
  if (left_to_setup(tree, "robots")) put_robots(tree["robots"], scenario.setup.robots);
  if (tree.IsMap() && left_to_setup(tree["graph"], "edges"))
    put_edges(tree["graph"]["edges"], scenario.setup.graph->edges());
  return tree;
}
}  // namespace

YAML::Node resolved_tree(const Scenario& scenario) {
  return present(scenario.resolved) ? filled(scenario) : filled(resolvable(scenario));
}

std::string emit_resolved(const Scenario& scenario) {
  std::optional<Scenario> in_code;
  if (!present(scenario.resolved)) {  // a Scenario put together in code: resolve its setup
    try {
      in_code = resolvable(scenario);
    } catch (const ScenarioError& e) {
      return "# This run was set up in code, and no scenario file can reproduce it:\n# " +
             printable(e.what(), 300) + "\n~\n";
    }
  }
  const Scenario& sc = in_code ? *in_code : scenario;
  // Straight from the setup; what only the Emitter writes goes through the filled tree.
  std::optional<std::string> text = resolved_text(sc.resolved, sc.setup);
  if (!text) text = yaml_text(filled(sc));
  return "# Resolved scenario (docs/scenario-format.md): every default and every random draw\n"
         "# is explicit. Running it again reproduces the run bit for bit.\n" +
         *text + "\n";
}

std::string summarize_scenario(const Scenario& scenario) {
  const SimulationSetup& s = scenario.setup;
  std::map<std::string, int> counts;
  std::vector<std::string> order;
  for (const RobotSetup& r : s.robots) {
    if (counts[r.model->name()]++ == 0) order.push_back(r.model->name());
  }
  std::string models;
  if (order.size() == 1) {
    models = order.front();
  } else {
    for (const std::string& m : order) {
      if (!models.empty()) models += ", ";
      models += std::to_string(counts[m]) + " " + m;
    }
  }
  std::ostringstream os;
  os << s.robots.size() << (s.robots.size() == 1 ? " robot (" : " robots (") << models
     << "), d = " << s.robots.front().model->num_dofs() << ", " << describe(*s.graph) << ", delta "
     << format_double(s.sensing.delta) << ", ";
  bool uniform = true;
  for (const RobotSetup& r : s.robots) {
    uniform = uniform && r.gains.k_c == s.robots.front().gains.k_c &&
              r.gains.gamma == s.robots.front().gains.gamma;
  }
  if (uniform) {
    os << "k_c " << format_double(s.robots.front().gains.k_c) << ", gamma "
       << format_double(s.robots.front().gains.gamma) << ", ";
  } else {
    os << "per-robot gains, ";
  }
  if (s.robots.front().law) os << "law " << s.robots.front().law->name() << ", ";
  os << (s.integrator.kind == IntegratorKind::kRk4 ? "rk4 step " : "dopri5 initial step ")
     << format_double(s.integrator.step) << " s, " << format_double(s.stop.duration) << " s, "
     << s.events.size() << (s.events.size() == 1 ? " event" : " events");
  return os.str();
}

}  // namespace rendezvous
