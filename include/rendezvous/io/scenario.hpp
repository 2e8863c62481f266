#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "rendezvous/error.hpp"
#include "rendezvous/sim/simulation_setup.hpp"

namespace rendezvous {

/// A scenario file is invalid: malformed YAML, an unknown key, a bad value or a
/// bad --set override. The message is one line that names where and why, e.g.
/// "controller.k_c: must be > 0, got -1" or
/// "scenario.yaml:3:5: malformed YAML: illegal map value".
class ScenarioError : public InvalidArgument {
 public:
  explicit ScenarioError(const std::string& what) : InvalidArgument(what) {}
};

/// Bounds on the work a scenario may ask for (the scenario's `limits:` section,
/// docs/scenario-format.md). Validation refuses a scenario that implies more, naming
/// the number it implies and the limit; raising a limit is the override.
struct ScenarioLimits {
  double steps = 1e8;        ///< integrator steps, at least duration / the finest step or period
  double output_rows = 5e6;  ///< rows of robots.csv: output samples x robots
  double robots = 1e4;       ///< robots in the team
  double edges = 1e6;        ///< edges of the sensing graph
  bool operator==(const ScenarioLimits&) const = default;
};

/// A parsed and validated scenario (format: docs/scenario-format.md).
struct Scenario {
  std::string name;  ///< names the default output directory out/<name>
  std::string description;
  std::uint64_t seed = 0;  ///< drives every random draw (initial poses, random graphs)
  SimulationSetup setup;   ///< ready for Simulator; setup.validate() has passed
  ScenarioLimits limits;   ///< the bounds it was checked against
  /// The resolved scenario: every default and every random draw written out
  /// (explicit robots with full model parameters and initial_state, the graph as
  /// an edge list), except its two long lists: `robots` and `graph.edges` are `~`,
  /// left to `setup`, from which emit_resolved() writes them as text (for 10^5 robots
  /// a node per value was most of the parse, the write and the exit; bench/README.md
  /// session 13). resolved_tree() gives the tree with them put in.
  YAML::Node resolved;
  /// Lines for the user that do not stop the run (e.g. "robots[0].footprint: 0.4 is
  /// larger than half of sensing.delta = 0.6: ..."); `rendezvous run` prints each as
  /// "rendezvous: warning: <line>" on stderr.
  std::vector<std::string> warnings;
};

/// Reads, applies `overrides`, validates. Throws ScenarioError.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// Parses YAML text; syntax errors are reported as "<origin>:<line>:<col>: malformed YAML: ...".
Scenario parse_scenario_text(const std::string& text, const std::vector<std::string>& overrides = {},
                             const std::string& origin = "<string>");

/// The YAML tree of a scenario file's text, which must hold one document (a second
/// one is an error, not ignored). Throws ScenarioError:
/// "<origin>:<line>:<col>: malformed YAML: ..." or "...: a second YAML document ...".
YAML::Node load_scenario_yaml(const std::string& text, const std::string& origin);

/// Validates an already-loaded YAML tree (the tree itself is not modified).
/// `origin` names the source in messages and, when it is a file name, gives the
/// default scenario name (its stem).
Scenario parse_scenario(const YAML::Node& root, const std::vector<std::string>& overrides = {},
                        const std::string& origin = "<string>");

/// As parse_scenario(), but `resolved` is left empty (emit_resolved() then resolves
/// from the setup): for a caller that only runs the setup, such as each run of a sweep,
/// where writing the resolved tree is about a third of a small scenario's parse. The
/// setup, the checks and their errors are those of parse_scenario().
Scenario parse_scenario_setup(const YAML::Node& root, const std::vector<std::string>& overrides = {},
                              const std::string& origin = "<string>");

/// The scenario of a run set up in code (a SimulationSetup not read from a file): the
/// resolved tree a file would give (every robot's model through its registry entry,
/// the graph as an edge list, seed = setup.realism.seed), so emit_resolved() writes a
/// scenario.yaml whose run is the same setup, bit for bit. Validates the setup. Throws
/// ScenarioError, naming the robot, when no scenario file can hold what the setup does:
/// robots with different laws, a law that is not registered (law_registry.hpp; a Python
/// callable), a model its entry cannot write (an arm made from theta alone).
Scenario scenario_from_setup(SimulationSetup setup, std::string name = "in_code",
                             std::string description = "");

/// Applies overrides "key.path=value" (e.g. "controller.k_c=2",
/// "robots[2].model.mass=1.5") to a copy of `root`. The value is parsed as YAML;
/// missing map keys are created; a list index may be at most the list's size
/// (equal appends). Throws ScenarioError naming the override ("--set ...").
YAML::Node apply_overrides(const YAML::Node& root, const std::vector<std::string>& overrides);

/// Scenario::resolved with `robots` and `graph.edges` put in from the setup, node by node
/// (a copy: the scenario is left alone), resolved from the setup when `resolved` is empty
/// (scenario_from_setup). emit_resolved() writes the text of this tree. Throws
/// ScenarioError when no scenario file can hold a setup built in code.
YAML::Node resolved_tree(const Scenario& scenario);

/// The resolved scenario as YAML text (deterministic; doubles round-trip exactly): the
/// text of resolved_tree(), with the robots and the edges written straight from the setup. A
/// Scenario whose `resolved` is empty (put together in code) is resolved from its setup
/// (scenario_from_setup); when no file can hold that setup, the text is a comment saying
/// why, and `~`.
std::string emit_resolved(const Scenario& scenario);

/// One map of the scenario format and the keys the parser accepts in it.
struct ScenarioKeySet {
  /// Where the map sits: "" (the top level), "controller", "robots[]", "team.initial",
  /// "events[].relocate", ...; "model" is the model map of robots[] and of team,
  /// "gains" their gains map.
  std::string path;
  /// "" or the `type` that selects this list: a model type for "model" and
  /// "team.initial.random" (unicycles add heading), a graph type for "graph".
  std::string variant;
  std::vector<std::string> keys;
};

/// Every map the parser reads and the keys it accepts there: the very lists the
/// parser checks keys against (an unknown key is an error naming them, with a
/// "did you mean" for a near miss). docs/scenario-format.md documents them; a test
/// holds the two to each other.
const std::vector<ScenarioKeySet>& scenario_key_sets();

/// One line for humans, e.g. "6 robots (unicycle), graph(6), 8 edges, delta 0.6 m, ...".
std::string summarize_scenario(const Scenario& scenario);

}  // namespace rendezvous
