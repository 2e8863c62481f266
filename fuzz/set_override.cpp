// `--set key.path=value` overrides (docs/scenario-format.md): each line of the input
// is one override, applied to a shipped scenario (scenarios/robustness.yaml, which
// has a team, realism and events). They are refused with one ScenarioError, or the
// scenario they make parses, validates and round-trips like any scenario file.

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_check.hpp"
#include "rendezvous/io/scenario.hpp"

namespace {
YAML::Node base;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  base = rendezvous::load_scenario_yaml(
      [] {
        std::ifstream in(RENDEZVOUS_SOURCE_DIR "/scenarios/robustness.yaml");
        std::ostringstream os;
        os << in.rdbuf();
        return os.str();
      }(),
      "robustness.yaml");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rendezvous;
  std::vector<std::string> overrides;
  std::istringstream lines(std::string(reinterpret_cast<const char*>(data), size));
  for (std::string line; std::getline(lines, line);) overrides.push_back(line);
  Scenario scenario;
  try {
    scenario = parse_scenario(base, overrides, "robustness.yaml");
  } catch (const ScenarioError&) {
    return 0;
  }
  const std::string resolved = emit_resolved(scenario);
  Scenario again;
  try {
    again = parse_scenario_text(resolved, {}, "resolved.yaml");
  } catch (const ScenarioError& e) {
    fuzz::finding(std::string("the resolved scenario does not parse again: ") + e.what());
  }
  fuzz::check(emit_resolved(again) == resolved, "the resolved scenario changes when parsed again");
  return 0;
}
