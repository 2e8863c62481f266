// `rendezvous run SCENARIO`: simulate and write the outputs of docs/file-formats.md.

#include <signal.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "plotting.hpp"
#include "progress.hpp"
#include "rendezvous/io/output_folder.hpp"
#include "rendezvous/io/run_output.hpp"
#include "rendezvous/io/scenario.hpp"
#include "rendezvous/sim/engine.hpp"
#include "rendezvous/sim/simulator.hpp"
#ifdef RENDEZVOUS_WITH_MUJOCO
#include <filesystem>

#include "rendezvous/mujoco/mujoco_renderer.hpp"
#endif
#ifdef RENDEZVOUS_HAVE_RUN_MCAP
#include "rendezvous_deploy/foxglove_server.hpp"
#include "rendezvous_deploy/ros2_schemas.hpp"
#include "rendezvous_deploy/run_mcap.hpp"
#endif

namespace rendezvous::cli {
namespace {

std::string seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", t);
  return buf;
}

/// e.g. "rendezvous reached at t = 4.12 s; lost at 28.00 s (event: relocate tb3_5);
/// regained at 33.90 s; final total distance 1.71 m, spread 0.58 m; 9 collisions, the
/// first at t = 11.39 s"
std::string describe_run(const Scenario& sc, const RunSummary& s) {
  std::string out;
  if (s.rendezvous_time) {
    out = "rendezvous reached at t = " + seconds(*s.rendezvous_time) + " s";
  } else {
    out = "rendezvous not reached by t = " + seconds(s.end_time) + " s";
  }
  for (const EventOutcome& e : s.events) {
    const std::string what =
        "(event: relocate " + sc.setup.robots[static_cast<std::size_t>(e.robot)].name + ")";
    if (e.lost) {
      out += "; lost at " + seconds(e.time) + " s " + what;
    } else {
      out += "; event at " + seconds(e.time) + " s " + what;
    }
    if (e.regained_time) {
      out += e.lost ? "; regained at " + seconds(*e.regained_time) + " s"
                    : "; rendezvous at " + seconds(*e.regained_time) + " s";
    } else {
      out += "; not regained by " + seconds(s.end_time) + " s";
    }
  }
  // Joint-space teams (arms) measure distances in radians: the unit of q when every robot
  // shares it, metres otherwise (as before for mixed teams).
  const std::string first_unit = sc.setup.robots.front().model->position_unit();
  const bool one_unit =
      std::all_of(sc.setup.robots.begin(), sc.setup.robots.end(),
                  [&](const RobotSetup& r) { return r.model->position_unit() == first_unit; });
  const std::string unit = " " + (one_unit ? first_unit : std::string("m"));
  out += "; final total distance " + seconds(s.final_total_distance) + unit + ", spread " +
         seconds(s.final_spread) + unit;
  // Bodies (docs/bodies.md): robots that ran into each other, said on the same line.
  if (s.collisions > 0) {
    out += "; " + std::to_string(s.collisions) + (s.collisions == 1 ? " collision" : " collisions") +
           ", the first at t = " + seconds(*s.first_collision_time) + " s";
  }
  return out;
}

/// SIGINT, SIGTERM and SIGHUP while a run is under way. During the simulation the
/// staging folder is still empty: the handler removes it (rmdir is async-signal-safe)
/// and lets the signal end the process. Afterwards it only records the signal, and
/// the run discards the staging folder at its next check, so an interrupted run
/// leaves neither a half-written folder nor a changed --out.
volatile std::sig_atomic_t g_signal = 0;
std::atomic<const char*> g_empty_staging{nullptr};

extern "C" void on_stop_signal(int sig) {
  if (const char* dir = g_empty_staging.load()) {
    ::rmdir(dir);
    ::signal(sig, SIG_DFL);
    ::raise(sig);
    return;
  }
  g_signal = sig;
}

void catch_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;  // no SA_RESTART: waiting for the plotter returns EINTR
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) sigaction(sig, &sa, nullptr);
}

/// Ends the process with the recorded signal after discarding the staging folder.
void stop_if_signalled(OutputFolder& folder) {
  if (g_signal == 0) return;
  const int sig = g_signal;
  folder.discard();
  print_error("interrupted by signal " + std::to_string(sig) + "; " + folder.target() + " is unchanged");
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

}  // namespace

