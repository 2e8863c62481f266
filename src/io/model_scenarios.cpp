// The registry of model_scenario.hpp: one line per model, its entry in src/io/models/.
#include "model_scenario.hpp"

#include <stdexcept>

namespace rendezvous::io_detail {

const ModelScenario& unicycle_scenario();            // models/unicycle.cpp
const ModelScenario& point_mass_scenario();          // models/point_mass.cpp
const ModelScenario& two_link_arm_scenario();        // models/two_link_arm.cpp
const ModelScenario& underwater_vehicle_scenario();  // models/underwater_vehicle.cpp

const std::vector<const ModelScenario*>& model_scenarios() {
  static const std::vector<const ModelScenario*> all = {
      &unicycle_scenario(),
      &point_mass_scenario(),
      &two_link_arm_scenario(),
      &underwater_vehicle_scenario(),
  };
  return all;
}

const ModelScenario* find_model_scenario(const std::string& type) {
  for (const ModelScenario* m : model_scenarios())
    if (m->type == type) return m;
  return nullptr;
}

const ModelScenario& model_scenario_of(const RobotModel& m) {
  if (const ModelScenario* s = find_model_scenario(m.name())) return *s;
  throw std::logic_error("scenario: model '" + m.name() + "' has no entry in model_scenarios()");
}

std::vector<std::string> model_types() {
  std::vector<std::string> out;
  for (const ModelScenario* m : model_scenarios()) out.push_back(m->type);
  return out;
}

}  // namespace rendezvous::io_detail
