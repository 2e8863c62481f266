#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "rendezvous/control/adaptive_rendezvous_controller.hpp"
#include "rendezvous/control/control_law.hpp"
#include "rendezvous/model/robot_structure.hpp"

namespace rendezvous {

/// What a built-in law may be built from: the designer's side of robot i. The
/// structure has the regressor but no parameter values; `model_theta` is the
/// scenario's parameter values for this robot, which only "known" reads, once, at
/// construction (Problem 1 is about what a law receives while it runs).
struct LawContext {
  std::shared_ptr<const RobotStructure> structure;
  ControllerGains gains;
  IsolatedPolicy isolated = IsolatedPolicy::kDampToRest;
  Eigen::VectorXd model_theta;
};

/// One registered law: its scenario name (`controller.law`), one line for help
/// texts and docs, and its factory.
struct LawRegistration {
  std::string name;
  std::string description;
  std::shared_ptr<const ControlLaw> (*make)(const LawContext&);
};

/// The built-in laws, in documentation order: adaptive (the paper's (4), the
/// default), frozen, known, kinematic. A new C++ law is one class plus one entry
/// in this list (src/control/law_registry.cpp).
const std::vector<LawRegistration>& registered_laws();

/// The names of registered_laws(), in order.
std::vector<std::string> law_names();

/// Builds the law registered as `name`. Throws InvalidArgument naming the known
/// laws for an unknown name.
std::shared_ptr<const ControlLaw> make_law(std::string_view name, const LawContext& context);

}  // namespace rendezvous
