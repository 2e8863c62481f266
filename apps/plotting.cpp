#include "plotting.hpp"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>

extern char** environ;

namespace rendezvous::cli {
namespace {

namespace fs = std::filesystem;

std::string package_dir() {
  if (const char* env = std::getenv("RENDEZVOUS_PLOT_PYTHONPATH")) return env;
  if (const char* env = std::getenv("RENDEZVOUS_PYTHONPATH")) return env;  // the sweep's older name
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / RENDEZVOUS_PYTHON_INSTALL_DIR;
    if (fs::exists(installed / "rendezvous_plot", ec)) return installed.string();
  }
#ifdef RENDEZVOUS_SOURCE_PYTHON_DIR
  return RENDEZVOUS_SOURCE_PYTHON_DIR;
#else
  return {};
#endif
}

std::string interpreter() {
  if (const char* env = std::getenv("RENDEZVOUS_PYTHON"); env && *env) return env;
  std::error_code ec;
  if (fs::exists("/usr/bin/python3", ec)) return "/usr/bin/python3";
  return "python3";
}

}  // namespace

int run_plotter(const std::string& dir, const std::vector<std::string>& extra_args,
                const volatile std::sig_atomic_t* stop) {
  return run_plot_module("rendezvous_plot", dir, extra_args, stop);
}

int run_plot_module(const std::string& module, const std::string& dir,
                    const std::vector<std::string>& extra_args, const volatile std::sig_atomic_t* stop) {
  const std::string python = interpreter();
  std::vector<std::string> args{python, "-m", module, dir};
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  // The child's environment: ours, with the package prepended to PYTHONPATH.
  std::string pythonpath = "PYTHONPATH=" + package_dir();
  if (const char* old = std::getenv("PYTHONPATH"); old && *old) pythonpath += std::string(":") + old;
  std::vector<std::string> env_storage{pythonpath};
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "PYTHONPATH=", 11) != 0) env_storage.emplace_back(*e);
  std::vector<char*> envp;
  for (std::string& e : env_storage) envp.push_back(e.data());
  envp.push_back(nullptr);

  std::cout.flush();
  std::cerr.flush();
  pid_t pid = 0;
  if (posix_spawnp(&pid, python.c_str(), nullptr, nullptr, argv.data(), envp.data()) != 0) {
    std::cerr << "rendezvous: warning: cannot start " << python << "; no figures written\n";
    return kPlotMissingDependency;
  }
  int status = 0;
  bool killed = false;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return kPlotFailed;
    if (stop && *stop && !killed) killed = ::kill(pid, SIGTERM) == 0;
  }
  if (WIFEXITED(status)) {
    // exec failure in the child shows as 127
    if (WEXITSTATUS(status) == 127) {
      std::cerr << "rendezvous: warning: cannot run " << python << "; no figures written\n";
      return kPlotMissingDependency;
    }
    return WEXITSTATUS(status);
  }
  return kPlotFailed;
}

}  // namespace rendezvous::cli
