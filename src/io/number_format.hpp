#pragma once

// Private to rendezvous_io: one number format for every file the project writes.

#include <charconv>
#include <cstdint>
#include <string>
#include <system_error>

namespace rendezvous::io_detail {

/// Shortest text that reads back to the same double (std::to_chars), e.g. "0.1", "1e-06".
inline void append_double(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

inline std::string format_double(double value) {
  std::string s;
  append_double(s, value);
  return s;
}

inline void append_int(std::string& out, long long value) {
  char buffer[24];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

}  // namespace rendezvous::io_detail
