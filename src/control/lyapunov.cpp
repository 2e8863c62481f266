#include "rendezvous/control/lyapunov.hpp"

#include "rendezvous/error.hpp"

namespace rendezvous {

LyapunovValue lyapunov_function(const SensingGraph& graph, std::span<const LyapunovRobotTerms> robots) {
  Eigen::VectorXd scratch;
  return lyapunov_function(graph, robots, scratch);
}

LyapunovValue lyapunov_function(const SensingGraph& graph, std::span<const LyapunovRobotTerms> robots,
                                Eigen::VectorXd& scratch) {
  require(static_cast<int>(robots.size()) == graph.num_nodes(), "lyapunov_function: expected ",
          graph.num_nodes(), " robots, got ", robots.size());
  LyapunovValue v;
  for (const Edge& e : graph.edges()) {
    require(robots[e.i].q.size() == robots[e.j].q.size(), "lyapunov_function: robots ", e.i, " and ",
            e.j, " have different dimensions");
    v.distance += e.weight * (robots[e.i].q - robots[e.j].q).norm();
  }
  for (const LyapunovRobotTerms& r : robots) {
    require(r.gamma > 0.0, "lyapunov_function: gamma must be > 0, got ", r.gamma);
    scratch.noalias() = r.M * r.s;  // M_i s_i, evaluated as s.dot(M * s) would
    v.kinetic += 0.5 * r.s.dot(scratch);
    v.estimation += 0.5 / r.gamma * r.theta_tilde.squaredNorm();
  }
  v.total = v.distance + v.kinetic + v.estimation;
  return v;
}

double lyapunov_derivative(std::span<const LyapunovRobotTerms> robots) {
  double rate = 0.0;
  for (const LyapunovRobotTerms& r : robots) rate -= r.k_c * r.s.squaredNorm() + r.qd_r.squaredNorm();
  return rate;
}

}  // namespace rendezvous
