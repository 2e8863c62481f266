// The unicycle head-point model of Section IV (model/unicycle.hpp) in scenario files.
#include "../model_scenario.hpp"

#include "rendezvous/model/unicycle.hpp"

namespace rendezvous::io_detail {
namespace {

std::shared_ptr<const RobotModel> parse(const MapReader& r) {
  r.choice("preset", {"turtlebot3_burger"}, 0, "preset");
  UnicycleParameters p = UnicycleParameters::turtlebot3_burger();
  p.mass = r.positive("mass", p.mass);
  p.inertia = r.positive("inertia", p.inertia);
  p.head_offset = r.number("head_offset", p.head_offset);
  if (p.head_offset == 0.0) fail(r.at("head_offset"), "must be non-zero, got 0");
  p.wheel_separation = r.positive("wheel_separation", p.wheel_separation);
  p.wheel_radius = r.positive("wheel_radius", p.wheel_radius);
  p.max_linear_speed = r.positive("max_linear_speed", p.max_linear_speed);
  p.max_angular_speed = r.positive("max_angular_speed", p.max_angular_speed);
  return std::make_shared<const UnicycleModel>(p);
}

YAML::Node resolve(const RobotModel& m) {
  const UnicycleParameters& p = dynamic_cast<const UnicycleModel&>(m).parameters();
  YAML::Node o;
  o["type"] = word("unicycle");
  o["mass"] = num(p.mass);
  o["inertia"] = num(p.inertia);
  o["head_offset"] = num(p.head_offset);
  o["wheel_separation"] = num(p.wheel_separation);
  o["wheel_radius"] = num(p.wheel_radius);
  o["max_linear_speed"] = num(p.max_linear_speed);
  o["max_angular_speed"] = num(p.max_angular_speed);
  return o;
}

}  // namespace

const ModelScenario& unicycle_scenario() {
  static const ModelScenario s{"unicycle",
                               {"type", "preset", "mass", "inertia", "head_offset", "wheel_separation",
                                "wheel_radius", "max_linear_speed", "max_angular_speed"},
                               "[x_o, y_o, phi]",
                               true,
                               parse,
                               resolve};
  return s;
}

}  // namespace rendezvous::io_detail
