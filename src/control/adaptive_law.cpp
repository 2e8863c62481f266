#include "rendezvous/control/adaptive_law.hpp"

namespace rendezvous {

AdaptiveLaw::AdaptiveLaw(std::shared_ptr<const RobotStructure> structure, ControllerGains gains,
                         IsolatedPolicy policy)
    : ControlLaw(structure), controller_(std::move(structure), gains, policy) {}

}  // namespace rendezvous
