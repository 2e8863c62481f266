// `rendezvous sweep SCENARIO` and `rendezvous sweep-merge OUT DIR...`: Monte Carlo
// sweeps (docs/sweep.md). Thin: parse, run the sweep library, print, plot.

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "rendezvous/sweep/sweep.hpp"

#ifndef RENDEZVOUS_SOURCE_PYTHON_DIR
#define RENDEZVOUS_SOURCE_PYTHON_DIR ""
#endif

extern char** environ;

namespace rendezvous::cli {
namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_sigint(int) {
  g_stop.store(true);
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C kills at once (finished runs are safe)
  std::signal(SIGTERM, SIG_DFL);
}

std::string clock_text(double s) {
  char buf[32];
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  return buf;
}

/// "[########......] 1234/3000  41%  12.3 runs/s  ETA 2m10s" on a TTY, redrawn in place.
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled), start_(now()) {}
  void update(long done, long total, long resumed) {
    if (!enabled_) return;
    const double t = now();
    if (done < total && t - last_ < 0.2) return;
    last_ = t;
    const double rate = (done - resumed) / std::max(1e-9, t - start_);
    const double eta = rate > 0 ? (total - done) / rate : 0.0;
    const int width = 30;
    const int fill = total > 0 ? static_cast<int>(width * done / total) : width;
    std::string bar(static_cast<std::size_t>(fill), '#');
    bar += std::string(static_cast<std::size_t>(width - fill), '.');
    std::fprintf(stderr, "\r[%s] %ld/%ld %3.0f%%  %.1f runs/s  ETA %s   ", bar.c_str(), done, total,
                 total > 0 ? 100.0 * done / total : 100.0, rate, clock_text(eta).c_str());
    if (done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }
  void finish() {
    if (enabled_) std::fprintf(stderr, "\n");
  }

 private:
  static double now() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
  }
  bool enabled_;
  double start_;
  double last_ = 0.0;
};

/// /usr/bin/python3 -m rendezvous_plot.sweep DIR (docs/sweep.md). Returns false
/// (with a warning) when plotting is not possible; the sweep itself succeeded.
void plot(const std::string& dir, bool quiet) {
  const char* py_env = std::getenv("RENDEZVOUS_PYTHON");
  std::string python = py_env ? py_env : (access("/usr/bin/python3", X_OK) == 0 ? "/usr/bin/python3" : "python3");
  const char* pp_env = std::getenv("RENDEZVOUS_PYTHONPATH");
  std::string pythonpath = pp_env ? pp_env : std::string(RENDEZVOUS_SOURCE_PYTHON_DIR);
  if (const char* old = std::getenv("PYTHONPATH")) pythonpath += std::string(":") + old;
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    setenv("PYTHONPATH", pythonpath.c_str(), 1);
    std::vector<std::string> args = {python, "-m", "rendezvous_plot.sweep", dir};
    if (quiet) args.push_back("-q");
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::cerr << "rendezvous sweep: warning: plotting failed (" << python
              << " -m rendezvous_plot.sweep " << dir << "); runs.csv and summary.csv are written"
              << std::endl;
  }
}

void print_summary(const SweepSpec* spec, const std::vector<std::string>& keys,
                   const SweepOutcome& o, const std::string& dir, bool quiet) {
  if (quiet) return;
  std::cout << summary_table(keys, o.summary);
  std::cout << "rendezvous sweep: " << o.done << " of " << o.total << " runs";
  if (o.resumed) std::cout << " (" << o.resumed << " from before --resume)";
  std::cout << " in " << dir << "/runs.csv";
  if (o.complete) std::cout << ", summary in " << dir << "/summary.csv";
  char buf[64];
  std::snprintf(buf, sizeof buf, "; wall time %.1f s", o.wall_time_s);
  std::cout << buf << std::endl;
  if (spec) {
    std::cout << "rerun one: rendezvous run " << spec->origin
              << " --set <each ';'-separated entry of its overrides column>" << std::endl;
  }
}

}  // namespace

