#include "rendezvous/sim/run_result.hpp"

namespace rendezvous {

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::kOk: return "ok";
    case RunStatus::kDiverged: return "diverged";
    case RunStatus::kCoincidence: return "coincidence";
  }
  return "unknown";
}

}  // namespace rendezvous
