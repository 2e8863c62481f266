#pragma once

// What every harness asserts beyond the sanitizers: a property that fails is a
// finding, reported with the input's text and ended with abort() so that libFuzzer
// saves the input (crash-<sha1>).

#include <cstdio>
#include <cstdlib>
#include <string>

namespace rendezvous::fuzz {

[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "FUZZ FINDING: %s\n", what.c_str());
  std::abort();
}

inline void check(bool ok, const std::string& what) {
  if (!ok) finding(what);
}

}  // namespace rendezvous::fuzz
