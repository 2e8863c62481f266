// `rendezvous validate SCENARIO`: parse and check a scenario without running it.

#include <cstdio>
#include <iostream>
#include <limits>
#include <string>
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
std::string describe_realism(const RealismSettings& re) {
  if (!re.active()) return "";
  std::vector<std::string> parts;
  const auto group = [&parts](const std::string& name, const std::vector<std::string>& items) {
    if (items.empty()) return;
    std::string g = name;
    for (std::size_t k = 0; k < items.size(); ++k) g += (k == 0 ? " " : ", ") + items[k];
    parts.push_back(g);
  };
  const auto set = [](std::vector<std::string>& out, const char* key, double v, double off) {
    if (v != off) out.push_back(std::string(key) + " " + number(v));
  };
  const double inf = std::numeric_limits<double>::infinity();
  if (re.sensing.active()) {
    const SensingRealism& x = re.sensing;
    const SensingRealism d;
    std::vector<std::string> items;
    set(items, "noise_std_deg", x.noise_std_deg, d.noise_std_deg);
    set(items, "bias_std_deg", x.bias_std_deg, d.bias_std_deg);
    if (x.rate == BearingRateSource::kEstimated) items.push_back("rate estimated");
    set(items, "sample_rate_hz", x.sample_rate_hz, d.sample_rate_hz);
    set(items, "latency_s", x.latency_s, d.latency_s);
    set(items, "dropout_probability", x.dropout_probability, d.dropout_probability);
    set(items, "range", x.range, inf);
    set(items, "fov_deg", x.fov_deg, d.fov_deg);
    group("sensing", items);
  }
  if (re.actuation.active()) {
    const ActuationRealism& x = re.actuation;
    std::vector<std::string> items;
    items.push_back(x.command == CommandPath::kVelocity ? "velocity" : "force");
    set(items, "max_force", x.max_force, inf);
    set(items, "max_torque", x.max_torque, inf);
    set(items, "max_speed", x.max_speed, inf);
    set(items, "max_turn_rate", x.max_turn_rate, inf);
    group("actuation", items);
  }
  if (re.plant.active()) {
    const PlantMismatch& x = re.plant;
    const PlantMismatch d;
    std::vector<std::string> items;
    set(items, "linear_friction", x.linear_friction, d.linear_friction);
    set(items, "angular_friction", x.angular_friction, d.angular_friction);
    set(items, "linear_offset", x.linear_offset, d.linear_offset);
    set(items, "angular_offset", x.angular_offset, d.angular_offset);
    set(items, "mass_scale", x.mass_scale, d.mass_scale);
    group("plant", items);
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
  CLI::App* app = parent.add_subcommand(
      "validate", "Parse and validate a scenario; print a one-line description");
  add_scenario_argument(*app, options->scenario, "Scenario file (docs/scenario-format.md)");
  add_set_option(*app, options->sets);
  app->add_flag("--resolved", options->resolved,
                "Print the resolved scenario (every default and random draw) as YAML");

  return {app, [options]() {
            check_scenario_file(options->scenario);
            const Scenario sc = load_scenario(options->scenario, options->sets);
            if (options->resolved) {
              std::cout << emit_resolved(sc);
            } else {
              std::cout << "scenario OK: " << summarize_scenario(sc)
                        << describe_realism(sc.setup.realism) << "\n";
            }
            return static_cast<int>(kExitOk);
          }};
}

}  // namespace rendezvous::cli
