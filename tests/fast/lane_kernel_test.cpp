// The lane kernel (src/fast/lane_kernel.hpp) against the general kernels of the
// same engine: bit for bit on shipped scenarios and on constructed teams that
// exercise its cases (one or two edge vectors, missing neighbour slots, the
// zero-force policy, point masses in 2-D and 3-D, batches, relocation events,
// divergence), and every build (baseline, x86-64-v3, AVX-512) against the others.

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/error.hpp"
#include "rendezvous/fast/fast_engine.hpp"
#include "rendezvous/fast/fast_simulator.hpp"
#include "rendezvous/fast/spatial.hpp"
#include "rendezvous/io/scenario.hpp"

namespace rendezvous::fast {
namespace {

FastProblem shipped(const std::string& name, double duration) {
  Scenario sc = load_scenario(std::string(RENDEZVOUS_SOURCE_DIR) + "/scenarios/" + name + ".yaml",
                              {"simulation.duration=" + std::to_string(duration)});
  return to_fast_problem(sc.setup);
}

struct Outcome {
  std::vector<std::vector<double>> state;
  std::vector<RunSummary> summary;
};

Outcome run(const FastProblem& p, int lanes, int isa = -1, int threads = 1, int renumber = -1) {
  FastOptions o;
  o.lane_kernel = lanes;
  o.lane_isa = isa;
  o.threads = threads;
  o.spatial_renumber = renumber;
  FastEngine e(p, o);
  e.run();
  Outcome out;
  for (int i = 0; i < e.num_robots(); ++i) out.state.push_back(e.state(i));
  out.summary = e.summaries();
  return out;
}

void expect_same_bits(const Outcome& a, const Outcome& b) {
  ASSERT_EQ(a.state.size(), b.state.size());
  for (std::size_t i = 0; i < a.state.size(); ++i) {
    ASSERT_EQ(a.state[i].size(), b.state[i].size());
    for (std::size_t c = 0; c < a.state[i].size(); ++c) {
      const double u = a.state[i][c], v = b.state[i][c];
      // Two NaNs match: which operand's payload an FMA passes on depends on the
      // instruction form the compiler picks, and IEEE 754 leaves it open.
      if (std::isnan(u) && std::isnan(v)) continue;
      EXPECT_EQ(std::memcmp(&u, &v, sizeof u), 0)
          << "robot " << i << ": x[" << c << "] " << u << " vs " << v;
    }
  }
  ASSERT_EQ(a.summary.size(), b.summary.size());
  for (std::size_t k = 0; k < a.summary.size(); ++k) {
    const RunSummary &x = a.summary[k], &y = b.summary[k];
    EXPECT_EQ(x.status, y.status) << x.message << " | " << y.message;
    EXPECT_EQ(x.message, y.message);
    EXPECT_EQ(x.failed_robot, y.failed_robot);
    EXPECT_EQ(x.steps, y.steps);
    EXPECT_EQ(x.end_time, y.end_time);
    EXPECT_EQ(x.rendezvous_time, y.rendezvous_time);
    EXPECT_EQ(x.rendezvous_at_end, y.rendezvous_at_end);
    EXPECT_EQ(x.edge_switches, y.edge_switches);
    EXPECT_EQ(x.first_switch_off_time, y.first_switch_off_time);
    EXPECT_EQ(x.final_spread, y.final_spread);
    EXPECT_EQ(x.final_total_distance, y.final_total_distance);
    EXPECT_EQ(x.peak_speed, y.peak_speed);
    EXPECT_EQ(x.peak_linear_speed, y.peak_linear_speed);
    EXPECT_EQ(x.peak_angular_speed, y.peak_angular_speed);
    EXPECT_EQ(x.max_theta_hat_norm, y.max_theta_hat_norm) << "team " << k;
    EXPECT_EQ(x.control_effort, y.control_effort) << "team " << k;
    ASSERT_EQ(x.events.size(), y.events.size());
    for (std::size_t j = 0; j < x.events.size(); ++j) {
      EXPECT_EQ(x.events[j].lost, y.events[j].lost);
      EXPECT_EQ(x.events[j].regained_time, y.events[j].regained_time);
    }
  }
}

/// n robots of `kind` at random on the complete graph or a ring (plus chords).
FastProblem team(int n, ModelKind kind, bool complete, double duration, std::uint64_t seed) {
  Swarm sw = random_geometric_swarm(n, 2.0, seed, 0.5);
  sw.edges.clear();
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (complete || j == i + 1 || (i == 0 && j == n - 1) || (j == i + 3 && i % 2 == 0))
        sw.edges.push_back({i, j, 1.0 + 0.25 * ((i + j) % 3)});
  return swarm_problem(sw, kind, 0.4, duration, seed);
}

/// `teams` copies of the one-team problem p, team t with every parameter and initial
/// value scaled by 1 + 0.1 t.
FastProblem batch_of(const FastProblem& p, int teams) {
  const int n = p.robots_per_team;
  FastProblem b = p;
  b.num_teams = teams;
  auto grow = [&](std::vector<double>& v) {
    if (v.empty()) return;  // a field the model does not use
    std::vector<double> out;
    for (int t = 0; t < teams; ++t)
      for (int r = 0; r < n; ++r) out.push_back(v[r] * (1.0 + 0.1 * t));
    v = out;
  };
  for (auto* v : {&b.mass, &b.inertia, &b.head_offset, &b.drag, &b.k_c, &b.gamma}) grow(*v);
  for (auto& c : b.initial_state) grow(c);
  for (auto& c : b.initial_theta_hat) grow(c);
  return b;
}

/// n robots of `kind` at random with E edges: the ring i ~ i + 1 first, then the
/// chords i ~ i + 2, i ~ i + 3, ... (mod n) until there are E.
FastProblem shaped(int n, int E, ModelKind kind, double duration, std::uint64_t seed) {
  FastProblem p = team(n, kind, false, duration, seed);
  p.edges.clear();
  for (int gap = 1; gap <= n / 2 && static_cast<int>(p.edges.size()) < E; ++gap)
    for (int i = 0; i < n && static_cast<int>(p.edges.size()) < E; ++i) {
      const int a = std::min(i, (i + gap) % n), b = std::max(i, (i + gap) % n);
      bool seen = false;
      for (const FastProblem::TeamEdge& e : p.edges) seen = seen || (e.i == a && e.j == b);
      if (!seen) p.edges.push_back({a, b, 1.0 + 0.25 * ((a + b) % 3)});
    }
  return p;
}

/// Whether this process may run lane_isa `isa`: the processor has it, the library was
/// built with it (CMakeLists.txt) and RENDEZVOUS_MAX_ISA allows it.
bool build_runs(int isa) {
  FastOptions o;
  o.lane_kernel = 1;
  o.lane_isa = isa;
  try {
    FastEngine e(team(3, ModelKind::kUnicycle, true, 0.01, 1), o);
  } catch (const InvalidArgument&) {
    return false;
  }
  return true;
}

/// Teams that fill the builds' vectors (2, 4 or 8 doubles: lane_kernel.hpp) partly,
/// exactly or over several vectors: robot counts that are not multiples of 4 (3, 5, 7)
/// or fill vectors of 2 and 4 exactly (4, 8); edge counts that fill the vectors of 2
/// and 4 exactly (4, 8: missing slots with sign 0 there, a zero edge lane at width 8)
/// or not (3, 5, 9, 12, 13); batches of 1, 3, 6 and 11 teams (a group of 4 and a rest;
/// Blocks of W teams, lane_kernel_impl.hpp, and a rest: 1 x 8 + 3, 2 x 4 + 3, 5 x 2 + 1).
std::vector<FastProblem> width_cases() {
  std::vector<FastProblem> out;
  const std::vector<std::pair<int, int>> shapes{{3, 3},  {4, 4},  {5, 5}, {5, 9},
                                                {7, 12}, {7, 13}, {8, 8}};
  int seed = 40;
  for (const auto& [n, E] : shapes)
    for (const int teams : {1, 3, 6, 11}) {
      const ModelKind kind = seed % 2 == 0 ? ModelKind::kUnicycle : ModelKind::kPointMass2;
      FastProblem p = batch_of(shaped(n, E, kind, 2.0, seed++), teams);
      EXPECT_EQ(static_cast<int>(p.edges.size()), E);
      out.push_back(std::move(p));
    }
  return out;
}

TEST(LaneKernel, BitIdenticalToTheGeneralKernelOnShippedExperiment1) {
  const FastProblem p = shipped("experiment1_ideal", 10.0);  // 6 robots, 8 edges: one edge vector
  const Outcome lanes = run(p, 1), general = run(p, 0);
  ASSERT_EQ(lanes.summary[0].status, RunStatus::kOk);
  EXPECT_TRUE(lanes.summary[0].rendezvous_reached);
  expect_same_bits(lanes, general);
}

TEST(LaneKernel, BitIdenticalOnShippedExperiment2WithItsRelocation) {
  const FastProblem p = shipped("experiment2_ideal", 32.0);
  ASSERT_FALSE(p.events.empty());
  const Outcome lanes = run(p, 1), general = run(p, 0);
  ASSERT_EQ(lanes.summary[0].events.size(), 1u);
  EXPECT_TRUE(lanes.summary[0].events[0].lost);
  expect_same_bits(lanes, general);
}

TEST(LaneKernel, BitIdenticalOnShippedPointMassesIn3D) {
  const FastProblem p = shipped("multirotor3d", 6.0);
  EXPECT_EQ(p.model, ModelKind::kPointMass3);
  expect_same_bits(run(p, 1), run(p, 0));
}

TEST(LaneKernel, BitIdenticalWithTwoEdgeVectorsAndMissingSlots) {
  // K6 has 15 edges: two edge vectors with one zero lane; a ring with chords on 8
  // robots has robots of degree 2 and 3 (missing slots); K5 10 edges.
  for (const auto& [n, complete] : std::vector<std::pair<int, bool>>{{6, true}, {8, false}, {5, true}})
    for (ModelKind kind : {ModelKind::kUnicycle, ModelKind::kPointMass2}) {
      SCOPED_TRACE(std::to_string(n) + (complete ? " complete" : " ring"));
      const FastProblem p = team(n, kind, complete, 4.0, 3 + n);
      expect_same_bits(run(p, 1), run(p, 0));
    }
}

TEST(LaneKernel, BitIdenticalWithSixteenEdgesAndNoPaddingLane) {
  // 8 robots, i ~ i+1 and i ~ i+2 (mod 8): 16 edges fill both edge vectors, so
  // missing slots use sign 0 (every robot has degree 4 here: no missing slot) ...
  FastProblem p = team(8, ModelKind::kUnicycle, false, 3.0, 9);
  p.edges.clear();
  for (int i = 0; i < 8; ++i) {
    p.edges.push_back({i, (i + 1) % 8, 1.0});
    p.edges.push_back({i, (i + 2) % 8, 0.5});
  }
  expect_same_bits(run(p, 1), run(p, 0));
  // ... and with 0-2 and 2-4 swapped for 1-5 and 3-7, robots 0, 2 and 4 have fewer
  // neighbours than robots 1 and 3 (missing slots).
  p.edges.erase(p.edges.begin() + 1);
  p.edges.push_back({1, 5, 1.0});
  p.edges.push_back({3, 7, 1.0});
  p.edges.erase(p.edges.begin() + 4);
  ASSERT_EQ(p.edges.size(), 16u);
  expect_same_bits(run(p, 1), run(p, 0));
  // In a batch of 11 (Blocks, whose lanes hold one team each, and a rest), every build.
  const FastProblem b = batch_of(p, 11);
  const Outcome general = run(b, 0);
  for (int isa : {0, 1, 2})
    if (build_runs(isa)) expect_same_bits(run(b, 1, isa), general);
}

TEST(LaneKernel, BitIdenticalInABatchOfPointMassesIn3D) {
  const FastProblem b = batch_of(shipped("multirotor3d", 3.0), 11);
  const Outcome general = run(b, 0);
  for (int isa : {0, 1, 2})
    if (build_runs(isa)) {
      SCOPED_TRACE("lane_isa " + std::to_string(isa));
      expect_same_bits(run(b, 1, isa), general);
    }
}

TEST(LaneKernel, ZeroForcePolicyCountsOnlyARobotsOwnEdgesInEveryForm) {
  // A star of 5 (E = 4) and a path of 3 (E = 2): their edges fill the vectors of 4 and
  // 2 exactly, so a leaf's missing neighbour slots point at a real edge lane with sign 0
  // (LaneGraph::slot). Under the zero-force policy a leaf whose own edge is inactive
  // gets tau = 0 whatever that other edge is (the general kernels count the robot's own
  // edges); the LaneTeam form once counted the other edge's mode there. Alone and in a
  // batch of 11 (Blocks and a rest), every build, against the general kernel.
  for (const bool star : {true, false}) {
    SCOPED_TRACE(star ? "star of 5" : "path of 3");
    FastProblem p = team(star ? 5 : 3, ModelKind::kUnicycle, false, 12.0, 17);
    p.edges.clear();
    for (int j = 1; j < (star ? 5 : 3); ++j) p.edges.push_back({star ? 0 : j - 1, j, 1.0});
    p.isolated = IsolatedPolicy::kZeroForce;
    for (const int teams : {1, 11}) {
      const FastProblem b = batch_of(p, teams);
      const Outcome general = run(b, 0);
      for (int isa : {0, 1, 2})
        if (build_runs(isa)) {
          SCOPED_TRACE("lane_isa " + std::to_string(isa) + ", teams " + std::to_string(teams));
          expect_same_bits(run(b, 1, isa), general);
        }
    }
  }
}

TEST(LaneKernel, BitIdenticalUnderTheZeroForcePolicyAndARendezvousStop) {
  FastProblem p = team(7, ModelKind::kUnicycle, false, 20.0, 11);
  p.isolated = IsolatedPolicy::kZeroForce;
  p.rendezvous_hold_s = 0.5;
  const Outcome lanes = run(p, 1);
  EXPECT_LT(lanes.summary[0].end_time, 20.0);  // the stop fired
  expect_same_bits(lanes, run(p, 0));
}

TEST(LaneKernel, StepsRunBackToBackMatchTheGeneralKernelWhenAdvancedInPieces) {
  // One thread runs the lane kernel's steps back to back between output points while
  // no mode changes; the general kernel steps one by one. Advanced to stop times off
  // the step grid, with and without a rendezvous stop (hold), the two agree at every
  // stop, bit for bit.
  for (const double hold : {-1.0, 0.3}) {
    SCOPED_TRACE("hold " + std::to_string(hold));
    FastProblem p = shipped("experiment1_ideal", 6.0);
    p.rendezvous_hold_s = hold;
    FastOptions lo, go;
    lo.lane_kernel = 1;
    go.lane_kernel = 0;
    FastEngine lanes(p, lo), general(p, go);
    for (const double stop : {0.0137, 0.25, 0.2504, 0.61, 1.23, 3.0, 100.0}) {
      lanes.advance(stop);
      general.advance(stop);
      ASSERT_EQ(lanes.steps(), general.steps()) << "stop " << stop;
      ASSERT_EQ(lanes.time(), general.time()) << "stop " << stop;
      for (int i = 0; i < lanes.num_robots(); ++i) {
        const std::vector<double> a = lanes.state(i), b = general.state(i);
        ASSERT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0)
            << "robot " << i << " at stop " << stop;
      }
    }
    Outcome a, b;
    a.summary = lanes.summaries();
    b.summary = general.summaries();
    EXPECT_TRUE(a.summary[0].rendezvous_reached);
    if (hold > 0) EXPECT_LT(a.summary[0].end_time, 6.0);  // the stop fired
    else EXPECT_EQ(a.summary[0].end_time, 6.0);
    expect_same_bits(a, b);
  }
}

/// Whether a and b hold the same bits, any two NaNs matching (as expect_same_bits).
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(std::isnan(a[i]) && std::isnan(b[i])) && std::memcmp(&a[i], &b[i], sizeof a[i]) != 0)
      return false;
  return true;
}

