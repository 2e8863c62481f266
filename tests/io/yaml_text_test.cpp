// yaml_text() against yaml-cpp's Emitter (yaml_text_by_emitter), on every shipped
// scenario's resolved tree and on trees with what resolve() does not write.
#include "rendezvous/io/yaml_text.hpp"

#include <algorithm>
#include <filesystem>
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

TEST(YamlText, MatchesTheEmitterOnEveryShippedScenario) {
  std::vector<std::string> files;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(RENDEZVOUS_SOURCE_DIR) + "/scenarios"))
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty());
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    expect_same_text(load_scenario(file).resolved);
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
  expect_same_text(sc.resolved);
  EXPECT_NE(yaml_text(sc.resolved).find("\\\"quoted\\\""), std::string::npos);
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
