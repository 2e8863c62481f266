#pragma once

// Helpers shared by the test files.

#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "rendezvous/error.hpp"

namespace rendezvous::testing {

/// Asserts that fn throws an exception of type E whose message contains `needle`.
template <typename E = std::exception>
::testing::AssertionResult throws_with(const std::function<void()>& fn, const std::string& needle) {
  try {
    fn();
  } catch (const E& e) {
    const std::string what = e.what();
    if (what.find(needle) != std::string::npos) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "message \"" << what << "\" lacks \"" << needle << "\"";
  } catch (...) {
    return ::testing::AssertionFailure() << "threw an exception of another type";
  }
  return ::testing::AssertionFailure() << "did not throw";
}

/// Runs `make` and returns the InvalidArgument message (empty if nothing was thrown).
template <typename F>
std::string error_of(F make) {
  try {
    make();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

}  // namespace rendezvous::testing
