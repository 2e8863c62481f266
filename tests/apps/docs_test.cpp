// docs/cli.md and the README against the code: the options each usage line of
// docs/cli.md lists are the options the command's --help lists, and every build
// option of the CMakeLists.txt files is in the README.

#include <filesystem>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_fixture.hpp"

namespace {

using namespace rendezvous::cli_testing;

std::set<std::string> long_flags(const std::string& text) {
  static const std::regex flag(R"((^|[^-\w])(--[a-z][a-z0-9-]*))");
  std::set<std::string> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), flag); it != std::sregex_iterator();
       ++it) {
    out.insert((*it)[2]);
  }
  return out;
}

/// The options of a command's --help: the first column of its option lines
/// ("  -q,--quiet    No progress ..."), not the words of the descriptions.
std::set<std::string> help_flags(const std::string& help) {
  std::set<std::string> out;
  std::istringstream in(help);
  for (std::string line; std::getline(in, line);) {
    const std::size_t start = line.find_first_not_of(' ');
    if (start == std::string::npos || line[start] != '-') continue;
    const std::string names = line.substr(start, line.find("  ", start) - start);
    for (const std::string& f : long_flags(names)) out.insert(f);
  }
  return out;
}

/// The synopsis line of docs/cli.md for `rendezvous <command>`.
std::string usage_line(const std::string& command) {
  std::istringstream doc(read(fs::path(RENDEZVOUS_SOURCE_DIR) / "docs/cli.md"));
  for (std::string line; std::getline(doc, line);) {
    if (line.starts_with("rendezvous " + command + " ")) return line;
  }
  return "";
}

TEST_F(CliTest, DocsCliUsageLinesListTheOptionsOfEachCommand) {
  for (const char* command :
       {"run", "validate", "sweep", "sweep-merge", "sweep-submit", "sweep-status"}) {
    const std::string usage = usage_line(command);
    ASSERT_FALSE(usage.empty()) << "docs/cli.md has no usage line for " << command;
    std::set<std::string> documented = long_flags(usage);
    std::set<std::string> accepted = help_flags(run({command, "--help"}).out);
    accepted.erase("--help");
    EXPECT_EQ(documented, accepted) << "docs/cli.md: " << usage;
  }
  // plot's options are the plotting package's (docs/figures.md); what the usage
  // line lists must at least exist.
  const std::set<std::string> plot = help_flags(run({"plot", "--help"}).out);
  for (const std::string& f : long_flags(usage_line("plot"))) {
    EXPECT_TRUE(plot.count(f)) << "docs/cli.md lists plot " << f << ", which plot rejects";
  }
}

TEST(ReadmeDocs, ListsEveryBuildOption) {
  const fs::path root(RENDEZVOUS_SOURCE_DIR);
  const std::string readme = read(root / "README.md");
  static const std::regex option(R"(option\(\s*(RENDEZVOUS_\w+))");
  static const std::regex cache(R"(set\(\s*(RENDEZVOUS_\w+)[^)]*\bCACHE\b)");
  std::set<std::string> options;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    const fs::directory_entry& e = *it;
    const std::string name = e.path().filename().string();
    if (e.is_directory() &&
        (name.starts_with("build") || name.starts_with("out") || name.starts_with("."))) {
      it.disable_recursion_pending();  // build trees, run outputs, .git
      continue;
    }
    if (name != "CMakeLists.txt") continue;
    const std::string text = read(e.path());
    for (const std::regex* r : {&option, &cache}) {
      for (auto m = std::sregex_iterator(text.begin(), text.end(), *r); m != std::sregex_iterator();
           ++m) {
        options.insert((*m)[1]);
      }
    }
  }
  EXPECT_TRUE(options.count("RENDEZVOUS_BUILD_DEPLOY"));
  for (const std::string& o : options) {
    EXPECT_NE(readme.find("`" + o + "`"), std::string::npos) << "README.md does not list " << o;
  }
}

TEST(ReadmeDocs, LibrarySnippetLinksWhatItsExampleUses) {
  const std::string readme = read(fs::path(RENDEZVOUS_SOURCE_DIR) / "README.md");
  // The snippet's example loads a scenario, which is rendezvous::io.
  const std::size_t snippet = readme.find("find_package(rendezvous REQUIRED)");
  ASSERT_NE(snippet, std::string::npos);
  const std::size_t end = readme.find("## ", snippet);
  const std::string section = readme.substr(snippet, end - snippet);
  EXPECT_NE(section.find("load_scenario"), std::string::npos) << section;
  EXPECT_NE(section.find("target_link_libraries(my_target PRIVATE rendezvous::io)"), std::string::npos)
      << section;
  EXPECT_NE(section.find("examples/"), std::string::npos) << section;
}

}  // namespace
