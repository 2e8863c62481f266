// docs/scenario-format.md against the parser: every key the parser accepts is in
// the key table of its map, and every key a table lists is accepted there. The
// accepted keys come from rendezvous::scenario_key_sets(), the lists the parser
// itself checks keys against; the tables are the ones marked
// `<!-- keys: PATH [TYPE ...] -->` (TYPE `*`: every type the parser has for PATH)
// or `<!-- keys by type: PATH -->` (first column the type, second its keys).

#include <algorithm>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/io/scenario.hpp"

namespace rendezvous {
namespace {

using Key = std::tuple<std::string, std::string, std::string>;  // path, type, key

std::string describe(const Key& k) {
  const auto& [path, variant, key] = k;
  return (path.empty() ? "(top level)" : path) + (variant.empty() ? "" : " [" + variant + "]") + ": " +
         key;
}

std::vector<std::string> split_cells(const std::string& row) {
  std::vector<std::string> cells;
  std::string cell;
  for (std::size_t k = 1; k < row.size(); ++k) {  // row starts with '|'
    if (row[k] == '\\' && k + 1 < row.size()) {
      cell += row[++k];
    } else if (row[k] == '|') {
      cells.push_back(cell);
      cell.clear();
    } else {
      cell += row[k];
    }
  }
  return cells;
}

std::vector<std::string> backticked(const std::string& cell) {
  static const std::regex word("`([^`]+)`");
  std::vector<std::string> out;
  for (auto it = std::sregex_iterator(cell.begin(), cell.end(), word); it != std::sregex_iterator();
       ++it) {
    out.push_back((*it)[1]);
  }
  return out;
}

std::set<Key> accepted_keys() {
  std::set<Key> out;
  for (const ScenarioKeySet& s : scenario_key_sets()) {
    for (const std::string& k : s.keys) out.insert({s.path, s.variant, k});
  }
  return out;
}

std::vector<std::string> variants_of(const std::string& path) {
  std::vector<std::string> out;
  for (const ScenarioKeySet& s : scenario_key_sets()) {
    if (s.path == path) out.push_back(s.variant);
  }
  return out;
}

struct DocKeys {
  std::set<Key> keys;
  std::vector<std::string> problems;  // markers that name no map of the parser, empty tables
};

DocKeys documented_keys(const std::string& file) {
  std::ifstream in(file);
  EXPECT_TRUE(in) << "cannot read " << file;
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  static const std::regex marker(R"(^<!-- keys( by type)?:\s*(.*?)\s*-->$)");
  DocKeys doc;
  for (std::size_t n = 0; n < lines.size(); ++n) {
    std::smatch m;
    if (!std::regex_match(lines[n], m, marker)) continue;
    const bool by_type = m[1].matched;
    std::istringstream words(m[2].str());
    std::string path;  // no word: the top level
    words >> path;
    std::vector<std::string> variants;
    for (std::string w; words >> w;) variants.push_back(w);
    if (variants.size() == 1 && variants[0] == "*") variants = variants_of(path);
    if (variants.empty()) variants.push_back("");
    const std::vector<std::string> known = variants_of(path);
    for (const std::string& v : variants) {
      if (!by_type && std::find(known.begin(), known.end(), v) == known.end()) {
        doc.problems.push_back("line " + std::to_string(n + 1) + ": the parser has no map '" + path +
                               "' [" + v + "]");
      }
    }
    // The table: the header row, the separator row, then the rows up to a non-table line.
    std::size_t row = n + 1;
    while (row < lines.size() && lines[row].empty()) ++row;
    row += 2;
    const std::size_t first = row;
    for (; row < lines.size() && lines[row].starts_with("|"); ++row) {
      const std::vector<std::string> cells = split_cells(lines[row]);
      if (by_type) {
        const std::vector<std::string> type = backticked(cells.at(0));
        if (type.size() != 1) {
          doc.problems.push_back("line " + std::to_string(row + 1) + ": expected one `type`");
          continue;
        }
        for (const std::string& k : backticked(cells.at(1))) doc.keys.insert({path, type[0], k});
      } else {
        for (const std::string& k : backticked(cells.at(0))) {
          for (const std::string& v : variants) doc.keys.insert({path, v, k});
        }
      }
    }
    if (row == first) doc.problems.push_back("line " + std::to_string(n + 1) + ": no table follows");
  }
  return doc;
}

TEST(ScenarioFormatDoc, EveryAcceptedKeyIsDocumentedAndEveryDocumentedKeyIsAccepted) {
  const DocKeys doc = documented_keys(std::string(RENDEZVOUS_SOURCE_DIR) + "/docs/scenario-format.md");
  for (const std::string& p : doc.problems) ADD_FAILURE() << "docs/scenario-format.md " << p;
  const std::set<Key> accepted = accepted_keys();
  ASSERT_GT(accepted.size(), 100u);  // the parser's lists are there at all
  for (const Key& k : accepted) {
    EXPECT_TRUE(doc.keys.count(k)) << "accepted but not in docs/scenario-format.md: " << describe(k);
  }
  for (const Key& k : doc.keys) {
    EXPECT_TRUE(accepted.count(k)) << "in docs/scenario-format.md but not accepted: " << describe(k);
  }
}

TEST(ScenarioFormatDoc, TopLevelTableListsRealismAndSweep) {
  const DocKeys doc = documented_keys(std::string(RENDEZVOUS_SOURCE_DIR) + "/docs/scenario-format.md");
  EXPECT_TRUE(doc.keys.count({"", "", "realism"}));
  EXPECT_TRUE(doc.keys.count({"", "", "sweep"}));
}

// The listing is what the parser checks: a key from it parses, one not in it fails.
TEST(ScenarioKeySets, AreTheListsTheParserChecksAgainst) {
  const std::string base =
      "robots:\n  - {model: {type: point_mass}, initial_pose: [0, 0]}\n"
      "  - {model: {type: point_mass}, initial_pose: [1, 0]}\ngraph: {type: path}\n";
  for (const ScenarioKeySet& s : scenario_key_sets()) {
    if (s.path != "controller" && s.path != "simulation") continue;
    for (const std::string& k : s.keys) {
      EXPECT_NO_THROW(parse_scenario_text(base, {s.path + "." + k + "="})) << s.path << "." << k;
    }
    EXPECT_THROW(parse_scenario_text(base, {s.path + ".not_a_key=1"}), ScenarioError);
  }
}

}  // namespace
}  // namespace rendezvous
