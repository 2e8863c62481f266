#pragma once

#include <cstdint>
#include <mutex>
#include <string>

namespace rendezvous::deploy {

/// An append-only text log whose every line reaches the kernel in one write(2)
/// on a file opened with O_APPEND: a kill at any instant leaves whole lines only
/// (the last line may be missing, never torn mid-way by this process). close()
/// fsyncs. Thread-safe.
class RunLog {
 public:
  /// Creates parent directories; truncates an existing file. Throws
  /// InvalidArgument when the file cannot be opened.
  explicit RunLog(const std::string& path);
  ~RunLog();
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;

  /// Appends `line` plus '\n'.
  void line(const std::string& line);
  std::uint64_t lines() const;
  void close();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  std::uint64_t lines_ = 0;
  mutable std::mutex mutex_;
};

/// A number for a log line: %.6g.
std::string log_number(double v);
/// A wall-clock time stamp for a log line: seconds with microseconds, %.6f.
std::string log_wall_time(double seconds);

}  // namespace rendezvous::deploy
