#include <cstdio>
#include "rendezvous_deploy/run_log.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "rendezvous/error.hpp"

namespace rendezvous::deploy {

RunLog::RunLog(const std::string& path) : path_(path) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  require(fd_ >= 0, "RunLog: cannot open ", path, ": ", std::strerror(errno));
}

RunLog::~RunLog() { close(); }

void RunLog::line(const std::string& text) {
  std::lock_guard lock(mutex_);
  if (fd_ < 0) return;
  std::string buf = text;
  buf.push_back('\n');
  std::size_t off = 0;
  while (off < buf.size()) {
    const ssize_t n = ::write(fd_, buf.data() + off, buf.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      return;
    }
    off += static_cast<std::size_t>(n);
  }
  ++lines_;
}

std::uint64_t RunLog::lines() const {
  std::lock_guard lock(mutex_);
  return lines_;
}

void RunLog::close() {
  std::lock_guard lock(mutex_);
  if (fd_ >= 0) {
    ::fsync(fd_);
    ::close(fd_);
    fd_ = -1;
  }
}

std::string log_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string log_wall_time(double seconds) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", seconds);
  return buf;
}

}  // namespace rendezvous::deploy
