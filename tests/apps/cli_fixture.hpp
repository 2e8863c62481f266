#pragma once

// The fixture of the end-to-end tests of the `rendezvous` executable: a scratch
// directory per test and a way to run the CLI and capture what it printed.

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace rendezvous::cli_testing {

namespace fs = std::filesystem;

inline const std::string kCli = RENDEZVOUS_CLI;
inline const std::string kScenarios = std::string(RENDEZVOUS_SOURCE_DIR) + "/scenarios";

inline std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

struct Outcome {
  int code = -1;
  std::string out;
  std::string err;
};

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    tmp_ = fs::temp_directory_path() / ("rendezvous_cli_test_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(tmp_);
    fs::create_directories(tmp_);
  }
  void TearDown() override { fs::remove_all(tmp_); }

  /// The shell command that runs the CLI. `run` gets --no-plots unless `plots` is
  /// set: the plotting package has its own tests (tests/plots) and takes seconds per run.
  std::string command(const std::vector<std::string>& args, bool plots, const std::string& env) const {
    std::string cmd = env.empty() ? quote(kCli) : env + " " + quote(kCli);
    for (const std::string& a : args) cmd += " " + quote(a);
    if (!plots && !args.empty() && args[0] == "run") cmd += " --no-plots";
    return cmd;
  }

  /// Runs the CLI with stdout and stderr to files.
  Outcome run(const std::vector<std::string>& args, bool plots = false,
              const std::string& env = "") const {
    const fs::path out = tmp_ / "stdout.txt";
    const fs::path err = tmp_ / "stderr.txt";
    const std::string cmd = command(args, plots, env) + " >" + quote(out.string()) + " 2>" +
                            quote(err.string()) + " </dev/null";
    const int status = std::system(cmd.c_str());
    Outcome o;
    o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    o.out = read(out);
    o.err = read(err);
    return o;
  }

  /// Runs the CLI with stderr a pipe that this process reads as it comes, the way
  /// a batch system collects a job's log (stdout to a file).
  Outcome run_stderr_piped(const std::vector<std::string>& args, const std::string& env = "") const {
    const fs::path out = tmp_ / "stdout.txt";
    const std::string cmd = command(args, false, env) + " 2>&1 >" + quote(out.string()) + " </dev/null";
    Outcome o;
    FILE* pipe = ::popen(cmd.c_str(), "r");
    if (!pipe) return o;
    char buf[4096];
    for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) o.err.append(buf, n);
    const int status = ::pclose(pipe);
    o.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    o.out = read(out);
    return o;
  }

  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = tmp_ / name;
    std::ofstream(p) << text;
    return p;
  }

  /// Exit code `code`, nothing on stdout, exactly one line "rendezvous: error: ..." on stderr.
  void expect_error(const Outcome& o, int code, const std::string& needle) const {
    EXPECT_EQ(o.code, code) << o.err;
    EXPECT_EQ(o.out, "");
    EXPECT_EQ(o.err.rfind("rendezvous: error: ", 0), 0u) << o.err;
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
    EXPECT_NE(o.err.find(needle), std::string::npos) << o.err;
  }

  fs::path tmp_;
};

}  // namespace rendezvous::cli_testing
