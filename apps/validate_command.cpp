// `rendezvous validate SCENARIO`: parse and check a scenario without running it.

#include <cstdio>
#include <initializer_list>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "rendezvous/io/scenario.hpp"

namespace rendezvous::cli {
namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// "; realism: sensing noise_std_deg 2, latency_s 0.1, range 3; actuation velocity,
/// max_speed 0.22" naming every setting that is not the default (the keys of
/// docs/scenario-format.md), or "" when realism is off.
/// "key value" for each listed field of `x` that differs from its default.
template <typename Settings>
std::vector<std::string> changed(
    const Settings& x, std::initializer_list<std::pair<const char*, double Settings::*>> fields) {
  const Settings defaults{};
  std::vector<std::string> out;
  for (const auto& [key, member] : fields) {
    if (x.*member != defaults.*member) out.push_back(std::string(key) + " " + number(x.*member));
  }
  return out;
}

std::string describe_realism(const RealismSettings& re) {
  if (!re.active()) return "";
  std::vector<std::string> parts;
  const auto group = [&parts](const std::string& name, const std::vector<std::string>& items) {
    if (items.empty()) return;
    std::string g = name;
    for (std::size_t k = 0; k < items.size(); ++k) g += (k == 0 ? " " : ", ") + items[k];
    parts.push_back(g);
  };
  if (re.sensing.active()) {
    using S = SensingRealism;
    std::vector<std::string> items =
        changed(re.sensing, {{"noise_std_deg", &S::noise_std_deg},
                             {"bias_std_deg", &S::bias_std_deg},
                             {"sample_rate_hz", &S::sample_rate_hz},
                             {"latency_s", &S::latency_s},
                             {"dropout_probability", &S::dropout_probability},
                             {"range", &S::range},
                             {"fov_deg", &S::fov_deg}});
    if (re.sensing.rate == BearingRateSource::kEstimated) items.push_back("rate estimated");
    group("sensing", items);
  }
  if (re.actuation.active()) {
    using A = ActuationRealism;
    std::vector<std::string> items = {re.actuation.command == CommandPath::kVelocity ? "velocity"
                                                                                     : "force"};
    for (const std::string& i : changed(re.actuation, {{"max_force", &A::max_force},
                                                       {"max_torque", &A::max_torque},
                                                       {"max_speed", &A::max_speed},
                                                       {"max_turn_rate", &A::max_turn_rate}})) {
      items.push_back(i);
    }
    group("actuation", items);
  }
  if (re.plant.active()) {
    using P = PlantMismatch;
    group("plant", changed(re.plant, {{"linear_friction", &P::linear_friction},
                                      {"angular_friction", &P::angular_friction},
                                      {"linear_offset", &P::linear_offset},
                                      {"angular_offset", &P::angular_offset},
                                      {"mass_scale", &P::mass_scale}}));
  }
  if (re.projection.enabled) parts.push_back("theta_projection on");
  std::string out = "; realism:";
  for (std::size_t k = 0; k < parts.size(); ++k) out += (k == 0 ? " " : "; ") + parts[k];
  return out;
}

}  // namespace

Subcommand add_validate_command(CLI::App& parent) {
  struct Options {
    std::string scenario;
    std::vector<std::string> sets;
    bool resolved = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* app =
      parent.add_subcommand("validate", "Parse and validate a scenario; print a one-line description");
  add_scenario_argument(*app, options->scenario, "Scenario file (docs/scenario-format.md)");
  add_set_option(*app, options->sets);
  app->add_flag("--resolved", options->resolved,
                "Print the resolved scenario (every default and random draw) as YAML");

  return {app, [options]() {
            check_scenario_file(options->scenario);
            const Scenario sc = load_scenario(options->scenario, options->sets);
            for (const std::string& w : sc.warnings) print_warning(w);
            if (options->resolved) {
              std::cout << emit_resolved(sc);
            } else {
              std::cout << "scenario OK: " << summarize_scenario(sc)
                        << describe_realism(sc.setup.realism)
                        << (sc.setup.plant ? "; plant " + sc.setup.plant->name() : "") << "\n";
            }
            return static_cast<int>(kExitOk);
          }};
}

}  // namespace rendezvous::cli
