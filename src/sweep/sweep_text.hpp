#pragma once

// Text helpers shared by the sweep's sources (not installed).

#include <filesystem>
#include <string>
#include <vector>

namespace rendezvous::sweep_text {

/// Throws SweepError with `what` escaped and capped (printable()): messages echo user values.
[[noreturn]] void fail(const std::string& what);
/// Shortest round-trip text of a double; "nan" for NaN.
std::string fmt(double v);
/// A CSV field, quoted when it holds a comma, a quote or a newline.
std::string csv_field(const std::string& s);
/// The fields of one CSV line (RFC 4180 quoting). Throws SweepError on an open quote.
std::vector<std::string> split_csv(const std::string& line);
/// A whole-field double ("nan" allowed). Throws SweepError naming `what`.
double to_double(const std::string& s, const char* what);
/// Writes `text` to path.tmp and renames it over `path`.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace rendezvous::sweep_text
