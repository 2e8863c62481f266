// `rendezvous sweep SCENARIO` and `rendezvous sweep-merge OUT DIR...`: Monte Carlo
// sweeps (docs/sweep.md). Thin: parse, run the sweep library, print, plot.

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "plotting.hpp"
#include "progress.hpp"
#include "rendezvous/io/scenario.hpp"
#include "rendezvous/sweep/sweep.hpp"

namespace rendezvous::cli {
namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_sigint(int) {
  g_stop.store(true);
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C kills at once (finished runs are safe)
  std::signal(SIGTERM, SIG_DFL);
}

/// python3 -m rendezvous_plot.sweep DIR (docs/sweep.md), found as `rendezvous plot`
/// finds its package (plotting.hpp). A failure is a warning: the sweep succeeded.
void plot(const std::string& dir, bool quiet) {
  std::fflush(stdout);
  const int status =
      run_plot_module("rendezvous_plot.sweep", dir,
                      quiet ? std::vector<std::string>{"-q"} : std::vector<std::string>{});
  if (status != kPlotOk)
    std::cerr << "rendezvous sweep: warning: plotting failed (python3 -m rendezvous_plot.sweep " << dir
              << " exited with status " << status << "); runs.csv and summary.csv are written"
              << std::endl;
}

/// Whether the peak v and omega columns apply: the sweep's team has a model with
/// states v and omega (unicycles); for a merge, which has no scenario, whether any
/// run moved with a v or omega.
bool peaks_of_v_omega_apply(const SweepSpec* spec, const SweepOutcome& o) {
  if (spec) {
    const Scenario base = parse_scenario_text(spec->base_text, spec->overrides, spec->origin);
    return std::any_of(base.setup.robots.begin(), base.setup.robots.end(), [](const RobotSetup& r) {
      const std::vector<std::string> names = r.model->state_names();
      return std::find(names.begin(), names.end(), "v") != names.end();
    });
  }
  return std::any_of(o.summary.begin(), o.summary.end(), [](const PointSummary& p) {
    return p.max_peak_linear_speed > 0.0 || p.max_peak_angular_speed > 0.0;
  });
}

void print_summary(const SweepSpec* spec, const std::vector<std::string>& keys, const SweepOutcome& o,
                   const std::string& dir, bool quiet) {
  if (quiet) return;
  std::cout << summary_table(keys, o.summary, peaks_of_v_omega_apply(spec, o));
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
    bool resume = false, no_plots = false, quiet = false, reference = false, force = false;
    std::string engine;
  };
  auto o = std::make_shared<Options>();
  CLI::App* app =
      parent.add_subcommand("sweep", "Monte Carlo sweep of a scenario's sweep: block (docs/sweep.md)");
  add_scenario_argument(*app, o->scenario, "Scenario file with a sweep: block (docs/sweep.md)");
  add_set_option(*app, o->overrides, "; sweep.* keys too");
  add_out_option(*app, o->out, "out/<scenario file stem>-sweep");
  app->add_option("--shard", o->shard, "Run part K of N (K/N, 1-based), for job arrays")
      ->type_name("K/N");
  app->add_option("--threads", o->threads, "Worker threads (default: all cores)")->type_name("N");
  app->add_flag("--resume", o->resume, "Continue an interrupted sweep in --out");
  add_engine_option(*app, o->engine);
  app->add_flag("--force", o->force,
                "Replace --out even if it holds files that are not an earlier sweep's output "
                "(they are deleted)");
  app->add_flag("--reference", o->reference, "The same as --engine reference (kept for old scripts)");
  add_no_plots_flag(*app, o->no_plots, "Do not call rendezvous_plot.sweep at the end", true);
  add_quiet_flag(*app, o->quiet, "No progress, no table");
  return {app, [o]() {
            check_scenario_file(o->scenario);
            const SweepSpec spec = load_sweep(o->scenario, o->overrides);
            SweepOptions opt;
            opt.shard = parse_shard(o->shard);
            opt.threads = o->threads;
            opt.resume = o->resume;
            opt.force = o->force;
            opt.engine = o->reference ? EngineKind::kReference : engine_kind_from_string(o->engine);
            // auto never falls back silently: one stderr line, the first time a run does
            opt.engine_note = [](const std::string& note) {
              if (isatty(STDERR_FILENO) == 1) std::cerr << "\r\033[K";  // past the progress bar
              std::cerr << "rendezvous: " << note << std::endl;
            };
            opt.out_dir = o->out;
            if (opt.out_dir.empty()) {
              const std::string stem = std::filesystem::path(o->scenario).stem().string();
              opt.out_dir = "out/" + stem + "-sweep";
              if (opt.shard.count > 1) opt.out_dir += "-shard" + o->shard.substr(0, o->shard.find('/'));
            }
            opt.stop = &g_stop;
            ProgressReporter progress("rendezvous sweep:", ProgressReporter::Unit::kRuns, o->quiet);
            opt.progress = [&progress](long done, long total) {
              progress.update(static_cast<double>(done), static_cast<double>(total));
            };
            std::signal(SIGINT, on_sigint);
            std::signal(SIGTERM, on_sigint);
            const SweepOutcome out = run_sweep(spec, opt);
            std::signal(SIGINT, SIG_DFL);
            std::signal(SIGTERM, SIG_DFL);
            std::vector<std::string> keys;
            for (const SweepAxis& a : spec.grid) keys.push_back(a.key);
            progress.finish();
            if (!out.complete) {
              print_error("interrupted: " + std::to_string(out.done) + " of " +
                          std::to_string(out.total) + " runs finished and saved in " + out.saved_in +
                          "; continue with --resume --out " + opt.out_dir);
              return static_cast<int>(kExitInterrupted);
            }
            print_summary(&spec, keys, out, opt.out_dir, o->quiet);
            if (!o->no_plots && opt.shard.count == 1) plot(opt.out_dir, o->quiet);
            return static_cast<int>(kExitOk);
          }};
}

Subcommand add_sweep_merge_command(CLI::App& parent) {
  struct Options {
    std::string out;
    std::vector<std::string> inputs;
    bool allow_incomplete = false, no_plots = false, quiet = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* app =
      parent.add_subcommand("sweep-merge", "combine the --out directories of the shards of one sweep");
  app->add_option("out", o->out, "merged output directory")->required();
  app->add_option("inputs", o->inputs, "shard output directories")->required();
  app->add_flag("--allow-incomplete", o->allow_incomplete, "merge even if runs are missing");
  add_no_plots_flag(*app, o->no_plots, "Do not call rendezvous_plot.sweep at the end", true);
  add_quiet_flag(*app, o->quiet, "No table");
  return {app, [o]() {
            const SweepOutcome out = merge_sweeps(o->inputs, o->out, o->allow_incomplete);
            std::vector<std::string> keys;
            read_sweep_rows(o->out, &keys);
            print_summary(nullptr, keys, out, o->out, o->quiet);
            if (!o->no_plots) plot(o->out, o->quiet);
            return static_cast<int>(kExitOk);
          }};
}

}  // namespace rendezvous::cli
