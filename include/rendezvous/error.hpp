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

/// A value that must be finite is not: an overflow, or a NaN from 0/0 or inf - inf.
/// During a validated run this means the run diverged (the simulator ends it as
/// RunStatus::kDiverged, docs/simulator.md); on the way in it is a bad argument,
/// hence the base class. Thrown by require_finite().
class NonFiniteValue : public InvalidArgument {
 public:
  using InvalidArgument::InvalidArgument;
};

namespace detail {
/// The parts streamed into one message.
template <typename... Parts>
std::string streamed(const Parts&... parts) {
  std::ostringstream os;
  (os << ... << parts);
  return os.str();
}
}  // namespace detail

/// Throws InvalidArgument with the streamed message when `condition` is false.
/// Used at component boundaries only, never inside per-step hot paths.
template <typename... Parts>
void require(bool condition, const Parts&... parts) {
  if (!condition) throw InvalidArgument(detail::streamed(parts...));
}

/// Throws NonFiniteValue with the streamed message when `condition` is false.
template <typename... Parts>
void require_finite(bool condition, const Parts&... parts) {
  if (!condition) throw NonFiniteValue(detail::streamed(parts...));
}

}  // namespace rendezvous
