// The planar two-link arm (model/two_link_arm.hpp) in scenario files.
#include "../model_scenario.hpp"

#include <stdexcept>

#include "rendezvous/model/two_link_arm.hpp"

namespace rendezvous::io_detail {
namespace {

std::shared_ptr<const RobotModel> parse(const MapReader& r) {
  TwoLinkArmParameters p;
  p.m1 = r.positive("m1", p.m1);
  p.m2 = r.positive("m2", p.m2);
  p.l1 = r.positive("l1", p.l1);
  p.l2 = r.positive("l2", p.l2);
  p.lc1 = r.number("lc1", p.lc1);
  p.lc2 = r.number("lc2", p.lc2);
  if (!(p.lc1 > 0.0 && p.lc1 <= p.l1)) {
    fail(r.at("lc1"), "must be in (0, l1 = " + format_double(p.l1) + "], got " + format_double(p.lc1));
  }
  if (!(p.lc2 > 0.0 && p.lc2 <= p.l2)) {
    fail(r.at("lc2"), "must be in (0, l2 = " + format_double(p.l2) + "], got " + format_double(p.lc2));
  }
  p.I1 = r.nonnegative("I1", p.I1);
  p.I2 = r.nonnegative("I2", p.I2);
  p.gravity = r.number("gravity", p.gravity);
  return std::make_shared<const TwoLinkArmModel>(p);
}

YAML::Node resolve(const RobotModel& m) {
  const auto& params = dynamic_cast<const TwoLinkArmModel&>(m).parameters();
  // An arm made from a theta alone (with_theta) has no link lengths to write.
  if (!params) throw std::logic_error("two_link_arm: a model without parameters cannot be written");
  const TwoLinkArmParameters& p = *params;
  YAML::Node o;
  o["type"] = word("two_link_arm");
  o["m1"] = num(p.m1);
  o["m2"] = num(p.m2);
  o["l1"] = num(p.l1);
  o["l2"] = num(p.l2);
  o["lc1"] = num(p.lc1);
  o["lc2"] = num(p.lc2);
  o["I1"] = num(p.I1);
  o["I2"] = num(p.I2);
  o["gravity"] = num(p.gravity);
  return o;
}

}  // namespace

const ModelScenario& two_link_arm_scenario() {
  static const ModelScenario s{"two_link_arm",
                               {"type", "m1", "m2", "l1", "l2", "lc1", "lc2", "I1", "I2", "gravity"},
                               "[q1, q2]",
                               false,
                               parse,
                               resolve};
  return s;
}

}  // namespace rendezvous::io_detail
