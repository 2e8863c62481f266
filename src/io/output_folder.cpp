#include "rendezvous/io/output_folder.hpp"

#include <fcntl.h>
#include <signal.h>
#include <stdio.h>  // renameat2, RENAME_EXCHANGE (glibc >= 2.28)
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>
#include <system_error>

#include "rendezvous/io/printable.hpp"
#include "rendezvous/io/run_output.hpp"

namespace rendezvous {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& what) { throw OutputError(printable(what, 1000)); }

/// The names a run or a sweep writes (docs/file-formats.md, docs/sweep.md), and
/// the one of them that marks the folder as such an output.
const std::set<std::string>& names_of(OutputKind kind) {
  static const std::set<std::string> run = {"timeseries.csv",  "robots.csv",
                                            "summary.json",    "scenario.yaml",
                                            "run.mcap",        "report.html",
                                            "report.html.tmp", "figures",
                                            ".partial"};  // the staging folder of older versions
  static const std::set<std::string> sweep = {"runs.csv",       "journal.txt",  "summary.csv",
                                              "figures",        "runs.csv.tmp", "journal.txt.tmp",
                                              "summary.csv.tmp"};
  return kind == OutputKind::kRun ? run : sweep;
}
const char* marker_of(OutputKind kind) {
  return kind == OutputKind::kRun ? "summary.json" : "journal.txt";
}
const char* noun_of(OutputKind kind) { return kind == OutputKind::kRun ? "run" : "sweep"; }

/// The first entry of `dir` (sorted) that is not one of `known`'s names, or, when
/// every entry is, its first entry; "" if it is empty.
std::string first_entry(const fs::path& dir, const std::set<std::string>& known, std::error_code& ec) {
  std::string first, first_unknown;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (first.empty() || name < first) first = name;
    if (!known.count(name) && (first_unknown.empty() || name < first_unknown)) first_unknown = name;
  }
  return first_unknown.empty() ? first : first_unknown;
}

/// Whether `dir` lies inside `outer` (or is it), comparing canonical paths.
bool contains(const fs::path& outer, const fs::path& dir) {
  std::error_code ec;
  const fs::path a = fs::weakly_canonical(outer, ec);
  if (ec) return false;
  const fs::path b = fs::weakly_canonical(dir, ec);
  if (ec) return false;
  auto ia = a.begin(), ib = b.begin();
  for (; ia != a.end(); ++ia, ++ib) {
    if (ia->empty()) continue;  // a trailing separator
    if (ib == b.end() || *ia != *ib) return false;
  }
  return true;
}

/// Deletes ".<name>.partial-<pid>" siblings of `target` whose process is gone (left
/// by a SIGKILL or a power loss mid-write).
void remove_stale_stagings(const fs::path& target) {
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string prefix = "." + target.filename().string() + ".partial-";
  std::error_code ec;
  for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string digits = name.substr(prefix.size());
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const long pid = std::strtol(digits.c_str(), nullptr, 10);
    if (pid > 0 && pid != static_cast<long>(::getpid()) && ::kill(static_cast<pid_t>(pid), 0) != 0 &&
        errno == ESRCH) {
      std::error_code rm;
      fs::remove_all(it->path(), rm);
    }
  }
}

}  // namespace

bool is_output_of(const std::string& dir, OutputKind kind) {
  std::error_code ec;
  bool marked = false;
  bool any = false;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!names_of(kind).count(name)) return false;
    marked = marked || name == marker_of(kind);
    any = true;
  }
  return !ec && any && marked;
}

std::string output_folder_refusal(const std::string& target, OutputKind kind, bool force) {
  const fs::path root(target);
  std::error_code ec;
  const fs::file_status st = fs::status(root, ec);
  if (ec || !fs::exists(st)) return "";  // missing (creating it reports any other problem)
  if (!fs::is_directory(st)) return "cannot write to '" + target + "': not a directory";
  if (contains(root, fs::current_path(ec))) {
    return "'" + target +
           "' contains the working directory, so it is never replaced; choose "
           "another --out";
  }
  const std::string first = first_entry(root, names_of(kind), ec);
  if (ec) return "cannot read output directory '" + target + "': " + ec.message();
  if (first.empty()) return "";
  if (is_output_of(target, kind) || force) return "";
  const std::string other =
      is_output_of(target, kind == OutputKind::kRun ? OutputKind::kSweep : OutputKind::kRun)
          ? std::string(" (it holds a ") +
                noun_of(kind == OutputKind::kRun ? OutputKind::kSweep : OutputKind::kRun) + "'s output)"
          : " (it holds '" + first + "')";
  return "'" + target + "' is not empty and is not an earlier " + noun_of(kind) + "'s output" + other +
         "; choose another --out, or pass --force to replace it and everything in it";
}

std::string staging_path(const std::string& target, const std::string& suffix) {
  const fs::path t = fs::path(target).lexically_normal();
  const fs::path name = t.filename().empty() ? t.parent_path().filename() : t.filename();
  const fs::path parent = t.filename().empty() ? t.parent_path().parent_path() : t.parent_path();
  return (parent / ("." + name.string() + suffix)).string();
}

void replace_folder(const std::string& from, const std::string& target) {
  std::error_code ec;
  if (!fs::exists(target, ec)) {
    fs::rename(from, target, ec);
    if (ec) fail("cannot move '" + from + "' to '" + target + "': " + ec.message());
    return;
  }
  // One atomic exchange: target is at every moment either the old or the new set.
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
    fs::remove_all(from, ec);  // now the earlier content
    return;
  }
  const int err = errno;
  if (err != EINVAL && err != ENOSYS && err != ENOTSUP) {
    fail("cannot replace '" + target + "': " + std::strerror(err));
  }
  // A file system without RENAME_EXCHANGE: the old set steps aside, the new one
  // takes its place (target is missing in between, never mixed).
  const std::string old = staging_path(target, ".old-" + std::to_string(::getpid()));
  fs::remove_all(old, ec);
  fs::rename(target, old, ec);
  if (ec) fail("cannot move '" + target + "' aside: " + ec.message());
  fs::rename(from, target, ec);
  if (ec) {
    std::error_code back;
    fs::rename(old, target, back);
    fail("cannot move '" + from + "' to '" + target + "': " + ec.message());
  }
  fs::remove_all(old, ec);
}

OutputFolder::OutputFolder(std::string target, OutputKind kind, bool force)
    : target_(std::move(target)) {
  if (const std::string why = output_folder_refusal(target_, kind, force); !why.empty()) fail(why);
  const fs::path root = fs::path(target_).lexically_normal();
  std::error_code ec;
  const fs::path parent = fs::path(staging_path(target_, "")).parent_path();
  if (!parent.empty()) {
    fs::create_directories(parent, ec);
    if (ec) fail("cannot create output directory '" + target_ + "': " + ec.message());
  }
  remove_stale_stagings(root.filename().empty() ? root.parent_path() : root);
  staging_ = staging_path(target_, ".partial-" + std::to_string(::getpid()));
  fs::remove_all(staging_, ec);
  fs::create_directory(staging_, ec);
  if (ec) fail("cannot create output directory '" + staging_ + "': " + ec.message());
}

OutputFolder::~OutputFolder() { discard(); }

void OutputFolder::discard() noexcept {
  if (staging_.empty()) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
  staging_.clear();
}

void OutputFolder::publish() {
  replace_folder(staging_, target_);
  staging_.clear();
}

}  // namespace rendezvous
