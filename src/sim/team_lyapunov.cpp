#include "rendezvous/sim/team_lyapunov.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <type_traits>

#include "rendezvous/error.hpp"
#include "rendezvous/model/robot_model.hpp"
#include "parallel_for.hpp"

namespace rendezvous {

namespace {

/// What value() reads, robot by robot (neighbour lists in neighbour order).
struct Layout {
  std::vector<int> x_off, th_off;  ///< robot i's x and theta_hat in y
  std::vector<char> point_mass;    ///< q = x[0, d), qd = x[d, 2d), M = m I
  std::vector<double> mass;        ///< a point mass's m
  std::vector<int> num_params;
  std::vector<double> theta;           ///< 2 per robot: a point mass's true theta
  std::vector<double> half_inv_gamma;  ///< 0.5 / gamma_i, as lyapunov_function computes it
  std::vector<int> nb_begin, nb_edge;
  std::vector<double> nb_a;     ///< a_ij of robot i's own entry
  std::vector<double> nb_sign;  ///< 1 at the edge's lower end, -1 at its upper end
  std::vector<int> lo, hi;      ///< E: each edge's lower and upper end
};

/// (2) for every edge from its lower end a to its upper end b: g = (q_b - q_a) /
/// |q_b - q_a| into g[c * E + e] (0 at coincidence) and |q_b - q_a| into dist[e], as the
/// reference's sensing computes them (the norm: the squares summed in order, Eigen's
/// squaredNorm() of a d <= 3 vector). Robot i's q is kin[i * stride + c], c < D.
template <int D>
void edge_bearings(const double* kin, int stride, const Layout& l, double* rel, double* g, double* dist,
                   int e0, int e1) {
  const int E = static_cast<int>(l.lo.size());
  const int* lo = l.lo.data();
  const int* hi = l.hi.data();
  // q_b - q_a of the edges [e0, e1), component c at rel[c * E + e] (the gathers, then a
  // loop over contiguous arrays that vectorises: the square roots and divisions).
  for (int e = e0; e < e1; ++e) {
    const double* qa = kin + static_cast<std::size_t>(lo[e]) * stride;
    const double* qb = kin + static_cast<std::size_t>(hi[e]) * stride;
    for (int c = 0; c < D; ++c) rel[static_cast<std::size_t>(c) * E + e] = qb[c] - qa[c];
  }
  const double* __restrict r0 = rel;
  const double* __restrict r1 = rel + E;
  const double* __restrict r2 = rel + (D - 1) * static_cast<std::size_t>(E);
  double* __restrict gg = g;
  double* __restrict dd = dist;
  for (int e = e0; e < e1; ++e) {
    const double sq =
        D == 3 ? (r0[e] * r0[e] + r1[e] * r1[e]) + r2[e] * r2[e] : r0[e] * r0[e] + r1[e] * r1[e];
    const double norm = std::sqrt(sq);
    dd[e] = norm;
    // At coincidence every r_c is +-0 and g = r / DBL_MIN is +-0 (the reference's +0; a -0
    // cannot change (5)'s sums, which start at +0); else norm > DBL_MIN (norm >= 2e-162 once
    // sq is not 0), so max() leaves it as it is. No branch: the loop vectorises.
    const double den = std::max(norm, std::numeric_limits<double>::min());
    gg[e] = r0[e] / den;
    gg[static_cast<std::size_t>(E) + e] = r1[e] / den;
    if constexpr (D == 3) gg[2 * static_cast<std::size_t>(E) + e] = r2[e] / den;
  }
}

/// The robots' terms of (7), robot by robot for the robots [i0, i1): qd_r and s of (5)
/// from the edges' bearings (robot i's g_ij is the edge's g, negated at its upper end,
/// exactly as the reference stores it), and the kinetic and estimation terms, handed to
/// add(i, kinetic_i, estimation_i) in robot order; robot i's qd is kin[i * stride + D +
/// c]. Other models' terms through other(i, s, theta_hat_i).
template <int D, class Add, class Other>
void robot_terms(const double* kin, int stride, std::span<const double> y, const Layout& l,
                 const double* g, int i0, int i1, Add&& add, Other&& other) {
  const std::size_t num_edges = l.lo.size();
  for (int i = i0; i < i1; ++i) {
    const double* ki = kin + static_cast<std::size_t>(i) * stride;
    double qd_r[D] = {};  // (5): qd_r = sum_j a_ij g_ij, from 0 in neighbour order
    for (int k = l.nb_begin[i]; k < l.nb_begin[i + 1]; ++k) {
      const std::size_t e = static_cast<std::size_t>(l.nb_edge[k]);
      for (int c = 0; c < D; ++c) qd_r[c] += l.nb_a[k] * (l.nb_sign[k] * g[c * num_edges + e]);
    }
    double s[D];
    for (int c = 0; c < D; ++c) s[c] = ki[D + c] - qd_r[c];  // (5): s = qd - qd_r
    const double* th = y.data() + l.th_off[i];
    if (!l.point_mass[i]) {
      other(i, s, th);
      continue;
    }
    // 1/2 s^T (m I) s: (m I) s is m s_c in every component (up to the sign of a zero
    // product, which the sum of squares cannot show), then Eigen's dot (d <= 3: in order).
    const double m = l.mass[i];
    double dot = 0.0;
    for (int c = 0; c < D; ++c) dot = c == 0 ? s[c] * (m * s[c]) : dot + s[c] * (m * s[c]);
    double tt2 = 0.0;  // |theta_hat - theta|^2, in order (p <= 2)
    for (int k = 0; k < l.num_params[i]; ++k) {
      const double t = th[k] - l.theta[2 * i + k];
      tt2 = k == 0 ? t * t : tt2 + t * t;
    }
    add(i, 0.5 * dot, l.half_inv_gamma[i] * tt2);
  }
}

}  // namespace

struct TeamLyapunov::Impl {
  explicit Impl(const SimulationSetup& setup) : s(setup) {}
  const SimulationSetup& s;
  int n = 0, d = 0;
  Layout l;
  int uniform_stride = 0;    ///< every robot a point mass at y[i * stride]: read y in place
  std::vector<double> kin;   ///< else 2d per robot: q_i, qd_i
  std::vector<double> rel;   ///< d * E: q_b - q_a of each edge, component c at [c * E + e]
  std::vector<double> g;     ///< d * E: each edge's bearing (2) from its lower end, the same layout
  std::vector<double> dist;  ///< E: |q_j - q_i|
  Eigen::VectorXd xq, s_i, scratch, theta_tilde;  ///< the other models' per-robot terms
  Eigen::MatrixXd M;
  int threads = 1;  ///< > 1 only for a point-mass team (uniform_stride) of kThreadedRobots or more
  std::vector<double> kinetic, estimation;  ///< n each, with threads > 1: robot i's two terms
};

TeamLyapunov::TeamLyapunov(const SimulationSetup& setup, int threads) {
  require(setup.graph && !setup.robots.empty(), "TeamLyapunov: needs a graph and robots");
  const SensingGraph& graph = *setup.graph;
  impl_ = std::make_unique<Impl>(setup);
  Impl& m = *impl_;
  Layout& l = m.l;
  m.n = static_cast<int>(setup.robots.size());
  m.d = setup.robots.front().model->num_dofs();
  require(graph.num_nodes() == m.n, "TeamLyapunov: the graph has ", graph.num_nodes(), " nodes for ",
          m.n, " robots");
  require(m.d == 2 || m.d == 3, "TeamLyapunov: needs planar or spatial robots, got d = ", m.d);
  int offset = 0;
  bool uniform = true;
  const int stride0 =
      setup.robots.front().model->num_states() + setup.robots.front().model->num_params();
  for (const RobotSetup& r : setup.robots) {
    require(r.model->num_dofs() == m.d, "TeamLyapunov: every robot needs ", m.d, " degrees of freedom");
    l.x_off.push_back(offset);
    offset += r.model->num_states();
    l.th_off.push_back(offset);
    offset += r.model->num_params();
    // A point mass (its declared kernel, model/kernel_spec.hpp): M = m I, read in place.
    const std::optional<KernelSpec> spec = r.model->kernel_spec();
    const bool pm =
        spec && (spec->kind == KernelKind::kPointMass2 || spec->kind == KernelKind::kPointMass3);
    const int p = r.model->num_params();
    l.point_mass.push_back(pm && p <= 2);
    l.mass.push_back(pm ? spec->mass : 0.0);
    l.num_params.push_back(p);
    for (int k = 0; k < 2; ++k) l.theta.push_back(pm && k < p ? r.model->theta()[k] : 0.0);
    l.half_inv_gamma.push_back(0.5 / r.gains.gamma);
    uniform = uniform && l.point_mass.back() && r.model->num_states() + p == stride0;
  }
  m.uniform_stride = uniform ? stride0 : 0;
  l.nb_begin.push_back(0);
  for (int i = 0; i < m.n; ++i) {
    for (const Neighbour& nb : graph.neighbours(i)) {
      l.nb_edge.push_back(nb.edge);
      l.nb_a.push_back(nb.a_ij);
      l.nb_sign.push_back(nb.j > i ? 1.0 : -1.0);  // g_ji = -g_ij
    }
    l.nb_begin.push_back(static_cast<int>(l.nb_edge.size()));
  }
  for (const Edge& e : graph.edges()) {
    l.lo.push_back(std::min(e.i, e.j));
    l.hi.push_back(std::max(e.i, e.j));
  }
  if (!uniform) m.kin.assign(static_cast<std::size_t>(m.n) * 2 * m.d, 0.0);
  m.rel.assign(static_cast<std::size_t>(graph.num_edges()) * m.d, 0.0);
  m.g.assign(m.rel.size(), 0.0);
  m.dist.assign(graph.num_edges(), 0.0);
  m.xq.resize(m.d);
  m.s_i.resize(m.d);
  m.scratch.resize(m.d);
  if (threads > 1 && uniform && m.n >= kThreadedRobots) {
    m.threads = threads;
    m.kinetic.assign(m.n, 0.0);
    m.estimation.assign(m.n, 0.0);
  }
}

TeamLyapunov::~TeamLyapunov() = default;
TeamLyapunov::TeamLyapunov(TeamLyapunov&&) noexcept = default;
TeamLyapunov& TeamLyapunov::operator=(TeamLyapunov&&) noexcept = default;

LyapunovValue TeamLyapunov::value(std::span<const double> y) {
  Impl& m = *impl_;
  const Layout& l_ = m.l;
  const SimulationSetup& s_ = m.s;
  const int n = m.n, d = m.d;
  // Every robot's q and qd: a point-mass team's straight from y (stride: its layout),
  // else copied into kin_ (q_into, qd_into for the other models).
  const double* kin = y.data();
  int stride = m.uniform_stride;
  if (stride == 0) {
    stride = 2 * d;
    for (int i = 0; i < n; ++i) {
      const double* x = y.data() + l_.x_off[i];
      double* k = m.kin.data() + static_cast<std::size_t>(i) * stride;
      if (l_.point_mass[i]) {  // q = x[0, d), qd = x[d, 2d)
        std::copy(x, x + 2 * d, k);
        continue;
      }
      const RobotModel& model = *s_.robots[i].model;
      const Eigen::Map<const Eigen::VectorXd> xi(x, model.num_states());
      model.q_into(xi, m.xq);
      std::copy(m.xq.data(), m.xq.data() + d, k);
      model.qd_into(xi, m.xq);
      std::copy(m.xq.data(), m.xq.data() + d, k + d);
    }
    kin = m.kin.data();
  }
  LyapunovValue v;
  const int num_edges = static_cast<int>(l_.lo.size());
  if (m.threads > 1) {
    // A point-mass team over m.threads threads: each takes a contiguous part of the edges,
    // then (once every bearing is there) of the robots, whose two terms go to kept arrays;
    // they are summed below in robot order, as the one-thread loop adds them: the same bits.
    const int parts = m.threads;
    auto run = [&](auto&& part) {
      detail::parallel_for(static_cast<std::size_t>(parts), parts,
                           [&](std::size_t k) { part(static_cast<int>(k)); });
    };
    auto store = [&](int i, double kinetic, double estimation) {
      m.kinetic[i] = kinetic;
      m.estimation[i] = estimation;
    };
    auto none = [](int, const double*, const double*) {};  // every robot is a point mass
    auto slice = [parts](int count, int k) {
      return static_cast<int>(static_cast<long>(count) * k / parts);
    };
    auto in_parts = [&](auto dim) {
      constexpr int D = decltype(dim)::value;
      run([&](int k) {
        edge_bearings<D>(kin, stride, l_, m.rel.data(), m.g.data(), m.dist.data(), slice(num_edges, k),
                         slice(num_edges, k + 1));
      });
      run([&](int k) {
        robot_terms<D>(kin, stride, y, l_, m.g.data(), slice(n, k), slice(n, k + 1), store, none);
      });
    };
    if (d == 2) in_parts(std::integral_constant<int, 2>{});
    else in_parts(std::integral_constant<int, 3>{});
    for (int i = 0; i < n; ++i) {
      v.kinetic += m.kinetic[i];
      v.estimation += m.estimation[i];
    }
    return finish(v);
  }
  auto add = [&v](int, double kinetic, double estimation) {
    v.kinetic += kinetic;
    v.estimation += estimation;
  };
  // The other models: 1/2 s^T M s and the estimation term as lyapunov_function
  // evaluates them (M_i s_i into a kept vector, then Eigen's dot and squaredNorm).
  auto other = [&](int i, const double* s, const double* th) {
    const RobotSetup& r = s_.robots[i];
    const Eigen::Map<const Eigen::VectorXd> xi(y.data() + l_.x_off[i], r.model->num_states());
    for (int c = 0; c < d; ++c) m.s_i[c] = s[c];
    r.model->M_into(xi, m.M);
    m.scratch.noalias() = m.M * m.s_i;
    v.kinetic += 0.5 * m.s_i.dot(m.scratch);
    m.theta_tilde = Eigen::Map<const Eigen::VectorXd>(th, r.model->num_params()) - r.model->theta();
    v.estimation += 0.5 / r.gains.gamma * m.theta_tilde.squaredNorm();
  };
  if (d == 2) {
    edge_bearings<2>(kin, stride, l_, m.rel.data(), m.g.data(), m.dist.data(), 0, num_edges);
    robot_terms<2>(kin, stride, y, l_, m.g.data(), 0, n, add, other);
  } else {
    edge_bearings<3>(kin, stride, l_, m.rel.data(), m.g.data(), m.dist.data(), 0, num_edges);
    robot_terms<3>(kin, stride, y, l_, m.g.data(), 0, n, add, other);
  }
  return finish(v);
}

LyapunovValue TeamLyapunov::finish(LyapunovValue v) const {
  // (7)'s distance term over the edges in SensingGraph::edges() order.
  const std::vector<Edge>& edges = impl_->s.graph->edges();
  const std::vector<double>& dist = impl_->dist;
  double distance = 0.0;
  for (std::size_t e = 0; e < edges.size(); ++e) distance += edges[e].weight * dist[e];
  v.distance = distance;
  v.total = v.distance + v.kinetic + v.estimation;
  return v;
}

}  // namespace rendezvous
