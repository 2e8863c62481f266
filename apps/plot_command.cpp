// `rendezvous plot DIR`: the figures, animation and report of a run output
// (docs/figures.md), made by the project's plotting package.

#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "plotting.hpp"

namespace rendezvous::cli {

Subcommand add_plot_command(CLI::App& parent) {
  struct Options {
    std::string dir;
    bool no_animation = false;
    bool no_report = false;
    std::string formats = "png,svg";
    bool quiet = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* app = parent.add_subcommand(
      "plot", "Make the paper's figures, an animation and DIR/report.html from a run output "
              "directory (docs/figures.md)");
  app->add_option("dir", options->dir, "Output directory of `rendezvous run`")->required();
  app->add_option("--formats", options->formats, "Figure formats, from png, svg, pdf")
      ->capture_default_str();
  app->add_flag("--no-animation", options->no_animation, "Skip figures/animation.mp4");
  app->add_flag("--no-report", options->no_report, "Skip report.html");
  app->add_flag("--quiet,-q", options->quiet, "Print nothing on success");
  return {app, [options]() {
            std::vector<std::string> args{"--formats", options->formats};
            if (options->no_animation) args.emplace_back("--no-animation");
            if (options->no_report) args.emplace_back("--no-report");
            if (options->quiet) args.emplace_back("-q");
            switch (run_plotter(options->dir, args)) {
              case kPlotOk: return static_cast<int>(kExitOk);
              case kPlotBadInput: return static_cast<int>(kExitInvalidInput);  // message printed
              case kPlotMissingDependency: return static_cast<int>(kExitPlotDependency);
              default: return static_cast<int>(kExitInternal);
            }
          }};
}

}  // namespace rendezvous::cli
