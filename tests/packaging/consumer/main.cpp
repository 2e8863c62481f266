// A downstream project: one evaluation of law (4) for a planar point mass with the
// core library, and a short simulated run from a scenario text with rendezvous::io.
#include <iostream>
#include <memory>
#include <vector>

#include <rendezvous/control/adaptive_rendezvous_controller.hpp>
#include <rendezvous/io/scenario.hpp>
#include <rendezvous/model/point_mass.hpp>
#include <rendezvous/sensing/bearing.hpp>
#include <rendezvous/sim/simulator.hpp>

int main() {
  auto model = std::make_shared<rendezvous::PointMassModel>(rendezvous::PointMassParameters{});
  rendezvous::AdaptiveRendezvousController controller(model, {5.0, 0.5});
  Eigen::Vector2d q_i(0.0, 0.0), q_j(1.0, 0.0), zero(0.0, 0.0);
  const auto reading = rendezvous::sense_bearing(q_i, q_j, zero, zero, 0.1);
  std::vector<rendezvous::NeighbourMeasurement> meas{{1.0, reading.g, reading.gd}};
  Eigen::VectorXd x = Eigen::VectorXd::Zero(4);
  Eigen::VectorXd theta_hat = Eigen::VectorXd::Zero(model->num_params());
  const auto out = controller.compute(x, meas, theta_hat);
  std::cout << "tau = " << out.tau.transpose() << "\n";

  const auto scenario = rendezvous::parse_scenario_text(R"(
name: consumer
robots:
  - {name: a, model: {type: point_mass, dim: 2, mass: 1.0}, initial_pose: [0.0, 0.0], theta_hat: zeros}
  - {name: b, model: {type: point_mass, dim: 2, mass: 2.0}, initial_pose: [2.0, 0.0], theta_hat: zeros}
graph: {type: path}
sensing: {delta: 0.1}
simulation: {duration: 5}
)");
  const auto result = rendezvous::Simulator(scenario.setup).run();
  std::cout << "rendezvous reached: " << result.summary.rendezvous_reached << "\n";
  return out.tau.allFinite() && result.summary.rendezvous_reached ? 0 : 1;
}