Subcommand add_sweep_command(CLI::App& parent) {
  struct Options {
    std::string scenario, out, shard = "1/1";
    std::vector<std::string> overrides;
    int threads = 0;
    bool resume = false, no_plot = false, quiet = false, reference = false, force = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* app = parent.add_subcommand(
      "sweep", "Monte Carlo sweep of a scenario's sweep: block (docs/sweep.md)");
  app->add_option("scenario", o->scenario, "scenario YAML with a sweep: block")->required();
  app->add_option("--set", o->overrides, "override key=value (repeatable; sweep.* too)");
  app->add_option("--out", o->out, "output directory (default out/<name>-sweep)");
  app->add_option("--shard", o->shard, "run part K of N (K/N, 1-based), for job arrays");
  app->add_option("--threads", o->threads, "worker threads (default: all cores)");
  app->add_flag("--resume", o->resume, "continue an interrupted sweep in --out");
  app->add_flag("--force", o->force,
                "replace --out even if it holds files that are not an earlier sweep's output "
                "(they are deleted)");
  app->add_flag("--reference", o->reference,
                "run every run on the reference Simulator (default: the optimised engine for "
                "scenarios in its subset)");
  app->add_flag("--no-plot", o->no_plot, "do not call rendezvous_plot.sweep at the end");
  app->add_flag("-q,--quiet", o->quiet, "no progress bar, no table");
  return {app, [o]() {
            const SweepSpec spec = load_sweep(o->scenario, o->overrides);
            SweepOptions opt;
            opt.shard = parse_shard(o->shard);
            opt.threads = o->threads;
            opt.resume = o->resume;
            opt.force = o->force;
            opt.reference_only = o->reference;
            opt.out_dir = o->out;
            if (opt.out_dir.empty()) {
              const std::string stem = std::filesystem::path(o->scenario).stem().string();
              opt.out_dir = "out/" + stem + "-sweep";
              if (opt.shard.count > 1) opt.out_dir += "-shard" + o->shard.substr(0, o->shard.find('/'));
            }
            opt.stop = &g_stop;
            ProgressBar bar(!o->quiet && isatty(STDERR_FILENO));
            long resumed = -1;
            opt.progress = [&](long done, long total) {
              if (resumed < 0) resumed = done - 1;
              bar.update(done, total, resumed);
            };
            std::signal(SIGINT, on_sigint);
            std::signal(SIGTERM, on_sigint);
            const SweepOutcome out = run_sweep(spec, opt);
            std::signal(SIGINT, SIG_DFL);
            std::signal(SIGTERM, SIG_DFL);
            std::vector<std::string> keys;
            for (const SweepAxis& a : spec.grid) keys.push_back(a.key);
            if (!out.complete) {
              bar.finish();
              print_error("interrupted: " + std::to_string(out.done) + " of " +
                          std::to_string(out.total) + " runs finished and saved in " +
                          out.saved_in + "; continue with --resume --out " + opt.out_dir);
              return static_cast<int>(kExitInterrupted);
            }
            print_summary(&spec, keys, out, opt.out_dir, o->quiet);
            if (!o->no_plot && opt.shard.count == 1) plot(opt.out_dir, o->quiet);
            return static_cast<int>(kExitOk);
          }};
}

Subcommand add_sweep_merge_command(CLI::App& parent) {
  struct Options {
    std::string out;
    std::vector<std::string> inputs;
    bool allow_incomplete = false, no_plot = false, quiet = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* app = parent.add_subcommand(
      "sweep-merge", "combine the --out directories of the shards of one sweep");
  app->add_option("out", o->out, "merged output directory")->required();
  app->add_option("inputs", o->inputs, "shard output directories")->required();
  app->add_flag("--allow-incomplete", o->allow_incomplete, "merge even if runs are missing");
  app->add_flag("--no-plot", o->no_plot, "do not plot");
  app->add_flag("-q,--quiet", o->quiet, "no table");
  return {app, [o]() {
            const SweepOutcome out = merge_sweeps(o->inputs, o->out, o->allow_incomplete);
            std::vector<std::string> keys;
            read_sweep_rows(o->out, &keys);
            print_summary(nullptr, keys, out, o->out, o->quiet);
            if (!o->no_plot) plot(o->out, o->quiet);
            return static_cast<int>(kExitOk);
          }};
}

}  // namespace rendezvous::cli
