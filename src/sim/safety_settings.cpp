#include "rendezvous/sim/safety_settings.hpp"

namespace rendezvous {

const char* to_string(SafetyFilterKind kind) { return kind == SafetyFilterKind::kNone ? "none" : "cbf"; }

}  // namespace rendezvous