TEST(LaneKernel, KeptBlocksGiveEveryReadWhatTheGeneralKernelGives) {
  // A batch of 11 teams keeps its Blocks between passes (LaneKeep, lane_kernel.hpp): the
  // engine's lane teams then hold only what each pass writes back (the modes and, when
  // watched, the centres), and every other read must bring them up to date first.
  // Advanced pass by pass with the centres watched (as the collision report runs), read
  // through every accessor at stops on and off the step grid, across Experiment 2's
  // relocation (an event, which writes the teams) and a team's divergence, the lane
  // kernel gives what the general kernel gives, bit for bit, at every build. And on
  // Experiment 1 (no event, so passes are bursts of steps) so do the centres the Blocks
  // log after each inner step.
  FastProblem e2 = batch_of(shipped("experiment2_ideal", 29.0), 11);
  const int n = e2.robots_per_team;
  for (int r = 0; r < n; ++r) e2.k_c[2 * n + r] = 1e9;  // team 2 (in a Block at every width) diverges
  e2.divergence_bound = 1e3;
  const FastProblem e1 = batch_of(shipped("experiment1_ideal", 4.0), 11);
  for (int isa : {0, 1, 2})
    for (const bool second : {false, true}) {
      if (!build_runs(isa)) continue;
      SCOPED_TRACE("lane_isa " + std::to_string(isa) + (second ? ", experiment 1" : ", experiment 2"));
      const FastProblem& b = second ? e1 : e2;
      FastOptions lo, go;
      lo.lane_kernel = 1;
      lo.lane_isa = isa;
      go.lane_kernel = 0;
      FastEngine lanes(b, lo), general(b, go);
      lanes.watch_centres(0, 2);
      int passes = 0;
      long logged = 0;
      for (const double stop : {0.0137, 0.25, 0.61, 5.0, 27.99, 28.3, 100.0}) {
        // Pass by pass up to the stop, reading the watched centres after each (what every
        // pass writes back), then everything else.
        while (lanes.time() < std::min(stop, b.duration) && lanes.advance_pass()) {
          ++passes;
          // The centres the pass logged after each inner step (the Blocks' log), against
          // the general kernel's at that step.
          const std::span<const double> inner = lanes.inner_step_times();
          for (std::size_t s = 0; s < inner.size(); ++s) {
            general.advance(inner[s]);
            ASSERT_EQ(general.time(), inner[s]);
            for (int k = 0; k < b.num_teams; ++k) {
              if (!(lanes.inner_steps_moved(k) >> s & 1)) continue;
              std::vector<double> c(2 * static_cast<std::size_t>(n)), d(c.size());
              lanes.inner_centres(k, s, c.data());
              general.team_components(k, 0, 2, d.data());
              ASSERT_TRUE(same_bits(c, d))
                  << "inner step " << s << " of pass " << passes << ", team " << k;
              ++logged;
            }
          }
          general.advance(lanes.time());
          ASSERT_EQ(lanes.steps(), general.steps()) << "pass " << passes;
          for (int k = 0; k < b.num_teams; ++k) {
            std::vector<double> c(2 * static_cast<std::size_t>(n)), d(c.size());
            lanes.team_components(k, 0, 2, c.data());
            general.team_components(k, 0, 2, d.data());
            ASSERT_TRUE(same_bits(c, d))
                << "centres of team " << k << " after pass " << passes << ": " << c[0] << " vs " << d[0];
            ASSERT_EQ(lanes.team_centres_unchanged(k, 0, 2), general.team_centres_unchanged(k, 0, 2))
                << "team " << k << " after pass " << passes;
          }
        }
        general.advance(lanes.time());
        ASSERT_EQ(lanes.steps(), general.steps()) << "stop " << stop;
        ASSERT_EQ(lanes.time(), general.time()) << "stop " << stop;
        for (int k = 0; k < b.num_teams; ++k) {
          std::vector<double> a(2 * static_cast<std::size_t>(n)), g(a.size());
          lanes.team_components(k, 0, 2, a.data());
          general.team_components(k, 0, 2, g.data());
          EXPECT_TRUE(same_bits(a, g)) << "centres of team " << k << " at stop " << stop;
          std::vector<double> va(static_cast<std::size_t>(n)), vg(va.size());
          lanes.team_components(k, 3, 1, va.data());  // v: not watched, so a sync
          general.team_components(k, 3, 1, vg.data());
          EXPECT_TRUE(same_bits(va, vg)) << "v of team " << k << " at stop " << stop;
        }
        for (int i = 0; i < lanes.num_robots(); ++i) {
          EXPECT_TRUE(same_bits(lanes.state(i), general.state(i)))
              << "robot " << i << " at stop " << stop;
        }
      }
      EXPECT_GT(passes, 100);
      Outcome a, g;
      a.summary = lanes.summaries();
      g.summary = general.summaries();
      if (second) {
        EXPECT_GT(logged, 1000);
      } else {
        EXPECT_EQ(a.summary[2].status, RunStatus::kDiverged);
        ASSERT_EQ(a.summary[0].events.size(), 1u);
      }
      expect_same_bits(a, g);
    }
}

