// `rendezvous plot DIR`: the figures, animation and report of a run output
// (docs/figures.md), made by the project's plotting package. The options are the
// package's own (python3 -m rendezvous_plot --help), passed through unchanged; a test
// (tests/plots/test_cli.py, UsageText) holds the two lists equal.

#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "plotting.hpp"

namespace rendezvous::cli {

Subcommand add_plot_command(CLI::App& parent) {
  struct Options {
    std::string dir;
    std::string formats = "png,svg";
    int dpi = 150;
    std::string style = "default";
    bool titles = false;
    bool no_animation = false;
    bool no_report = false;
    std::string lyapunov_scale = "auto";
    std::string video = "embed";
    bool timing = false;
    bool quiet = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* app = parent.add_subcommand(
      "plot",
      "Make the paper's figures, an animation and DIR/report.html from a run output "
      "directory (docs/figures.md)");
  app->add_option("dir", o->dir, "Output directory of `rendezvous run`")->required();
  app->add_option("--formats", o->formats,
                  "Comma-separated figure formats from png, svg, pdf; the report embeds PNG")
      ->capture_default_str();
  app->add_option("--dpi", o->dpi, "PNG resolution in dots per inch")
      ->check(CLI::Range(1, 2400))
      ->capture_default_str();
  app->add_option("--style", o->style,
                  "paper: 3.5 in wide figures with serif 8 pt text (one column of a "
                  "two-column paper)")
      ->check(CLI::IsMember({"default", "paper"}))
      ->capture_default_str();
  app->add_flag("--titles", o->titles, "Put a title on every figure (none by default)");
  app->add_flag("--no-animation", o->no_animation, "Skip figures/animation.mp4");
  app->add_flag("--no-report", o->no_report, "Skip report.html");
  app->add_option("--lyapunov-scale", o->lyapunov_scale,
                  "y scale of the lyapunov figure; auto = log when V spans more than two "
                  "decades")
      ->check(CLI::IsMember({"auto", "linear", "log"}))
      ->capture_default_str();
  app->add_option("--video", o->video,
                  "embed: the animation inside report.html; link: a relative link to it")
      ->check(CLI::IsMember({"embed", "link"}))
      ->capture_default_str();
  app->add_flag("--timing", o->timing, "Print the time spent on each step");
  app->add_flag("--quiet,-q", o->quiet, "Print nothing on success (no progress either)");
  return {app, [o]() {
            std::vector<std::string> args{"--formats",
                                          o->formats,
                                          "--dpi",
                                          std::to_string(o->dpi),
                                          "--style",
                                          o->style,
                                          "--lyapunov-scale",
                                          o->lyapunov_scale,
                                          "--video",
                                          o->video};
            if (o->titles) args.emplace_back("--titles");
            if (o->no_animation) args.emplace_back("--no-animation");
            if (o->no_report) args.emplace_back("--no-report");
            if (o->timing) args.emplace_back("--timing");
            if (o->quiet) args.emplace_back("-q");
            switch (run_plotter(o->dir, args)) {
              case kPlotOk: return static_cast<int>(kExitOk);
              case kPlotBadInput: return static_cast<int>(kExitInvalidInput);  // message printed
              case kPlotMissingDependency: return static_cast<int>(kExitPlotDependency);
              default: return static_cast<int>(kExitInternal);
            }
          }};
}

}  // namespace rendezvous::cli
