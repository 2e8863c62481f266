#include "rendezvous/io/printable.hpp"

#include <cstdio>

namespace rendezvous {
namespace {

/// Length of the well-formed UTF-8 sequence (RFC 3629) starting at text[k] with a
/// non-ASCII lead byte, or 0 if it is not one.
std::size_t utf8_length(std::string_view text, std::size_t k) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  const unsigned char c = byte(k);
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // range of the second byte
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;  // no overlong forms
    if (c == 0xED) hi = 0x9F;  // no surrogates
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;  // at most U+10FFFF
  } else {
    return 0;
  }
  if (k + n > text.size()) return 0;
  if (byte(k + 1) < lo || byte(k + 1) > hi) return 0;
  for (std::size_t i = 2; i < n; ++i) {
    if (byte(k + i) < 0x80 || byte(k + i) > 0xBF) return 0;
  }
  return n;
}

}  // namespace

std::string printable(std::string_view text, std::size_t max_bytes) {
  std::string out;
  std::size_t k = 0;
  while (k < text.size() && k < max_bytes) {
    const auto c = static_cast<unsigned char>(text[k]);
    if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
      ++k;
      continue;
    }
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c == '\r') {
      out += "\\r";
    } else if (const std::size_t n = c >= 0x80 ? utf8_length(text, k) : 0; n > 0) {
      out.append(text.substr(k, n));
      k += n;
      continue;
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    }
    ++k;
  }
  if (k < text.size()) out += "...(" + std::to_string(text.size() - k) + " more bytes)";
  return out;
}

}  // namespace rendezvous