TEST(LaneKernel, BitIdenticalInABatchOfTeamsAndWhenATeamDiverges) {
  FastProblem p = team(6, ModelKind::kUnicycle, false, 3.0, 21);
  // Three teams with different gains and poses; the third diverges.
  const int n = p.robots_per_team;
  FastProblem b = batch_of(p, 3);
  for (int r = 0; r < n; ++r) b.k_c[2 * n + r] = 1e9;
  b.divergence_bound = 1e3;
  const Outcome lanes = run(b, 1), general = run(b, 0);
  ASSERT_EQ(lanes.summary.size(), 3u);
  EXPECT_EQ(lanes.summary[0].status, RunStatus::kOk);
  EXPECT_EQ(lanes.summary[2].status, RunStatus::kDiverged) << lanes.summary[2].message;
  expect_same_bits(lanes, general);
}

/// Team k of the batch b (every per-robot field's slice k) as a problem of its own.
FastProblem team_slice(const FastProblem& b, int k) {
  const int n = b.robots_per_team;
  FastProblem p = b;
  p.num_teams = 1;
  auto cut = [&](std::vector<double>& v) {
    if (v.empty()) return;
    v = std::vector<double>(v.begin() + k * n, v.begin() + (k + 1) * n);
  };
  for (auto* v : {&p.mass, &p.inertia, &p.head_offset, &p.drag, &p.k_c, &p.gamma}) cut(*v);
  for (auto& c : p.initial_state) cut(c);
  for (auto& c : p.initial_theta_hat) cut(c);
  return p;
}

