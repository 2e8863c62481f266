// A sweep folder read back by `sweep --resume` and `sweep merge` (docs/sweep.md):
// the input is journal.txt and runs.csv, split at the first NUL byte (no NUL: all of
// it is the journal and runs.csv is missing). read_sweep_rows returns rows or throws
// SweepError; every row it returns is journaled, unique, and writes back (csv_row) to
// a line that parses to the same row.

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include "fuzz_check.hpp"
#include "rendezvous/sweep/sweep_files.hpp"

namespace {
std::filesystem::path dir;

void write(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
}
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  dir = std::filesystem::temp_directory_path() / ("rendezvous_fuzz_journal_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace rendezvous;
  const std::string input(reinterpret_cast<const char*>(data), size);
  const auto nul = input.find('\0');
  write(dir / "journal.txt", input.substr(0, nul));
  std::filesystem::remove(dir / "runs.csv");
  if (nul != std::string::npos) write(dir / "runs.csv", input.substr(nul + 1));
  std::vector<RunRow> rows;
  std::vector<std::string> keys;
  SweepJournal journal;
  try {
    journal = read_journal(dir / "journal.txt");
    rows = read_sweep_rows(dir.string(), &keys);
  } catch (const SweepError&) {
    return 0;
  }
  std::set<long> ids;
  for (const RunRow& r : rows) {
    fuzz::check(journal.done.count(r.run_id) == 1, "a row that is not journaled was returned");
    fuzz::check(ids.insert(r.run_id).second, "a run was returned twice");
    fuzz::check(r.values.size() == keys.size(), "a row with the wrong number of grid values");
    const std::string line = csv_row(r);
    RunRow again;
    try {
      again = parse_csv_row(line, keys.size());
    } catch (const SweepError& e) {
      fuzz::finding("a returned row does not parse again: " + line + ": " + e.what());
    }
    fuzz::check(csv_row(again) == line, "a returned row changes when written back: " + line);
  }
  return 0;
}
