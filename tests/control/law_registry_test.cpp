// The registry of built-in laws (controller.law, issue 16 item 3).

#include "rendezvous/control/law_registry.hpp"

#include <gtest/gtest.h>

#include "rendezvous/control/known_parameters_law.hpp"
#include "rendezvous/model/unicycle.hpp"
#include "test_util.hpp"

namespace rendezvous {
namespace {

TEST(LawRegistry, EveryRegisteredNameBuildsTheLawOfThatName) {
  const auto model = std::make_shared<UnicycleModel>(UnicycleParameters::turtlebot3_burger());
  const LawContext c{model, ControllerGains{}, IsolatedPolicy::kDampToRest, model->theta()};
  EXPECT_EQ(law_names(), (std::vector<std::string>{"adaptive", "frozen", "known", "kinematic"}));
  for (const std::string& name : law_names()) EXPECT_EQ(make_law(name, c)->name(), name);
  const auto known = std::dynamic_pointer_cast<const KnownParametersLaw>(make_law("known", c));
  ASSERT_TRUE(known);
  EXPECT_EQ(known->theta(), model->theta());
}

TEST(LawRegistry, AnUnknownNameListsTheKnownOnes) {
  const auto model = std::make_shared<UnicycleModel>(UnicycleParameters::turtlebot3_burger());
  const LawContext c{model, ControllerGains{}, IsolatedPolicy::kDampToRest, model->theta()};
  EXPECT_TRUE(testing::throws_with<InvalidArgument>(
      [&] { make_law("pid", c); },
      "unknown control law 'pid' (expected one of: adaptive, frozen, known, kinematic)"));
}

}  // namespace
}  // namespace rendezvous