/// The teams of b in the order `order` as one batch.
FastProblem reordered(const FastProblem& b, const std::vector<int>& order) {
  FastProblem out = team_slice(b, order[0]);
  out.num_teams = static_cast<int>(order.size());
  for (std::size_t m = 1; m < order.size(); ++m) append_team(out, team_slice(b, order[m]));
  return out;
}

/// Team k's part of a batch's outcome (n robots per team): its summary, and its final
/// state when it ran to the end (the engine keeps stepping a team that stopped, in a
/// batch, while others run; its summary holds what it had when it stopped).
Outcome team_part(const Outcome& o, int k, int n, double duration) {
  Outcome t;
  t.summary = {o.summary[static_cast<std::size_t>(k)]};
  if (t.summary[0].end_time == duration)
    t.state.assign(o.state.begin() + k * n, o.state.begin() + (k + 1) * n);
  return t;
}

TEST(LaneKernel, EachTeamOfAGroupGivesTheBitsItGivesAlone) {
  // 11 teams: Blocks of W teams in the lanes of each vector (lane_kernel_impl.hpp: one
  // Block of 8 at AVX-512, two of 4 at x86-64-v3, five of 2 at the baseline), then the
  // rest (3, 3, 1) one team per vector, in a group of 4 or alone (step()). Two threads
  // split them into other Blocks and rests. Partners stop at different times: team 1 diverges at once
  // (team 5, with high gains, may diverge later), teams 3 and 6 (low gains) run to the end, the others
  // stop after holding rendezvous for 0.3 s, each at its own time. Each team must give the bits it gives
  // alone, in the batch's order, in the reverse order (other partners) and on two threads (other
  // groups), at every build. (Not against the general kernel: for teams 3 and 6, which do not meet, its
  // max_theta_hat_norm differs from the lane kernel's in the last digits even for one team alone, a
  // difference this test found and left open.)
  for (const ModelKind kind : {ModelKind::kUnicycle, ModelKind::kPointMass2}) {
    FastProblem b = batch_of(team(6, kind, false, 4.0, 31), 11);
    const int n = b.robots_per_team, T = b.num_teams;
    for (int r = 0; r < n; ++r) {
      b.k_c[1 * n + r] = 1e9;                               // diverges at once
      b.k_c[5 * n + r] = 300.0 * (1 + r);                   // high gains
      for (int slow : {3, 6}) b.k_c[slow * n + r] *= 0.02;  // no rendezvous within 4 s
    }
    b.divergence_bound = 1e3;
    b.rendezvous_hold_s = 0.3;
    std::vector<int> reverse(T);
    for (int k = 0; k < T; ++k) reverse[k] = T - 1 - k;
    const FastProblem rb = reordered(b, reverse);
    const Outcome general = run(b, 0, -1, 1, 0);  // for the stop times
    int diverged = 0;
    std::vector<double> ends;
    for (const RunSummary& s : general.summary) {
      diverged += s.status == RunStatus::kDiverged;
      ends.push_back(s.end_time);
    }
    EXPECT_GE(diverged, 1);
    // Some teams run to the end (their final states are compared too), the others stop
    // at several different times.
    EXPECT_GE(std::count(ends.begin(), ends.end(), b.duration), 2);
    std::sort(ends.begin(), ends.end());
    EXPECT_GE(std::unique(ends.begin(), ends.end()) - ends.begin(), 4);
    for (int isa : {0, 1, 2}) {
      if (!build_runs(isa)) continue;
      SCOPED_TRACE("lane_isa " + std::to_string(isa) + ", kind " +
                   std::to_string(static_cast<int>(kind)));
      // As fast::run_batch runs a batch: no spatial renumbering (each team keeps its
      // robots' order, as alone). Two threads split the teams into other groups.
      const Outcome together = run(b, 1, isa, 1, 0), backwards = run(rb, 1, isa, 1, 0);
      expect_same_bits(run(b, 1, isa, 2, 0), together);
      for (int k = 0; k < T; ++k) {
        SCOPED_TRACE("team " + std::to_string(k));
        const Outcome alone = team_part(run(team_slice(b, k), 1, isa, 1, 0), 0, n, b.duration);
        expect_same_bits(team_part(together, k, n, b.duration), alone);
        expect_same_bits(team_part(backwards, T - 1 - k, n, b.duration), alone);
      }
    }
  }
}

