// A scenario built in C++ rather than read from a file: N TurtleBot3 Burgers
// evenly spaced on a circle, each heading along the tangent, a ring graph plus
// the chords to the opposite robot. It runs the closed loop of law (21) and
// writes the run's outputs (docs/file-formats.md), which `rendezvous plot DIR`
// turns into figures.
//
//   circle_team [OUT_DIR] [N]        (default out/circle_team, 8 robots)
//
// The scenario is a tree of the scenario format (docs/scenario-format.md), built
// node by node, so it is validated like a file and the run's scenario.yaml
// reproduces it. Build against an installed rendezvous (examples/CMakeLists.txt).

#include <cmath>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <numbers>
#include <string>

#include <yaml-cpp/yaml.h>

#include <rendezvous/io/run_output.hpp>
#include <rendezvous/io/scenario.hpp>
#include <rendezvous/sim/simulator.hpp>

namespace {

/// The scenario for n robots on a circle of radius `radius` [m].
YAML::Node circle_scenario(int n, double radius) {
  YAML::Node root;
  root["name"] = "circle_team";
  root["description"] = std::to_string(n) + " Burgers on a circle of radius " + std::to_string(radius) +
                        " m, built in C++ (examples/circle_team.cpp)";
  YAML::Node robots;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    YAML::Node r;
    r["name"] = "tb3_" + std::to_string(i);
    r["model"]["type"] = "unicycle";
    r["model"]["preset"] = "turtlebot3_burger";
    // Centroid on the circle, heading along the tangent: [x_o, y_o, phi].
    r["initial_pose"].push_back(radius * std::cos(a));
    r["initial_pose"].push_back(radius * std::sin(a));
    r["initial_pose"].push_back(a + std::numbers::pi / 2);
    robots.push_back(r);
  }
  root["robots"] = robots;
  YAML::Node edges;
  for (int i = 0; i < n; ++i) {
    YAML::Node ring;
    ring.push_back(i);
    ring.push_back((i + 1) % n);
    edges.push_back(ring);
    if (n % 2 == 0 && i < n / 2 && n > 4) {  // the chord to the opposite robot
      YAML::Node chord;
      chord.push_back(i);
      chord.push_back(i + n / 2);
      edges.push_back(chord);
    }
  }
  root["graph"]["type"] = "edges";
  root["graph"]["edges"] = edges;
  root["controller"]["k_c"] = 5.0;  // the paper's gains
  root["controller"]["gamma"] = 0.5;
  root["sensing"]["delta"] = 0.6;  // proximity threshold of (22) [m]
  root["simulation"]["duration"] = 20.0;
  root["simulation"]["output_rate_hz"] = 20.0;
  return root;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "out/circle_team";
  const int n = argc > 2 ? std::atoi(argv[2]) : 8;
  try {
    const rendezvous::Scenario scenario =
        rendezvous::parse_scenario(circle_scenario(n, 2.0), {}, "circle_team");
    std::cout << "scenario: " << rendezvous::summarize_scenario(scenario) << "\n";
    const rendezvous::RunResult result = rendezvous::Simulator(scenario.setup).run();
    rendezvous::write_run_output(out, scenario, result);
    const rendezvous::RunSummary& s = result.summary;
    if (s.rendezvous_time) {
      std::cout << "rendezvous reached at t = " << *s.rendezvous_time << " s";
    } else {
      std::cout << "rendezvous not reached by t = " << s.end_time << " s";
    }
    std::cout << "; final spread " << s.final_spread << " m; outputs in " << out << "\n";
    return s.status == rendezvous::RunStatus::kOk && s.rendezvous_reached ? 0 : 1;
  } catch (const std::exception& e) {  // ScenarioError, OutputError: one line
    std::cerr << "circle_team: error: " << e.what() << "\n";
    return 2;
  }
}
