// Fleet configuration (deploy/src/config.cpp, docs/deployment.md): any bytes as a
// fleet.yaml. A file is refused with one ConfigError, or every process of the fleet
// can be built from it: the graph, each agent's core, the bearing service's core and
// the simulated plant.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "rendezvous_deploy/agent_core.hpp"
#include "rendezvous_deploy/bearing_service_core.hpp"
#include "rendezvous_deploy/config.hpp"
#include "rendezvous_deploy/fleet_plant.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rendezvous::deploy;
  const std::string text(reinterpret_cast<const char*>(data), size);
  FleetConfig config;
  try {
    config = parse_fleet_config(text, "fuzz.yaml");
  } catch (const ConfigError&) {
    return 0;
  }
  try {
    const auto graph = config.graph();
    rendezvous::fuzz::check(graph.num_nodes() == config.num_robots() && graph.num_components() == 1,
                            "an accepted graph is not one connected graph of the robots");
    const int n = std::min(config.num_robots(), 4);
    for (int i = 0; i < n; ++i) AgentCore core(config, config.robots[i]);
    BearingServiceCore service(config);
    FleetPlant plant(config);
  } catch (const std::exception& e) {
    rendezvous::fuzz::finding(std::string("an accepted configuration cannot build the fleet: ") +
                              e.what());
  }
  return 0;
}
