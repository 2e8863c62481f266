#pragma once

#include <string>

namespace rendezvous {

/// What an output folder is for: the files a `run` or a `sweep` writes there
/// (docs/file-formats.md, docs/sweep.md).
enum class OutputKind { kRun, kSweep };

/// A folder that replaces `target` as a whole (docs/file-formats.md, "Replacing an
/// output folder"). The outputs are written into staging(), a sibling of `target`
/// (".<name>.partial-<pid>"), and publish() swaps it in with one rename, so no file
/// of an earlier output survives beside the new ones and `target` always holds
/// either the old complete set or the new one. Destroyed unpublished (a failed
/// write, an exception), the staging folder is deleted; one left by a killed
/// process is deleted by the next OutputFolder for the same target.
///
/// `target` may be missing, empty, or an earlier output of the same kind; any other
/// non-empty folder is refused unless `force` (then its content is replaced too).
/// A folder that contains the working directory is never replaced.
/// Every failure is an OutputError naming the path.
class OutputFolder {
 public:
  OutputFolder(std::string target, OutputKind kind, bool force);
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  ~OutputFolder();

  const std::string& target() const { return target_; }
  /// Where to write; empty once published.
  const std::string& staging() const { return staging_; }
  /// Moves staging() to target(); the earlier content of target() is deleted after.
  void publish();
  /// Deletes staging() now.
  void discard() noexcept;

 private:
  std::string target_;
  std::string staging_;
};

/// Why `target` may not be replaced by an output of `kind` (as OutputFolder would
/// refuse it), or "" when it may. Creates nothing.
std::string output_folder_refusal(const std::string& target, OutputKind kind, bool force);

/// Whether `dir` holds an earlier output of `kind` and nothing else.
bool is_output_of(const std::string& dir, OutputKind kind);

/// The sibling of `target` named ".<name><suffix>", where outputs are staged.
std::string staging_path(const std::string& target, const std::string& suffix);

/// Puts the folder `from` in the place of `target` with one rename (an atomic
/// exchange when `target` exists), then deletes the earlier content. Throws
/// OutputError.
void replace_folder(const std::string& from, const std::string& target);

}  // namespace rendezvous
