// yaml_text() against yaml-cpp's Emitter (yaml_text_by_emitter), on every shipped
// scenario's resolved tree and on trees with what resolve() does not write.
#include "rendezvous/io/yaml_text.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/io/scenario.hpp"

namespace rendezvous {
namespace {

const char* const kStr = "tag:yaml.org,2002:str";

YAML::Node quoted(const std::string& s) {
  YAML::Node n(s);
  n.SetTag(kStr);
  return n;
}

void expect_same_text(const YAML::Node& tree) { EXPECT_EQ(yaml_text(tree), yaml_text_by_emitter(tree)); }

std::vector<std::string> shipped_scenarios() {
  std::vector<std::string> files;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(RENDEZVOUS_SOURCE_DIR) + "/scenarios"))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  EXPECT_FALSE(files.empty());
  return files;
}

std::string read(const std::string& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(YamlText, MatchesTheEmitterOnEveryShippedScenario) {
  for (const std::string& file : shipped_scenarios()) {
    SCOPED_TRACE(file);
    expect_same_text(resolved_tree(load_scenario(file)));
  }
}

TEST(YamlText, MatchesTheEmitterOnAGeneratedTeamWithEventsAndBodies) {
  const Scenario sc = parse_scenario_text(R"(
name: team
description: "a \"quoted\" word, a back\\slash, a tab\t, a line\nbreak and caf\u00e9"
team: {count: 5, model: {type: unicycle}, initial: {random: {min: [-1, -1], max: [1, 1]}}, footprint: 0.1}
graph: {type: complete}
events: [{time: 1, relocate: {robot: 2, pose: [0.5, 0.25, 3]}}]
)");
  expect_same_text(resolved_tree(sc));
  EXPECT_NE(yaml_text(resolved_tree(sc)).find("\\\"quoted\\\""), std::string::npos);
}

const char* const kHeader =
    "# Resolved scenario (docs/scenario-format.md): every default and every random draw\n"
    "# is explicit. Running it again reproduces the run bit for bit.\n";

/// What emit_resolved() writes, the robots and the edges straight from the setup: the
/// Emitter's text of the tree with them put in (resolved_tree()).
void expect_emitter_text(const Scenario& sc) {
  EXPECT_EQ(emit_resolved(sc), kHeader + yaml_text_by_emitter(resolved_tree(sc)) + "\n");
}

TEST(EmitResolved, WritesTheRobotsAndEdgesAsTheEmitterWritesTheFilledTreeForEveryShippedScenario) {
  for (const std::string& file : shipped_scenarios()) {
    SCOPED_TRACE(file);
    const Scenario sc = load_scenario(file);
    ASSERT_TRUE(sc.resolved["robots"].IsNull());  // left to the setup
    expect_emitter_text(sc);
    // Without a tree (parse_scenario_setup, as a sweep's runs): resolved from the setup.
    const Scenario part = parse_scenario_setup(load_scenario_yaml(read(file), file), {}, file);
    ASSERT_TRUE(part.resolved.IsNull());
    expect_emitter_text(part);
  }
}

TEST(EmitResolved, WritesAGeneratedTeamWithFootprintsAsTheEmitterDoes) {
  // One model shared by the team (its block written once), footprints, 3-D poses.
  const Scenario sc = parse_scenario_text(R"(
name: team3
team: {count: 7, model: {type: point_mass, dim: 3, drag: 0.5, drag_unknown: true},
       initial: {random: {min: [-1, -1, -1], max: [1, 1, 1]}}, footprint: 0.01}
graph: {type: knn, k: 2, allow_disconnected: true}
)");
  expect_emitter_text(sc);
  expect_emitter_text(scenario_from_setup(sc.setup, "in_code"));
}

TEST(EmitResolved, LeavesATreeWithWhatOnlyTheEmitterWritesToTheEmitterWithTheListsPutIn) {
  Scenario sc = parse_scenario_text(R"(
name: team
team: {count: 3, model: {type: unicycle}, initial: {random: {min: [-1, -1], max: [1, 1]}}}
graph: {type: complete}
)");
  sc.resolved = YAML::Clone(sc.resolved);
  sc.resolved["note"] = std::string("a b");  // a plain scalar that is not a word: the Emitter's
  const std::string text = emit_resolved(sc);
  EXPECT_NE(text.find("  - name: \"robot_2\"\n    model:\n      type: unicycle\n"), std::string::npos)
      << text;
  EXPECT_NE(text.find("  edges:\n    - [0, 1, 1]\n"), std::string::npos) << text;
  expect_emitter_text(sc);
}

TEST(EmitResolved, WritesTheRobotsAndEdgesOfMixedListedRobotsAsBefore) {
  // The text 556d1a0 (main before the robots and edges were left to the setup) wrote,
  // from "robots:" to "controller:": per-robot gains and footprint, two models, an edge
  // weight left to its default.
  const Scenario sc = parse_scenario_text(R"(name: small
description: "two kinds"
seed: 3
robots:
  - {name: a, model: {type: point_mass, dim: 2, mass: 2.5, drag: 0.25}, initial_state: [0.1, 0.2, 0, 0], footprint: 0.05, gains: {k_c: 3}}
  - {name: b.2-x, model: {type: unicycle}, initial_pose: [1, -1, 0.5]}
  - {name: c, model: {type: point_mass, dim: 2}, initial_state: [-1, 1e-7, 0, 0]}
graph: {type: edges, edges: [[0, 1, 0.5], [1, 2]]}
)");
  const std::string text = emit_resolved(sc);
  const std::size_t from = text.find("robots:\n");
  const std::size_t to = text.find("controller:\n");
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  EXPECT_EQ(text.substr(from, to - from), R"(robots:
  - name: "a"
    model:
      type: point_mass
      dim: 2
      mass: 2.5
      gravity: 0
      drag: 0.25
      drag_unknown: false
    initial_state: [0.1, 0.2, 0, 0]
    theta_hat: [0, 0]
    gains:
      k_c: 3
      gamma: 0.5
    footprint: 0.05
  - name: "b.2-x"
    model:
      type: unicycle
      mass: 1
      inertia: 0.0024500000000000004
      head_offset: 0.1
      wheel_separation: 0.16
      wheel_radius: 0.033
      max_linear_speed: 0.22
      max_angular_speed: 2.84
    initial_state: [1, -1, 0.5, 0, 0]
    theta_hat: [0, 0]
    gains:
      k_c: 5
      gamma: 0.5
  - name: "c"
    model:
      type: point_mass
      dim: 2
      mass: 1
      gravity: 0
      drag: 0
      drag_unknown: false
    initial_state: [-1, 1e-07, 0, 0]
    theta_hat: [0]
    gains:
      k_c: 5
      gamma: 0.5
graph:
  type: edges
  edges:
    - [0, 1, 0.5]
    - [1, 2, 1]
  allow_disconnected: false
)");
  expect_emitter_text(sc);
}

TEST(YamlText, LeavesWhatResolveDoesNotWriteToTheEmitter) {
  YAML::Node tree(YAML::NodeType::Map);
  tree["words"] = quoted("plain");
  tree["spaced"] = std::string("a b");      // plain scalar that is not a word
  tree["null_word"] = std::string("null");  // would read back as null
  tree["dash"] = std::string("-");
  tree["empty"] = std::string("");
  tree["list"].push_back(std::string("x: y"));  // flow context
  tree["nothing"] = YAML::Node(YAML::NodeType::Null);
  tree["none"] = YAML::Node(YAML::NodeType::Sequence);
  tree["empty_map"] = YAML::Node(YAML::NodeType::Map);
  YAML::Node nested(YAML::NodeType::Sequence);
  YAML::Node inner(YAML::NodeType::Sequence);
  inner.push_back(YAML::Node(YAML::NodeType::Sequence));
  nested.push_back(inner);
  tree["nested"] = nested;
  for (const char* key : {"words", "spaced", "null_word", "dash", "empty", "list", "nothing", "none",
                          "empty_map", "nested"}) {
    SCOPED_TRACE(key);
    YAML::Node one(YAML::NodeType::Map);
    one[key] = tree[key];
    one["after"] = std::string("1");
    expect_same_text(one);
  }
  expect_same_text(tree);
  YAML::Node list(YAML::NodeType::Sequence);  // a tree that is not a map
  list.push_back(std::string("1"));
  expect_same_text(list);
}

TEST(YamlText, WritesListsOfMapsAndNullEntries) {
  YAML::Node tree(YAML::NodeType::Map);
  YAML::Node items = tree["items"];
  items[0]["a"] = std::string("1");
  items[0]["b"]["c"] = std::string("-2.5e-07");
  items[0]["b"]["d"][0] = std::string("true");
  items[1] = YAML::Node(YAML::NodeType::Null);
  items[2] = quoted("s");
  items[3][0] = std::string("0");
  tree["last"] = std::string("x");
  expect_same_text(tree);
}

}  // namespace
}  // namespace rendezvous
