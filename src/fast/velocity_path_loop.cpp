#include "velocity_path_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "lane_kernel.hpp"
#include "law_terms.hpp"
#include "rendezvous/error.hpp"
#include "rendezvous/sim/body_grid.hpp"
#include "step_clip.hpp"

namespace rendezvous::fast {

VelocityPathLoop::VelocityPathLoop(FastProblem problem, int isa)
    : P_(std::move(problem)), V_(P_.velocity) {
  P_.validate();
  require(P_.model == ModelKind::kUnicycle && V_.enabled,
          "fast: the velocity path needs a unicycle team with velocity.enabled");
  n_ = P_.robots_per_team;
  T_ = P_.num_teams;
  nreal_ = n_ * T_;
  R_ = (nreal_ + 3) / 4 * 4;
  E_ = static_cast<int>(P_.edges.size());
  require(static_cast<int>(V_.virtual_mass.size()) == nreal_ &&
              static_cast<int>(V_.virtual_inertia.size()) == nreal_,
          "fast: velocity.virtual_mass and virtual_inertia need one entry per robot");
  require(!V_.sensor || static_cast<int>(V_.seed.size()) == T_,
          "fast: velocity.seed needs one entry per team, got ", V_.seed.size());
  require(V_.time_constant >= 0.0 && std::isfinite(V_.time_constant),
          "fast: velocity.time_constant must be >= 0");
  require(V_.max_speed > 0.0 && V_.max_turn_rate > 0.0, "fast: velocity limits must be > 0");
  const auto R = static_cast<std::size_t>(R_);
  x_.assign(5 * R, 0.0);
  th_.assign(2 * R, 0.0);
  eta_.assign(2 * R, 0.0);
  u_.assign(2 * R, 0.0);
  thd_.assign(2 * R, 0.0);
  sn_.assign(R, 0.0);
  cs_.assign(R, 1.0);
  q_.assign(2 * R, 0.0);
  qd_.assign(2 * R, 0.0);
  r_.assign(2 * R, 0.0);
  a_.assign(2 * R, 0.0);
  keep_.assign(R, 1.0);
  for (auto* v : {&l_, &kc_, &gam_, &mv_, &Iv_}) v->assign(R, 1.0);  // padding: at rest
  std::fill(l_.begin(), l_.end(), 0.1);
  for (int r = 0; r < nreal_; ++r) {
    l_[r] = P_.head_offset[r];
    kc_[r] = P_.k_c[r];
    gam_[r] = P_.gamma[r];
    mv_[r] = V_.virtual_mass[r];
    Iv_[r] = V_.virtual_inertia[r];
    require(mv_[r] > 0.0 && Iv_[r] > 0.0, "fast: virtual mass and inertia must be > 0");
    for (int c = 0; c < 5; ++c) col(x_, c)[r] = P_.initial_state[c][r];
    for (int c = 0; c < 2; ++c) col(th_, c)[r] = P_.initial_theta_hat[c][r];
    // VirtualUnicycle: eta starts at the robot's (v, omega).
    col(eta_, 0)[r] = P_.initial_state[3][r];
    col(eta_, 1)[r] = P_.initial_state[4][r];
  }
  x_prev_.resize(x_.size());
  th_prev_.resize(th_.size());
  for (auto* v : {&peak2_, &peak_v_, &peak_w_, &thmax2_, &peak_u0_, &peak_u1_}) v->assign(R, 0.0);
  arr_ = VelocityArrays{};
  for (int c = 0; c < 5; ++c) arr_.x[c] = col(x_, c);
  for (int c = 0; c < 2; ++c) {
    arr_.th[c] = col(th_, c);
    arr_.eta[c] = col(eta_, c);
    arr_.u[c] = col(u_, c);
    arr_.thd[c] = col(thd_, c);
    arr_.q[c] = col(q_, c);
    arr_.qd[c] = col(qd_, c);
    arr_.r[c] = col(r_, c);
    arr_.a[c] = col(a_, c);
  }
  arr_.l = l_.data();
  arr_.kc = kc_.data();
  arr_.gam = gam_.data();
  arr_.mv = mv_.data();
  arr_.Iv = Iv_.data();
  arr_.sn = sn_.data();
  arr_.cs = cs_.data();
  arr_.keep = keep_.data();
  arr_.max_speed = V_.max_speed;
  arr_.max_turn_rate = V_.max_turn_rate;
  arr_.time_constant = V_.time_constant;
  arr_.isa = lane_isa_resolve(isa);

  // Neighbour lists by increasing index (SensingGraph::neighbours), edge ids as in
  // P_.edges (the reference's edge ids).
  std::vector<std::vector<std::pair<int, int>>> nb(n_);
  for (int e = 0; e < E_; ++e) {
    nb[P_.edges[e].i].push_back({P_.edges[e].j, e});
    nb[P_.edges[e].j].push_back({P_.edges[e].i, e});
  }
  graph_.offset.assign(1, 0);
  for (int i = 0; i < n_; ++i) {
    std::stable_sort(nb[i].begin(), nb[i].end(),
                     [](const auto& x, const auto& y) { return x.first < y.first; });
    for (const auto& [j, e] : nb[i]) {
      graph_.j.push_back(j);
      graph_.edge.push_back(e);
      graph_.a_ij.push_back(P_.edges[e].a_ij);
      sign_.push_back(i < j ? 1.0 : -1.0);
    }
    graph_.offset.push_back(static_cast<int>(graph_.j.size()));
  }
  mode_.assign(static_cast<std::size_t>(T_) * E_, 0);
  new_mode_.assign(mode_.size(), 0);
  ag_.assign(4 * static_cast<std::size_t>(E_), 0.0);
  agd_.assign(4 * static_cast<std::size_t>(E_), 0.0);
  if (V_.sensor) {
    sensor_ = SampledBearings(graph_, n_, V_.sensing, V_.seed);
    sense_period_ = V_.sensing.period;
  }
  teams_.resize(T_);
  touched_.assign(T_, 0);
  for (auto* a : {&x_, &th_, &eta_, &u_, &thd_}) frozen_[a] = *a;
  for (Team& tm : teams_) tm.events.reserve(P_.events.size());
  running_ = T_;
  h_ = P_.step;
  out_period_ = 1.0 / P_.output_rate_hz;

  // Run::execute before its loop: the modes at t = 0, the events at t = 0, the first
  // sensor sample, the first interval's command, then the tracking at t = 0.
  kinematics();
  for (int k = 0; k < T_; ++k) teams_[k].flag = modes(k, &mode_[static_cast<std::size_t>(k) * E_]);
  apply_events();
  if (V_.sensor) sample_sensor();
  sums();
  command(h_);
  if (V_.time_constant == 0.0) {
    velocity_apply_exact(arr_, 0, R_);
    kinematics();
  }
  fresh_ = true;
  for (int k = 0; k < T_; ++k) {
    track(k, 0.0);
    if (teams_[k].flag) teams_[k].flag_since = 0.0;
  }
}

void VelocityPathLoop::kinematics() { velocity_kinematics(arr_, 0, R_); }

bool VelocityPathLoop::modes(int k, char* out) const {
  const double* q0 = col(q_, 0) + static_cast<std::size_t>(k) * n_;
  const double* q1 = col(q_, 1) + static_cast<std::size_t>(k) * n_;
  bool any = false;
  for (int e = 0; e < E_; ++e) {
    const int i = P_.edges[e].i, j = P_.edges[e].j;
    const double d0 = q0[j] - q0[i], d1 = q1[j] - q1[i];
    out[e] = !(std::sqrt(d0 * d0 + d1 * d1) <= P_.delta);  // (22): active iff > delta
    any = any || out[e];
  }
  return !any;  // (23)
}

void VelocityPathLoop::sums() {
  // The sampled sensor's held measurements change only at its samples, and the sums
  // read nothing else: those of the last sample still hold.
  if (V_.sensor && sums_of_sample_) return;
  sums_of_sample_ = V_.sensor;
  const bool zero_force = P_.isolated == IsolatedPolicy::kZeroForce;
  for (int k = 0; k < T_; ++k) {
    if (teams_[k].done) continue;
    const std::size_t base = static_cast<std::size_t>(k) * n_;
    const char* mode = &mode_[static_cast<std::size_t>(k) * E_];
    if (!V_.sensor && std::none_of(mode, mode + E_, [](char m) { return m != 0; })) {
      // Every edge inactive: each term below is a_ij g times on = 0, +-0 for finite
      // kinematics, so every sum is the +0 it starts at and no bearing is active.
      for (int i = 0; i < n_; ++i) {
        col(r_, 0)[base + i] = col(r_, 1)[base + i] = 0.0;
        col(a_, 0)[base + i] = col(a_, 1)[base + i] = 0.0;
        keep_[base + i] = zero_force ? 0.0 : 1.0;
      }
      continue;
    }
    if (!V_.sensor) {
      // The exact bearings of (22) and their rates at the update (ClosedLoop::sense),
      // each edge once from its lower end, by the shared arithmetic.
      for (int e = 0; e < E_; ++e) {
        const int lo = std::min(P_.edges[e].i, P_.edges[e].j),
                  hi = std::max(P_.edges[e].i, P_.edges[e].j);
        const double dx[2] = {col(q_, 0)[base + hi] - col(q_, 0)[base + lo],
                              col(q_, 1)[base + hi] - col(q_, 1)[base + lo]};
        const double rel[2] = {col(qd_, 0)[base + hi] - col(qd_, 0)[base + lo],
                               col(qd_, 1)[base + hi] - col(qd_, 1)[base + lo]};
        const double d2 = dx[0] * dx[0] + dx[1] * dx[1];
        const double on = mode_[static_cast<std::size_t>(k) * E_ + e] && d2 > 0.0 ? 1.0 : 0.0;
        law::edge_terms<double, 2>(dx, rel, d2, std::sqrt(d2), on, P_.edges[e].a_ij, &ag_[2 * e],
                                   &agd_[2 * e]);
      }
    }
    for (int i = 0; i < n_; ++i) {
      double r0 = 0.0, r1 = 0.0, a0 = 0.0, a1 = 0.0;
      int active = 0;
      for (int c = graph_.offset[i]; c < graph_.offset[i + 1]; ++c) {
        double g0, g1, ga0, ga1;
        if (V_.sensor) {  // (5) from the held measurements
          const double w = graph_.a_ij[c];
          g0 = sensor_.g(k, c, 0), g1 = sensor_.g(k, c, 1);
          active += g0 * g0 + g1 * g1 > 0.0;
          g0 *= w, g1 *= w;
          ga0 = w * sensor_.gd(k, c, 0), ga1 = w * sensor_.gd(k, c, 1);
        } else {  // g_ji = -g_ij
          const int e = graph_.edge[c];
          const double sg = sign_[c];
          g0 = sg * ag_[2 * e], g1 = sg * ag_[2 * e + 1];
          ga0 = sg * agd_[2 * e], ga1 = sg * agd_[2 * e + 1];
          active += g0 != 0.0 || g1 != 0.0;
        }
        r0 += g0, r1 += g1, a0 += ga0, a1 += ga1;
      }
      col(r_, 0)[base + i] = r0;
      col(r_, 1)[base + i] = r1;
      col(a_, 0)[base + i] = a0;
      col(a_, 1)[base + i] = a1;
      keep_[base + i] = zero_force && active == 0 ? 0.0 : 1.0;
    }
  }
}

void VelocityPathLoop::command(double dt) {
  velocity_command(arr_, 0, R_, dt);
  restore_stopped();
}

void VelocityPathLoop::restore_stopped() {
  if (running_ == T_) return;
  // A stopped team keeps its final state: the kernels run whole vectors, which may
  // hold robots of stopped and running teams, so its values are put back.
  for (int k = 0; k < T_; ++k) {
    if (!teams_[k].done) continue;
    for (auto* pair : {&x_, &th_, &eta_, &u_, &thd_}) {
      const std::vector<double>& f = frozen_.at(pair);
      const std::size_t comps = pair->size() / R_;
      for (std::size_t c = 0; c < comps; ++c)
        std::copy_n(f.begin() + c * R_ + k * n_, n_, pair->begin() + c * R_ + k * n_);
    }
  }
}

void VelocityPathLoop::finish(int k, double end_time) {
  Team& tm = teams_[k];
  tm.end_time = end_time;
  // Its kinematics at the final state (the kernels work on whole vectors).
  const int b = k * n_ / 4 * 4, e = std::min(R_, ((k + 1) * n_ + 3) / 4 * 4);
  velocity_kinematics(arr_, b, e);
  tm.final = summary(k);
  tm.done = true;
  --running_;
  for (auto* pair : {&x_, &th_, &eta_, &u_, &thd_}) {
    std::vector<double>& f = frozen_.at(pair);
    const std::size_t comps = pair->size() / R_;
    for (std::size_t c = 0; c < comps; ++c)
      std::copy_n(pair->begin() + c * R_ + k * n_, n_, f.begin() + c * R_ + k * n_);
  }
}

void VelocityPathLoop::sample_sensor() {
  sums_of_sample_ = false;
  for (int k = 0; k < T_; ++k) {
    if (teams_[k].done) continue;
    const std::size_t base = static_cast<std::size_t>(k) * n_;
    const double* q[2] = {col(q_, 0) + base, col(q_, 1) + base};
    const double* qd[2] = {col(qd_, 0) + base, col(qd_, 1) + base};
    const int components =
        sensor_.sample(k, q, qd, col(x_, 2) + base, &mode_[static_cast<std::size_t>(k) * E_]);
    Team& tm = teams_[k];  // Run::sense_sample's bookkeeping
    ++tm.sensor_samples;
    tm.max_components = std::max(tm.max_components, components);
    if (components > 1) {
      if (tm.first_disconnected < 0.0) tm.first_disconnected = t_;
      tm.disconnected_duration += sense_period_;
    }
  }
}

void VelocityPathLoop::track(int k, double t) {
  Team& tm = teams_[k];
  double tau2 = 0.0;
  for (int i = k * n_; i < (k + 1) * n_; ++i) {
    const double q0 = col(qd_, 0)[i], q1 = col(qd_, 1)[i];
    peak2_[i] = std::max(peak2_[i], q0 * q0 + q1 * q1);
    const double t0 = col(th_, 0)[i], t1 = col(th_, 1)[i];
    thmax2_[i] = std::max(thmax2_[i], t0 * t0 + t1 * t1);
    peak_v_[i] = std::max(peak_v_[i], std::abs(col(x_, 3)[i]));
    peak_w_[i] = std::max(peak_w_[i], std::abs(col(x_, 4)[i]));
    const double u0 = col(u_, 0)[i], u1 = col(u_, 1)[i];
    peak_u0_[i] = std::max(peak_u0_[i], std::abs(u0));
    peak_u1_[i] = std::max(peak_u1_[i], std::abs(u1));
    // (18): tau = J^T u of the held input (UnicycleModel::force_from_input).
    const double c = cs_[i], s = sn_[i], l = l_[i];
    const double tau0 = c * u0 - s * u1 / l, tau1 = s * u0 + c * u1 / l;
    tau2 += tau0 * tau0 + tau1 * tau1;
  }
  tm.effort += (t - tm.effort_t) * tau2;  // right-endpoint rule, as the reference
  tm.effort_t = t;
  if (tm.flag && tm.rendezvous_time < 0.0) tm.rendezvous_time = t;
  for (EventOutcome& ev : tm.events)
    if (tm.flag && t >= ev.time && !ev.regained_time) ev.regained_time = t;
}

void VelocityPathLoop::apply_events() {
  if (next_event_ >= P_.events.size() || P_.events[next_event_].time > t_) return;
  std::vector<char>& touched = touched_;
  std::fill(touched.begin(), touched.end(), 0);
  while (next_event_ < P_.events.size() && P_.events[next_event_].time <= t_) {
    const FastEvent& ev = P_.events[next_event_];
    for (int k = 0; k < T_; ++k) {
      if ((ev.team >= 0 && ev.team != k) || teams_[k].done) continue;
      Team& tm = teams_[k];
      const bool before = tm.flag;
      const int r = k * n_ + ev.robot;
      for (int c = 0; c < 3; ++c) col(x_, c)[r] = ev.pose[c];  // at rest (rest_state)
      col(x_, 3)[r] = col(x_, 4)[r] = 0.0;
      kinematics();
      tm.flag = modes(k, &mode_[static_cast<std::size_t>(k) * E_]);
      EventOutcome out;
      out.time = ev.time;
      out.robot = ev.robot;
      out.lost = before && !tm.flag;
      tm.events.push_back(out);
      tm.last_event_time = ev.time;
      tm.flag_since = tm.flag ? t_ : -1.0;
      touched[k] = 1;
    }
    ++next_event_;
  }
  if (t_ > 0.0)  // at t = 0 the constructor tracks
    for (int k = 0; k < T_; ++k)
      if (touched[k]) track(k, t_);
}

bool VelocityPathLoop::check(int k, double t_new) {
  const double bound = P_.divergence_bound;
  // Every component within the bound (so finite, NaN fails <=): the loop below would
  // find nothing. One pass without branches first.
  bool within = true;
  for (int c = 0; c < 5; ++c)
    for (int r = k * n_; r < (k + 1) * n_; ++r) within &= std::abs(col(x_, c)[r]) <= bound;
  for (int c = 0; c < 2; ++c)
    for (int r = k * n_; r < (k + 1) * n_; ++r) within &= std::abs(col(th_, c)[r]) <= bound;
  if (within) return true;
  for (int i = 0; i < n_; ++i) {
    const int r = k * n_ + i;
    bool finite = true;
    double xmax = 0.0, tmax = 0.0;
    for (int c = 0; c < 5; ++c) {
      finite = finite && std::isfinite(col(x_, c)[r]);
      xmax = std::max(xmax, std::abs(col(x_, c)[r]));
    }
    for (int c = 0; c < 2; ++c) {
      finite = finite && std::isfinite(col(th_, c)[r]);
      tmax = std::max(tmax, std::abs(col(th_, c)[r]));
    }
    const char* why = !finite        ? "state became non-finite"
                      : xmax > bound ? "state exceeded the divergence bound"
                      : tmax > bound ? "theta_hat exceeded the divergence bound"
                                     : nullptr;
    if (!why) continue;
    Team& tm = teams_[k];
    std::ostringstream os;
    os << "robot " << (P_.names.empty() ? std::to_string(i) : P_.names[i])
       << " diverged at t = " << t_new << " s: " << why;
    tm.status = RunStatus::kDiverged;
    tm.message = os.str();
    tm.failed_robot = i;
    tm.failed_time = t_new;
    // The reference ends with the state before the step (and its modes).
    for (int j = k * n_; j < (k + 1) * n_; ++j) {
      for (int c = 0; c < 5; ++c) col(x_, c)[j] = col(x_prev_, c)[j];
      for (int c = 0; c < 2; ++c) col(th_, c)[j] = col(th_prev_, c)[j];
    }
    finish(k, t_);
    return false;
  }
  return true;
}

void VelocityPathLoop::step_once() {
  stop_held();
  if (running_ == 0) return;
  const double T = P_.duration;
  double boundary = std::min(T, static_cast<double>(next_out_) * out_period_);
  if (next_event_ < P_.events.size()) boundary = std::min(boundary, P_.events[next_event_].time);
  if (V_.sensor) boundary = std::min(boundary, static_cast<double>(next_sense_) * sense_period_);
  const auto [step, to_boundary] = clip_step(t_, h_, boundary);
  stepped_ = step > 0.0;
  if (step > 0.0) {
    if (!fresh_) {  // ClosedLoop::velocity_update over the coming step
      sums();
      command(step);
      if (V_.time_constant == 0.0) {
        velocity_apply_exact(arr_, 0, R_);
        restore_stopped();
      }
    }
    fresh_ = false;
    std::copy(x_.begin(), x_.end(), x_prev_.begin());
    std::copy(th_.begin(), th_.end(), th_prev_.begin());
    velocity_plant_step(arr_, 0, R_, step);
    restore_stopped();
    // Times count k h from the last boundary, as the reference's.
    const double t_new =
        to_boundary ? boundary : segment_start_ + static_cast<double>(segment_steps_ + 1) * h_;
    // velocity_plant_step() left the kinematics of the new state (finish() redoes a
    // diverged team's, at the state it keeps).
    for (int k = 0; k < T_; ++k)
      if (!teams_[k].done) check(k, t_ + step);
    for (int k = 0; k < T_; ++k) {
      Team& tm = teams_[k];
      if (tm.done) continue;
      char* m = &mode_[static_cast<std::size_t>(k) * E_];
      char* nm = &new_mode_[static_cast<std::size_t>(k) * E_];
      tm.flag = modes(k, nm);
      for (int e = 0; e < E_; ++e) {
        if (nm[e] == m[e]) continue;
        ++tm.switches;
        if (m[e] && !nm[e] && tm.first_off < 0.0) tm.first_off = t_new;
        m[e] = nm[e];
      }
      ++tm.steps;
    }
    t_ = t_new;
    if (to_boundary) {
      segment_start_ = t_;
      segment_steps_ = 0;
    } else {
      ++segment_steps_;
    }
    ++total_steps_;
    for (int k = 0; k < T_; ++k)
      if (!teams_[k].done) track(k, t_);
  } else {
    t_ = boundary;
    segment_start_ = t_;
    segment_steps_ = 0;
  }
  if (to_boundary) {
    apply_events();
    if (V_.sensor && t_ >= static_cast<double>(next_sense_) * sense_period_ - 1e-12) {
      sample_sensor();
      while (static_cast<double>(next_sense_) * sense_period_ <= t_ + 1e-12) ++next_sense_;
    }
    if (t_ >= static_cast<double>(next_out_) * out_period_ - 1e-12)
      while (static_cast<double>(next_out_) * out_period_ <= t_ + 1e-12) ++next_out_;
  }
  for (int k = 0; k < T_; ++k) {
    Team& tm = teams_[k];
    if (tm.done) continue;
    if (tm.flag && tm.flag_since < 0.0) tm.flag_since = t_;
    if (!tm.flag) tm.flag_since = -1.0;
    if (t_ >= T) finish(k, t_);
  }
  ++iterations_;
}

void VelocityPathLoop::stop_held() {
  // The reference's end-of-iteration stop test, taken before the next step as
  // FastEngine does: a team that stops did not take that step (run_reporting_bodies).
  const double hold = P_.rendezvous_hold_s;
  if (hold < 0.0 || iterations_ == 0 || next_event_ < P_.events.size()) return;
  for (int k = 0; k < T_; ++k) {
    Team& tm = teams_[k];
    if (!tm.done && tm.flag && t_ - tm.flag_since >= hold && t_ >= tm.last_event_time) finish(k, t_);
  }
}

bool VelocityPathLoop::advance(double t_stop) {
  while (running_ > 0 && t_ < t_stop) step_once();
  return running_ > 0;
}

long VelocityPathLoop::active_edges(int team) const {
  long a = 0;
  for (int e = 0; e < E_; ++e) a += mode_[static_cast<std::size_t>(team) * E_ + e] != 0;
  return a;
}

void VelocityPathLoop::team_state(int team, double* y) const {
  for (int i = 0; i < n_; ++i) {
    const int r = team * n_ + i;
    for (int c = 0; c < 5; ++c) *y++ = col(x_, c)[r];
    for (int c = 0; c < 2; ++c) *y++ = col(th_, c)[r];
  }
}

void VelocityPathLoop::team_components(int team, int first, int count, double* out) const {
  for (int i = 0; i < n_; ++i)
    for (int c = first; c < first + count; ++c) *out++ = col(x_, c)[team * n_ + i];
}

bool VelocityPathLoop::team_centres_unchanged(int team, int first, int dim) const {
  if (!stepped_) return false;
  for (int c = first; c < first + dim; ++c) {
    const double* now = col(x_, c) + static_cast<std::size_t>(team) * n_;
    const double* before = col(x_prev_, c) + static_cast<std::size_t>(team) * n_;
    for (int i = 0; i < n_; ++i)
      if (now[i] != before[i]) return false;
  }
  return true;
}

bool VelocityPathLoop::team_bodies_apart(int team, int first, int dim, const double* radii,
                                         double skip) const {
  const std::size_t base = static_cast<std::size_t>(team) * n_;
  for (int a = 0; a < n_; ++a)
    for (int b = a + 1; b < n_; ++b) {
      double d2 = 0.0;
      for (int c = first; c < first + dim; ++c) {
        const double e = col(x_, c)[base + b] - col(x_, c)[base + a];
        d2 += e * e;
      }
      if (!gap_at_least(d2, skip, radii[a], radii[b])) return false;  // NaN: false too
    }
  return true;
}

std::vector<double> VelocityPathLoop::state(int robot) const {
  std::vector<double> s(7);
  for (int c = 0; c < 5; ++c) s[c] = col(x_, c)[robot];
  for (int c = 0; c < 2; ++c) s[5 + c] = col(th_, c)[robot];
  return s;
}

void VelocityPathLoop::team_inputs(int team, double* eta, double* u, double* g, double* gd) const {
  for (int i = 0; i < n_; ++i) {
    const int r = team * n_ + i;
    for (int c = 0; c < 2; ++c) {
      eta[2 * i + c] = col(eta_, c)[r];
      u[2 * i + c] = col(u_, c)[r];
    }
  }
  if (!V_.sensor) return;
  for (int c = 0; c < graph_.offset[n_]; ++c)
    for (int comp = 0; comp < 2; ++comp) {
      g[2 * c + comp] = sensor_.g(team, c, comp);
      gd[2 * c + comp] = sensor_.gd(team, c, comp);
    }
}

RunSummary VelocityPathLoop::summary(int k) const {
  const Team& tm = teams_[k];
  RunSummary sum;
  sum.status = tm.status;
  sum.message = tm.message;
  if (tm.failed_robot >= 0) {
    sum.failed_robot = tm.failed_robot;
    sum.failed_time = tm.failed_time;
  }
  sum.end_time = tm.end_time >= 0.0 ? tm.end_time : t_;
  sum.rendezvous_reached = tm.rendezvous_time >= 0.0;
  if (sum.rendezvous_reached) sum.rendezvous_time = tm.rendezvous_time;
  sum.events = tm.events;
  sum.edge_switches = tm.switches;
  if (tm.first_off >= 0.0) sum.first_switch_off_time = tm.first_off;
  sum.steps = tm.steps;
  sum.sensor_samples = tm.sensor_samples;
  sum.max_sensing_components = tm.max_components;
  sum.sensing_disconnected = tm.first_disconnected >= 0.0;
  if (sum.sensing_disconnected) sum.first_disconnected_time = tm.first_disconnected;
  sum.disconnected_duration = tm.disconnected_duration;
  sum.control_effort = tm.effort;
  // Final quantities at the current state (the reference's edge_distances).
  const std::size_t base = static_cast<std::size_t>(k) * n_;
  const double* q0 = col(q_, 0) + base;
  const double* q1 = col(q_, 1) + base;
  sum.final_total_distance = 0.0;
  for (const auto& e : P_.edges) {
    const double d0 = q0[e.j] - q0[e.i], d1 = q1[e.j] - q1[e.i];
    sum.final_total_distance += std::sqrt(d0 * d0 + d1 * d1);
  }
  sum.rendezvous_at_end = active_edges(k) == 0;
  sum.final_spread = 0.0;
  for (int i = 0; i < n_; ++i)
    for (int j = i + 1; j < n_; ++j) {
      const double d0 = q0[i] - q0[j], d1 = q1[i] - q1[j];
      sum.final_spread = std::max(sum.final_spread, std::sqrt(d0 * d0 + d1 * d1));
    }
  for (int i = 0; i < n_; ++i) {
    const std::size_t r = base + i;
    sum.peak_speed.push_back(std::sqrt(peak2_[r]));
    sum.max_theta_hat_norm.push_back(std::sqrt(thmax2_[r]));
    sum.peak_linear_speed.push_back(peak_v_[r]);
    sum.peak_angular_speed.push_back(peak_w_[r]);
    sum.peak_input.push_back(Eigen::Vector2d(peak_u0_[r], peak_u1_[r]));
  }
  return sum;
}

std::vector<RunSummary> VelocityPathLoop::summaries() const {
  std::vector<RunSummary> out;
  for (int k = 0; k < T_; ++k) out.push_back(teams_[k].done ? teams_[k].final : summary(k));
  return out;
}

}  // namespace rendezvous::fast