Subcommand add_run_command(CLI::App& parent) {
  struct Options {
    std::string scenario;
    std::string out;
    std::vector<std::string> sets;
    bool no_timing = false;
    bool no_plots = false;
    bool quiet = false;
    std::string engine;
    bool force = false;
    bool mcap = false;
    int live_port = -1;
    std::string live_address = "127.0.0.1";
    int threads = 0;  // 0: run_threads()
  };
  auto options = std::make_shared<Options>();
  CLI::App* app =
      parent.add_subcommand("run",
                            "Simulate a scenario and write timeseries.csv, robots.csv, summary.json and "
                            "scenario.yaml (docs/file-formats.md)");
  add_scenario_argument(*app, options->scenario, "Scenario file (docs/scenario-format.md)");
  add_out_option(*app, options->out, "out/<scenario name>");
  add_set_option(*app, options->sets);
  app->add_flag("--no-timing", options->no_timing,
                "Write wall_time_s as null so identical runs give byte-identical files");
  add_no_plots_flag(*app, options->no_plots,
                    "Do not make figures, animation and report.html (rendezvous plot DIR makes "
                    "them later)",
                    false);
  add_quiet_flag(*app, options->quiet, "No progress, and nothing printed on success");
  add_engine_option(*app, options->engine);
#ifdef RENDEZVOUS_HAVE_RUN_MCAP
  app->add_flag("--mcap", options->mcap,
                "Also write run.mcap: the run as a ROS 2 bag (poses, odometry, bearings, status; "
                "docs/file-formats.md)");
  app->add_option("--foxglove", options->live_port,
                  "Serve the run live over the Foxglove WebSocket protocol on this port while it "
                  "runs (0: any free port; the same topics as run.mcap)")
      ->check(CLI::Range(0, 65535));
  app->add_option("--foxglove-address", options->live_address,
                  "Address of the live view (default 127.0.0.1; any other address exposes the run "
                  "to that network)");
#endif
  app->add_flag("--force", options->force,
                "Replace --out even if it holds files that are not an earlier run's output "
                "(they are deleted)");
  app->add_option(
         "--threads", options->threads,
         "Threads inside the run (default: 2 for a team of at least " +
             std::to_string(kThreadedRunRobots) +
             " robots on a machine with 2 or more cores, else 1; every count writes the same files)")
      ->type_name("N")
      ->check(CLI::Range(1, 256));

  return {
      app, [options]() {
        check_scenario_file(options->scenario);
        const Scenario sc = load_scenario(options->scenario, options->sets);
        for (const std::string& w : sc.warnings) print_warning(w);
        const std::string dir = options->out.empty() ? "out/" + sc.name : options->out;
        // Checked before a long simulation, not after; everything is written into
        // the staging folder and replaces dir as a whole at the end.
        OutputFolder folder(dir, OutputKind::kRun, options->force);
        struct Armed {  // the handler's rmdir only while the simulation runs
          explicit Armed(const std::string& d) { g_empty_staging.store(d.c_str()); }
          ~Armed() { g_empty_staging.store(nullptr); }
        };
        std::optional<Armed> armed(std::in_place, folder.staging());
        catch_stop_signals();
        EngineOptions engine;
        engine.kind = engine_kind_from_string(options->engine);
        engine.threads = options->threads > 0
                             ? options->threads
                             : run_threads(sc.setup.robots.size(), std::thread::hardware_concurrency());
#ifdef __GLIBC__
        // One malloc arena for the run's threads: they allocate little (the set-up's and
        // the write's second thread), and a second arena's memory is touched afresh
        // (page faults) instead of reusing what the first freed (bench/README.md, session 15).
        if (engine.threads > 1) mallopt(M_ARENA_MAX, 1);
#endif
#ifdef RENDEZVOUS_HAVE_RUN_MCAP
        // The live view: each sample is encoded and sent as soon as the engine makes it.
        std::optional<deploy::RunMessages> live_messages;
        std::optional<deploy::FoxgloveServer> live;
        if (options->live_port >= 0) {
          live_messages.emplace(sc.setup);
          std::vector<deploy::FoxgloveServer::Channel> channels;
          for (const auto& t : live_messages->topics())
            channels.push_back({t.topic, t.type, deploy::ros2msg_schema(t.type)});
          live.emplace(options->live_address, options->live_port, std::move(channels), "rendezvous run");
          std::cerr << "rendezvous run: live view (foxglove.websocket.v1) on ws://"
                    << options->live_address << ":" << live->port() << std::endl;
          engine.on_sample = [&](const TeamSample& sample) {
            live_messages->encode(sample, [&](std::size_t topic, std::uint64_t t_ns,
                                              std::span<const std::uint8_t> cdr) {
              live->publish(topic, t_ns, cdr);
            });
          };
        }
#endif
        RunResult result;
        {
          ProgressReporter progress("rendezvous run: simulating",
                                    ProgressReporter::Unit::kSimulatedSeconds, options->quiet);
          result = run_simulation(sc.setup, engine, [&progress](double t, double duration) {
            progress.update(t, duration);
          });
        }
        armed.reset();
        // auto never falls back silently: one line naming the unsupported feature
        // (with --quiet it is only in summary.json's engine_note)
        if (!result.engine_note.empty() && !options->quiet)
          std::cerr << "rendezvous: " << result.engine_note << "\n";
        stop_if_signalled(folder);
        WriteOptions write;
        write.timing = !options->no_timing;
        write.threads = engine.threads;
        write_run_files(folder.staging(), sc, result, write);
#ifdef RENDEZVOUS_HAVE_RUN_MCAP
        if (options->mcap) deploy::write_run_mcap(folder.staging() + "/run.mcap", sc.setup, result);
#endif
        stop_if_signalled(folder);
#ifdef RENDEZVOUS_WITH_MUJOCO
        // The robots themselves, drawn by MuJoCo's offscreen renderer (docs/physics.md);
        // report.html shows figures/mujoco.mp4. A failure only warns, as plotting does.
        if (const auto* mj = dynamic_cast<const MujocoPlant*>(sc.setup.plant.get());
            mj && !options->no_plots && !result.samples.empty()) {
          if (!options->quiet)
            std::cerr << "rendezvous run: rendering the MuJoCo robots (figures/mujoco.mp4)" << std::endl;
          try {
            std::filesystem::create_directories(folder.staging() + "/figures");
            render_run_video(*mj, result, folder.staging() + "/figures/mujoco.mp4");
          } catch (const InvalidArgument& e) {
            std::cerr << "rendezvous: warning: " << e.what() << "\n";
          }
        }
#endif
        if (!options->no_plots) {
          // The data files are complete at this point; plotting problems only warn
          // (the plotter prints its own one-line warning or error).
          if (!options->quiet) {
            std::fflush(stdout);
            std::cerr << "rendezvous run: making figures, animation and report.html in " << dir
                      << " (--no-plots skips this)" << std::endl;
          }
          const int plot = run_plotter(folder.staging(), {"-q"}, &g_signal);
          stop_if_signalled(folder);
          if (plot != kPlotOk && plot != kPlotMissingDependency) {
            std::cerr << "rendezvous: warning: figures not written (plotter exit " << plot
                      << "); the run's data files are complete\n";
          }
        }
        folder.publish();

        const RunSummary& s = result.summary;
        if (!options->quiet || s.status != RunStatus::kOk) {
          std::cout << describe_run(sc, s) << "\n";
          std::cout << "results in " << dir << "\n";
        }
        std::string why = s.message;
        if (why.empty()) {
          why = "at t = " + seconds(s.failed_time.value_or(s.end_time)) + " s";
          if (s.failed_robot) {
            why += " (robot " + sc.setup.robots[static_cast<std::size_t>(*s.failed_robot)].name + ")";
          }
        }
        switch (s.status) {
          case RunStatus::kOk: return static_cast<int>(kExitOk);
          case RunStatus::kDiverged:
            print_error("run diverged: " + why + "; results in " + dir);
            return static_cast<int>(kExitDiverged);
          case RunStatus::kCoincidence:
            print_error("run stopped: " + why + "; results in " + dir);
            return static_cast<int>(kExitCoincidence);
        }
        return static_cast<int>(kExitInternal);
      }};
}

}  // namespace rendezvous::cli
