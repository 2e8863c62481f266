#include "rendezvous/control/law_registry.hpp"

#include "rendezvous/control/adaptive_law.hpp"
#include "rendezvous/control/frozen_adaptation_law.hpp"
#include "rendezvous/control/kinematic_law.hpp"
#include "rendezvous/control/known_parameters_law.hpp"
#include "rendezvous/error.hpp"

namespace rendezvous {

const std::vector<LawRegistration>& registered_laws() {
  static const std::vector<LawRegistration> laws = {
      {"adaptive", "the paper's adaptive law (4)-(5)/(21), theta_hat adapted",
       [](const LawContext& c) -> std::shared_ptr<const ControlLaw> {
         return std::make_shared<const AdaptiveLaw>(c.structure, c.gains, c.isolated);
       }},
      {"frozen", "law (4) with adaptation off: theta_hat frozen at theta_hat(0)",
       [](const LawContext& c) -> std::shared_ptr<const ControlLaw> {
         return std::make_shared<const FrozenAdaptationLaw>(c.structure, c.gains, c.isolated);
       }},
      {"known", "law (4) with the model's parameters known (theta_hat = theta, no adaptation)",
       [](const LawContext& c) -> std::shared_ptr<const ControlLaw> {
         return std::make_shared<const KnownParametersLaw>(c.structure, c.gains, c.model_theta,
                                                           c.isolated);
       }},
      {"kinematic",
       "single-integrator bearing law qd = sum_j a_ij g_ij, a velocity command (velocity path only)",
       [](const LawContext& c) -> std::shared_ptr<const ControlLaw> {
         return std::make_shared<const KinematicLaw>(c.structure);
       }},
  };
  return laws;
}

std::vector<std::string> law_names() {
  std::vector<std::string> names;
  for (const LawRegistration& r : registered_laws()) names.push_back(r.name);
  return names;
}

std::shared_ptr<const ControlLaw> make_law(std::string_view name, const LawContext& context) {
  for (const LawRegistration& r : registered_laws())
    if (r.name == name) return r.make(context);
  std::string known;
  for (const std::string& n : law_names()) known += (known.empty() ? "" : ", ") + n;
  throw InvalidArgument("unknown control law '" + std::string(name) + "' (expected one of: " + known +
                        ")");
}

}  // namespace rendezvous
