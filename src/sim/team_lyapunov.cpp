#include "rendezvous/sim/team_lyapunov.hpp"

#include <algorithm>
#include <cmath>

#include "rendezvous/error.hpp"
#include "rendezvous/model/point_mass.hpp"

namespace rendezvous {

TeamLyapunov::TeamLyapunov(const SimulationSetup& setup) : s_(setup) {
  require(setup.graph && !setup.robots.empty(), "TeamLyapunov: needs a graph and robots");
  const SensingGraph& graph = *setup.graph;
  n_ = static_cast<int>(setup.robots.size());
  d_ = setup.robots.front().model->num_dofs();
  num_edges_ = graph.num_edges();
  require(graph.num_nodes() == n_, "TeamLyapunov: the graph has ", graph.num_nodes(), " nodes for ", n_,
          " robots");
  int offset = 0;
  for (const RobotSetup& r : setup.robots) {
    require(r.model->num_dofs() == d_, "TeamLyapunov: every robot needs ", d_, " degrees of freedom");
    x_off_.push_back(offset);
    offset += r.model->num_states();
    th_off_.push_back(offset);
    offset += r.model->num_params();
    const auto* pm = dynamic_cast<const PointMassModel*>(r.model.get());
    point_mass_.push_back(pm != nullptr);
    mass_.push_back(pm ? pm->parameters().mass : 0.0);
  }
  nb_begin_.push_back(0);
  for (int i = 0; i < n_; ++i) {
    for (const Neighbour& nb : graph.neighbours(i)) {
      nb_edge_.push_back(nb.edge);
      nb_a_.push_back(nb.a_ij);
      nb_sign_.push_back(nb.j > i ? 1.0 : -1.0);  // g_ji = -g_ij
    }
    nb_begin_.push_back(static_cast<int>(nb_edge_.size()));
  }
  for (const Edge& e : graph.edges()) {
    lo_.push_back(std::min(e.i, e.j));
    hi_.push_back(std::max(e.i, e.j));
  }
  const std::size_t nd = static_cast<std::size_t>(n_) * d_;
  q_.assign(nd, 0.0);
  qd_.assign(nd, 0.0);
  sv_.assign(nd, 0.0);
  g_.assign(static_cast<std::size_t>(num_edges_) * d_, 0.0);
  dist_.assign(num_edges_, 0.0);
  xq_.resize(d_);
  s_i_.resize(d_);
  scratch_.resize(d_);
}

LyapunovValue TeamLyapunov::value(std::span<const double> y) {
  const int n = n_, d = d_, E = num_edges_;
  // q_i and qd_i of every robot.
  for (int i = 0; i < n; ++i) {
    const double* x = y.data() + x_off_[i];
    if (point_mass_[i]) {  // q = x[0, d), qd = x[d, 2d)
      for (int c = 0; c < d; ++c) {
        q_[c * n + i] = x[c];
        qd_[c * n + i] = x[d + c];
      }
      continue;
    }
    const RobotModel& model = *s_.robots[i].model;
    const Eigen::Map<const Eigen::VectorXd> xi(x, model.num_states());
    model.q_into(xi, xq_);
    for (int c = 0; c < d; ++c) q_[c * n + i] = xq_[c];
    model.qd_into(xi, xq_);
    for (int c = 0; c < d; ++c) qd_[c * n + i] = xq_[c];
  }
  // (2) for every edge, from its lower end: g = (q_j - q_i) / |q_j - q_i|, 0 at
  // coincidence; |q_j - q_i| is the square root of the squares summed in order (Eigen's
  // norm() of a d <= 3 vector).
  for (int e = 0; e < E; ++e) {
    const int a = lo_[e], b = hi_[e];
    double sq = 0.0;
    for (int c = 0; c < d; ++c) {
      const double r = q_[c * n + b] - q_[c * n + a];
      sq = c == 0 ? r * r : sq + r * r;
    }
    const double dist = std::sqrt(sq);
    dist_[e] = dist;
    for (int c = 0; c < d; ++c) {
      const double r = q_[c * n + b] - q_[c * n + a];
      g_[c * E + e] = dist == 0.0 ? 0.0 : r / dist;
    }
  }
  // (5): qd_r_i = sum_j a_ij g_ij from 0 in neighbour order, s_i = qd_i - qd_r_i.
  for (int i = 0; i < n; ++i) {
    for (int c = 0; c < d; ++c) {
      double qd_r = 0.0;
      for (int k = nb_begin_[i]; k < nb_begin_[i + 1]; ++k)
        qd_r += nb_a_[k] * (nb_sign_[k] * g_[c * E + nb_edge_[k]]);
      sv_[c * n + i] = qd_[c * n + i] - qd_r;
    }
  }
  // (7), in lyapunov_function's order.
  LyapunovValue v;
  const std::vector<Edge>& edges = s_.graph->edges();
  for (int e = 0; e < E; ++e) v.distance += edges[e].weight * dist_[e];
  for (int i = 0; i < n; ++i) {
    const RobotSetup& r = s_.robots[i];
    const double* th = y.data() + th_off_[i];
    const int p = r.model->num_params();
    const Eigen::VectorXd& theta = r.model->theta();
    if (point_mass_[i] && p <= 2) {
      // s^T (m s): (m I) s is m s_c in every component (up to the sign of a zero
      // product, which the sums of squares below cannot show).
      double dot = 0.0;
      for (int c = 0; c < d; ++c) {
        const double sc = sv_[c * n + i];
        dot = c == 0 ? sc * (mass_[i] * sc) : dot + sc * (mass_[i] * sc);
      }
      v.kinetic += 0.5 * dot;
      double tt2 = 0.0;
      for (int k = 0; k < p; ++k) {
        const double t = th[k] - theta[k];
        tt2 = k == 0 ? t * t : tt2 + t * t;
      }
      v.estimation += 0.5 / r.gains.gamma * tt2;
      continue;
    }
    const Eigen::Map<const Eigen::VectorXd> xi(y.data() + x_off_[i], r.model->num_states());
    for (int c = 0; c < d; ++c) s_i_[c] = sv_[c * n + i];
    r.model->M_into(xi, M_);
    scratch_.noalias() = M_ * s_i_;  // as lyapunov_function evaluates it
    v.kinetic += 0.5 * s_i_.dot(scratch_);
    theta_tilde_ = Eigen::Map<const Eigen::VectorXd>(th, p) - theta;
    v.estimation += 0.5 / r.gains.gamma * theta_tilde_.squaredNorm();
  }
  v.total = v.distance + v.kinetic + v.estimation;
  return v;
}

}  // namespace rendezvous
