#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace rendezvous {

/// `text` made safe for a one-line message: valid UTF-8 is kept, control
/// characters and bytes that are not UTF-8 become escapes (\n, \t, \xNN), and
/// anything past `max_bytes` of input is cut, ending in "...(N more bytes)".
/// Error messages echo user values through it, so a 1 MB value or raw binary
/// gives a short, printable line.
std::string printable(std::string_view text, std::size_t max_bytes = 80);

}  // namespace rendezvous
