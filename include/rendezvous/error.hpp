#pragma once

#include <sstream>
#include <stdexcept>
#include <string>

namespace rendezvous {

/// Tier 1 of the error model (see docs/design.md): a caller passed a bad value.
/// The message says what was expected and what was given, e.g.
/// "UnicycleModel: l must be non-zero, got 0".
class InvalidArgument : public std::invalid_argument {
 public:
  explicit InvalidArgument(const std::string& what) : std::invalid_argument(what) {}
};

/// Throws InvalidArgument with the streamed message when `condition` is false.
/// Used at component boundaries only, never inside per-step hot paths.
template <typename... Parts>
void require(bool condition, const Parts&... parts) {
  if (!condition) {
    std::ostringstream os;
    (os << ... << parts);
    throw InvalidArgument(os.str());
  }
}

}  // namespace rendezvous
