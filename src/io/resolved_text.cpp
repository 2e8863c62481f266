// The resolved scenario's robots and edges written from the setup (resolved_text.hpp).
#include "resolved_text.hpp"

#include <string_view>

#include "model_scenario.hpp"
#include "number_format.hpp"
#include "scenario_reader.hpp"

namespace rendezvous::io_detail {
namespace {

void number(TextWriter& w, double v) {
  char buffer[kMaxDouble];
  w.plain(std::string_view(buffer, static_cast<std::size_t>(write_double(buffer, v) - buffer)));
}

/// " [a, b, c]\n": a list of numbers in flow style (numbers()).
void number_list(TextWriter& w, const Eigen::VectorXd& v) {
  w.raw(" [");
  for (Eigen::Index k = 0; k < v.size(); ++k) {
    if (k > 0) w.raw(", ");
    number(w, v[k]);
  }
  w.raw("]\n");
}

/// "key: value\n" of a number at column `indent`.
void number_entry(TextWriter& w, std::string_view key, double v, std::size_t indent) {
  w.key(key, indent);
  w.raw(" ");
  number(w, v);
  w.raw("\n");
}

/// What follows "robots:": the block list of put_robots() at column 2, its entries' keys at 4.
bool write_robots(TextWriter& w, const std::vector<RobotSetup>& robots) {
  if (robots.empty()) {
    w.raw(" []\n");
    return w.ok();
  }
  w.raw("\n");
  // A generated team shares one model: its block is written once and copied.
  const RobotModel* cached = nullptr;
  std::string model_text;
  for (const RobotSetup& b : robots) {
    w.raw("  - ");
    w.key("name", 4, true);
    w.raw(" ");
    w.quoted(b.name);
    w.raw("\n");
    w.key("model", 4);
    if (b.model.get() != cached) {
      TextWriter m;
      m.raw("\n");
      m.block_map(model_scenario_of(*b.model).resolve(*b.model), 6, false);
      if (!m.ok()) return false;
      model_text = std::move(m.text());
      cached = b.model.get();
    }
    w.raw(model_text);
    w.key("initial_state", 4);
    number_list(w, b.initial_state);
    w.key("theta_hat", 4);
    number_list(w, b.initial_theta_hat);
    w.key("gains", 4);
    w.raw("\n");
    number_entry(w, "k_c", b.gains.k_c, 6);
    number_entry(w, "gamma", b.gains.gamma, 6);
    if (b.footprint_radius) number_entry(w, "footprint", *b.footprint_radius, 4);
    if (!w.ok()) return false;
  }
  return true;
}

/// What follows "edges:" of the graph: the block list of put_edges() at column 4.
bool write_edges(TextWriter& w, const std::vector<Edge>& edges) {
  if (edges.empty()) {
    w.raw(" []\n");
    return w.ok();
  }
  w.raw("\n");
  std::string line;
  for (const Edge& e : edges) {
    line = "    - [";
    append_int(line, e.i);
    line += ", ";
    append_int(line, e.j);
    line += ", ";
    w.raw(line);
    number(w, e.weight);
    w.raw("]\n");
  }
  return w.ok();
}

}  // namespace

std::optional<std::string> resolved_text(const YAML::Node& tree, const SimulationSetup& setup) {
  if (!tree.IsMap() || tree.size() == 0) return std::nullopt;
  TextWriter w;
  for (auto it = tree.begin(); it != tree.end(); ++it) {
    if (!it->first.IsScalar()) return std::nullopt;
    const std::string key = it->first.Scalar();
    const YAML::Node value = it->second;  // a handle: it-> is a temporary
    if (key == "robots" && value.IsNull()) {
      w.key(key, 0);
      if (!write_robots(w, setup.robots)) return std::nullopt;
    } else if (key == "graph" && value.IsMap() && value["edges"].IsDefined() &&
               value["edges"].IsNull()) {
      w.key(key, 0);
      w.raw("\n");
      for (auto g = value.begin(); g != value.end() && w.ok(); ++g) {
        if (!g->first.IsScalar()) return std::nullopt;
        if (g->first.Scalar() == "edges") {
          w.key("edges", 2);
          if (!write_edges(w, setup.graph->edges())) return std::nullopt;
        } else {
          w.entry(g->first.Scalar(), g->second, 2);
        }
      }
    } else {
      w.entry(key, value, 0);
    }
    if (!w.ok()) return std::nullopt;
  }
  std::string& text = w.text();
  text.pop_back();  // the Emitter ends without the last line's newline
  return std::move(text);
}

void put_robots(YAML::Node list, const std::vector<RobotSetup>& robots) {
  if (robots.empty()) list = YAML::Node(YAML::NodeType::Sequence);
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const RobotSetup& b = robots[i];
    YAML::Node r = list[i];
    put_str(r["name"], b.name);
    put_tree(r["model"], model_scenario_of(*b.model).resolve(*b.model));
    put_numbers(r["initial_state"], b.initial_state);
    put_numbers(r["theta_hat"], b.initial_theta_hat);
    YAML::Node g = r["gains"];
    put_num(g["k_c"], b.gains.k_c);
    put_num(g["gamma"], b.gains.gamma);
    if (b.footprint_radius) put_num(r["footprint"], *b.footprint_radius);
  }
}

void put_edges(YAML::Node edges, const std::vector<Edge>& edge_list) {
  if (edge_list.empty()) edges = YAML::Node(YAML::NodeType::Sequence);
  for (std::size_t k = 0; k < edge_list.size(); ++k) {
    YAML::Node entry = edges[k];
    put_integer(entry[0], edge_list[k].i);
    put_integer(entry[1], edge_list[k].j);
    put_num(entry[2], edge_list[k].weight);
  }
}

}  // namespace rendezvous::io_detail
