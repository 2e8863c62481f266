#pragma once

// The text of a resolved scenario whose two long lists are left to its setup (private to
// src/io). resolve() writes `robots` and `graph.edges` as ~: for 10^5 robots a yaml-cpp
// node per value (about 30 per robot) was most of the parse, of writing scenario.yaml and
// of freeing the scenario (bench/README.md session 13). They are written here, straight
// from the setup, as yaml_text() writes the tree that resolved_tree() fills in.

#include <optional>
#include <string>

#include <yaml-cpp/yaml.h>

#include "rendezvous/sim/simulation_setup.hpp"
#include "text_writer.hpp"

namespace rendezvous::io_detail {

/// yaml_text() of `tree` (resolve()'s), with a `robots: ~` written as the list of
/// `setup.robots` and a `graph.edges: ~` as the edges of `setup.graph`, byte for byte the
/// text of the tree with those lists put in (put_robots(), put_edges()). nullopt when
/// anything in it is left to the Emitter (the caller then emits the filled tree).
std::optional<std::string> resolved_text(const YAML::Node& tree, const SimulationSetup& setup);

/// The robots list of the resolved tree (`name`, `model` through its registry entry,
/// `initial_state`, `theta_hat`, `gains`, `footprint`), written into `list` in place.
void put_robots(YAML::Node list, const std::vector<RobotSetup>& robots);
/// The graph's edge list of the resolved tree, `[i, j, weight]` each, written into `edges`.
void put_edges(YAML::Node edges, const std::vector<Edge>& edge_list);

}  // namespace rendezvous::io_detail
