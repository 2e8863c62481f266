// The options shared by the commands (apps/commands.hpp), and the messages for
// arguments a command does not know.

#include <filesystem>
#include <string>
#include <vector>

#include "commands.hpp"
#include "rendezvous/error.hpp"
#include "rendezvous/io/did_you_mean.hpp"

namespace rendezvous::cli {

CLI::Option* add_scenario_argument(CLI::App& app, std::string& path, const std::string& what) {
  return app.add_option("scenario", path, what)->required()->type_name("SCENARIO");
}

CLI::Option* add_set_option(CLI::App& app, std::vector<std::string>& sets, const std::string& extra) {
  return app
      .add_option("--set", sets,
                  "Override a scenario value, key.path=value (repeatable), e.g. "
                  "--set controller.k_c=2 --set robots[2].model.mass=1.5" +
                      extra)
      ->allow_extra_args(false)
      ->type_name("KEY=VALUE");
}

CLI::Option* add_out_option(CLI::App& app, std::string& dir, const std::string& default_text) {
  return app.add_option("--out", dir, "Output directory (default: " + default_text + ")")
      ->type_name("DIR");
}

CLI::Option* add_quiet_flag(CLI::App& app, bool& quiet, const std::string& what) {
  return app.add_flag("--quiet,-q", quiet, what);
}

void add_no_plots_flag(CLI::App& app, bool& no_plots, const std::string& what, bool old_no_plot) {
  app.add_flag("--no-plots", no_plots, what);
  if (!old_no_plot) return;
  app.add_flag_callback(
         "--no-plot",
         [&no_plots] {
           no_plots = true;
           static bool warned = false;
           if (!warned) print_warning("--no-plot is deprecated; use --no-plots");
           warned = true;
         },
         "Deprecated spelling of --no-plots")
      ->group("");  // hidden from --help
}

void check_scenario_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw InvalidArgument(path +
                          ": is a directory, expected a scenario file (YAML, "
                          "docs/scenario-format.md; examples in scenarios/)");
  }
}

std::string unknown_arguments_message(const CLI::App& subcommand) {
  const std::vector<std::string> extra = subcommand.remaining();
  if (extra.empty()) return "";
  std::vector<std::string> names;  // the options --help lists
  for (const CLI::Option* o : subcommand.get_options()) {
    if (o->get_group().empty()) continue;
    for (const std::string& l : o->get_lnames()) names.push_back("--" + l);
    for (const std::string& s : o->get_snames()) names.push_back("-" + s);
  }
  const std::string command = subcommand.get_name();
  const std::string& first = extra.front();
  if (first.starts_with("-")) {
    const std::string flag = first.substr(0, first.find('='));
    return command + ": unknown option " + flag + did_you_mean(flag, names) + " (see rendezvous " +
           command + " --help)";
  }
  return command + ": unexpected argument '" + first + "' (see rendezvous " + command + " --help)";
}

}  // namespace rendezvous::cli