TEST(LaneKernel, EveryBuildGivesTheSameBits) {
  // Baseline (FMA in software) against the x86-64-v3 and AVX-512 builds, where present.
  const FastProblem p = shipped("experiment2_ideal", 30.0);
  const FastProblem q = team(8, ModelKind::kPointMass2, false, 3.0, 5);
  const Outcome pb = run(p, 1, 0), qb = run(q, 1, 0);
  int builds = 0;
  for (int isa : {1, 2}) {
    if (!build_runs(isa)) continue;
    ++builds;
    SCOPED_TRACE("lane_isa " + std::to_string(isa));
    expect_same_bits(pb, run(p, 1, isa));
    expect_same_bits(qb, run(q, 1, isa));
  }
  if (builds == 0) GTEST_SKIP() << "this processor or this build has neither AVX2+FMA nor AVX-512F";
}

TEST(LaneKernel, EveryWidthIsBitIdenticalToTheGeneralKernelOnPartlyFilledVectors) {
  for (const FastProblem& p : width_cases()) {
    SCOPED_TRACE(std::to_string(p.robots_per_team) + " robots, " + std::to_string(p.edges.size()) +
                 " edges, " + std::to_string(p.num_teams) + " teams");
    const Outcome general = run(p, 0);
    for (int isa : {0, 1, 2}) {
      if (!build_runs(isa)) continue;
      SCOPED_TRACE("lane_isa " + std::to_string(isa));
      expect_same_bits(general, run(p, 1, isa));
    }
  }
}

