// `rendezvous validate SCENARIO`: parse and check a scenario without running it.

#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "rendezvous/io/scenario.hpp"

namespace rendezvous::cli {

Subcommand add_validate_command(CLI::App& parent) {
  struct Options {
    std::string scenario;
    std::vector<std::string> sets;
    bool resolved = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* app = parent.add_subcommand(
      "validate", "Parse and validate a scenario; print a one-line description");
  app->add_option("scenario", options->scenario, "Scenario file (docs/scenario-format.md)")
      ->required();
  app->add_option("--set", options->sets,
                  "Override a scenario value, key.path=value (repeatable), e.g. "
                  "--set controller.k_c=2 --set robots[2].model.mass=1.5")
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
  app->add_flag("--resolved", options->resolved,
                "Print the resolved scenario (every default and random draw) as YAML");

  return {app, [options]() {
            const Scenario sc = load_scenario(options->scenario, options->sets);
            if (options->resolved) {
              std::cout << emit_resolved(sc);
            } else {
              std::cout << "scenario OK: " << summarize_scenario(sc) << "\n";
            }
            return static_cast<int>(kExitOk);
          }};
}

}  // namespace rendezvous::cli
