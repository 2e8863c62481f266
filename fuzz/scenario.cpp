// Scenario loader (docs/scenario-format.md): any bytes as a scenario file. A file is
// refused with one ScenarioError, or it parses, validates and resolves, and then the
// resolved scenario written back (emit_resolved, what `run` saves as scenario.yaml)
// parses again to the very same resolved scenario.

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "rendezvous/io/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rendezvous;
  const std::string text(reinterpret_cast<const char*>(data), size);
  Scenario scenario;
  try {
    scenario = parse_scenario_text(text, {}, "fuzz.yaml");
  } catch (const ScenarioError&) {
    return 0;  // refused: the expected outcome for most inputs
  }
  const std::string resolved = emit_resolved(scenario);
  Scenario again;
  try {
    again = parse_scenario_text(resolved, {}, "resolved.yaml");
  } catch (const ScenarioError& e) {
    fuzz::finding(std::string("the resolved scenario does not parse again: ") + e.what() + "\n" +
                  resolved);
  }
  fuzz::check(emit_resolved(again) == resolved,
              "the resolved scenario changes when parsed again:\n" + resolved);
  fuzz::check(summarize_scenario(again) == summarize_scenario(scenario),
              "the summary changes on the round trip");
  return 0;
}