/// The InvalidArgument message of constructing the engine, or "no error".
std::string construction_error(const FastProblem& p, const FastOptions& o) {
  try {
    FastEngine e(p, o);
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "no error";
}

TEST(LaneKernel, UnknownInstructionSetIsAnError) {
  FastOptions o;
  o.lane_isa = 3;
  const std::string what = construction_error(team(6, ModelKind::kUnicycle, false, 1.0, 1), o);
  EXPECT_NE(what.find("lane_isa must be -1, 0, 1 or 2, got 3"), std::string::npos) << what;
}

// RENDEZVOUS_MAX_ISA caps the builds a process may run (src/fast/lane_kernel.hpp). It is
// read once per process, so ctest runs this test in processes of its own with the
// variable set (tests/CMakeLists.txt: fast.isa_cap_*); without it the test is skipped.
TEST(LaneKernel, EnvironmentCapsTheInstructionSet) {
  const char* env = std::getenv("RENDEZVOUS_MAX_ISA");
  if (env == nullptr) GTEST_SKIP() << "RENDEZVOUS_MAX_ISA is not set (ctest sets it)";
  const std::string cap = env;
  const FastProblem p = team(6, ModelKind::kUnicycle, false, 1.0, 1);
  FastOptions o;
  o.lane_kernel = 1;
  if (cap != "baseline" && cap != "x86-64-v3" && cap != "avx512") {
    const std::string what = construction_error(p, o);
    EXPECT_NE(what.find("RENDEZVOUS_MAX_ISA must be baseline, x86-64-v3 or avx512, got '" + cap + "'"),
              std::string::npos)
        << what;
    return;
  }
  const int limit = cap == "baseline" ? 0 : cap == "x86-64-v3" ? 1 : 2;
  for (int isa = limit + 1; isa <= 2; ++isa) {
    o.lane_isa = isa;
    const std::string what = construction_error(p, o);
    EXPECT_NE(what.find("RENDEZVOUS_MAX_ISA excludes"), std::string::npos) << isa << ": " << what;
  }
  // Below the cap every build still runs, with the same bits as the baseline.
  const Outcome base = run(p, 1, 0);
  for (int isa = 1; isa <= limit; ++isa) {
    if (!build_runs(isa)) continue;
    expect_same_bits(base, run(p, 1, isa));
  }
  expect_same_bits(base, run(p, 1, -1));
  // The capped build at its own width, on vectors it fills partly, against the
  // general kernel (which the cap also governs: fast_kernels.cpp).
  for (const FastProblem& q : width_cases()) {
    SCOPED_TRACE(std::to_string(q.robots_per_team) + " robots, " + std::to_string(q.edges.size()) +
                 " edges, " + std::to_string(q.num_teams) + " teams");
    expect_same_bits(run(q, 0), run(q, 1, -1));
  }
}

TEST(LaneKernel, RequiredButTheTeamDoesNotFitIsAnError) {
  FastOptions o;
  o.lane_kernel = 1;
  const std::string what = construction_error(team(9, ModelKind::kUnicycle, false, 1.0, 1), o);
  EXPECT_NE(what.find("at most 8 robots"), std::string::npos) << what;
  const FastProblem q = team(7, ModelKind::kUnicycle, true, 1.0, 1);  // 21 edges
  EXPECT_THROW(FastEngine(q, o), InvalidArgument);
}

TEST(LaneKernel, PeaksIncludeTheFinalStateAsTheGeneralKernels) {
  // Teams that do not meet within the run: |theta_hat| grows to the end, so its maximum
  // is the final state's, which the engine tracks after the last step (measure). The
  // lane kernel's teams once lost it when they were finalised (lanes_out over the
  // tracked values): max_theta_hat_norm was the one at the last step's start, 7e-4 lower
  // for one of these robots, where the general kernels and the reference include it.
  for (const ModelKind kind : {ModelKind::kUnicycle, ModelKind::kPointMass2}) {
    FastProblem p = team(6, kind, false, 4.0, 31);
    for (double& k : p.k_c) k *= 0.02;
    const Outcome general = run(p, 0);
    for (int isa : {0, 1, 2}) {
      if (!build_runs(isa)) continue;
      SCOPED_TRACE("lane_isa " + std::to_string(isa) + ", kind " +
                   std::to_string(static_cast<int>(kind)));
      const Outcome lanes = run(p, 1, isa);
      ASSERT_FALSE(lanes.summary[0].rendezvous_reached);
      expect_same_bits(general, lanes);
    }
  }
}

}  // namespace

}  // namespace rendezvous::fast
