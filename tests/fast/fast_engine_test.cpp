#include "rendezvous/fast/fast_engine.hpp"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "rendezvous/error.hpp"
#include "rendezvous/fast/spatial.hpp"

#include "fast/allocation_counter.hpp"  // g_allocations, for the allocation guard below

namespace rendezvous::fast {
namespace {

FastProblem swarm(int n, ModelKind kind, double duration) {
  const Swarm sw = random_geometric_swarm(n, 6.0, 5);
  FastProblem p = swarm_problem(sw, kind, 0.6, duration, 9);
  p.output_rate_hz = 20.0;
  return p;
}

std::vector<std::vector<double>> states(const FastEngine& e) {
  std::vector<std::vector<double>> s;
  for (int i = 0; i < e.num_robots(); ++i) s.push_back(e.state(i));
  return s;
}

void expect_bit_identical(const std::vector<std::vector<double>>& a,
                          const std::vector<std::vector<double>>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].size(), b[i].size());
    ASSERT_EQ(std::memcmp(a[i].data(), b[i].data(), a[i].size() * sizeof(double)), 0) << "robot " << i;
  }
}

/// Runs p on 2 and 3 threads (o1 otherwise) and expects the states of `one` (o1,
/// 1 thread), bit for bit; `more` checks anything else of each run.
template <class More>
void expect_threads_match(const FastProblem& p, const FastOptions& o1, const FastEngine& one,
                          More more) {
  for (int threads : {2, 3}) {
    FastOptions o = o1;
    o.threads = threads;
    FastEngine many(p, o);
    many.run();
    expect_bit_identical(states(one), states(many));
    more(many);
  }
}

class FastEngineThreads : public ::testing::TestWithParam<ModelKind> {};

TEST_P(FastEngineThreads, MultiThreadedRunIsBitIdenticalToSingleThreaded) {
  const FastProblem p = swarm(3000, GetParam(), 0.4);
  FastOptions o1;
  o1.threads = 1;
  o1.spatial_renumber = 1;
  FastEngine one(p, o1);
  one.run();
  const RunSummary s1 = one.summaries()[0];
  ASSERT_EQ(s1.status, RunStatus::kOk) << s1.message;
  expect_threads_match(p, o1, one, [&](const FastEngine& many) {
    const RunSummary s = many.summaries()[0];
    EXPECT_EQ(s.peak_speed, s1.peak_speed);
    EXPECT_EQ(s.max_theta_hat_norm, s1.max_theta_hat_norm);
    EXPECT_EQ(s.edge_switches, s1.edge_switches);
    EXPECT_EQ(s.final_spread, s1.final_spread);
    EXPECT_EQ(s.steps, s1.steps);
  });
}

TEST(FastEngine, ZeroForcePolicyIsBitIdenticalAcrossThreads) {
  // delta = 1 m on the density-1 disc graph (radius about 1.4 m): about half the edges
  // start inactive and many robots have no active bearing, so the isolated-robot
  // counts pushed across the threads' blocks decide tau = 0 for them.
  FastProblem p = swarm(3000, ModelKind::kPointMass2, 0.3);
  p.delta = 1.0;
  p.isolated = IsolatedPolicy::kZeroForce;
  FastProblem damp = p;
  damp.isolated = IsolatedPolicy::kDampToRest;
  p.gravity = damp.gravity = 0.0;
  // start the swarm moving so that tau = 0 and tau = -k_c s differ
  for (int i = 0; i < 3000; ++i) {
    p.initial_state[2][i] = damp.initial_state[2][i] = 0.1 * std::sin(i);
    p.initial_state[3][i] = damp.initial_state[3][i] = 0.1 * std::cos(i);
  }
  FastOptions o1;
  o1.threads = 1;
  o1.spatial_renumber = 1;
  FastEngine one(p, o1), other(damp, o1);
  one.run();
  other.run();
  ASSERT_EQ(one.summaries()[0].status, RunStatus::kOk) << one.summaries()[0].message;
  int differ = 0;
  for (int i = 0; i < 3000; ++i) differ += one.state(i) != other.state(i);
  EXPECT_GT(differ, 100) << "the policy changed too few robots to test it";
  expect_threads_match(p, o1, one, [](const FastEngine&) {});
}

INSTANTIATE_TEST_SUITE_P(Models, FastEngineThreads,
                         ::testing::Values(ModelKind::kUnicycle, ModelKind::kPointMass2));

TEST(FastEngine, StepLoopDoesNotAllocate) {
  for (int threads : {1, 2}) {
    const FastProblem p = swarm(2000, ModelKind::kUnicycle, 10.0);
    FastOptions o;
    o.threads = threads;
    FastEngine e(p, o);
    e.advance(0.01);  // warm-up
    const long before = g_allocations.load();
    ASSERT_GT(before, 0) << "the counting operator new is not in use";
    e.advance(0.5);  // 490 steps, crossing 10 output-grid boundaries
    const long after = g_allocations.load();
    EXPECT_EQ(after - before, 0) << "threads " << threads;
    EXPECT_GT(e.steps(), 400);
  }
}

TEST(FastEngine, LaneKernelStepLoopDoesNotAllocate) {
  // A batch of 40 teams of 6 unicycles on the lane kernel, on one and two threads.
  Swarm sw = random_geometric_swarm(6, 2.0, 7, 0.5);
  sw.edges = {{0, 1, 1.0}, {1, 2, 1.0}, {2, 3, 1.0}, {3, 4, 1.0}, {4, 5, 1.0}, {0, 5, 1.0}, {0, 3, 1.0}};
  FastProblem one = swarm_problem(sw, ModelKind::kUnicycle, 0.4, 10.0, 7);
  FastProblem p = one;
  p.num_teams = 40;
  auto repeat = [&](std::vector<double>& v) {
    if (v.empty()) return;  // a field the model does not use
    std::vector<double> out;
    for (int t = 0; t < p.num_teams; ++t) out.insert(out.end(), v.begin(), v.end());
    v = out;
  };
  for (auto* v : {&p.mass, &p.inertia, &p.head_offset, &p.drag, &p.k_c, &p.gamma}) repeat(*v);
  for (auto& c : p.initial_state) repeat(c);
  for (auto& c : p.initial_theta_hat) repeat(c);
  for (int threads : {1, 2}) {
    FastOptions o;
    o.threads = threads;
    o.lane_kernel = 1;
    FastEngine e(p, o);
    e.advance(0.01);
    const long before = g_allocations.load();
    e.advance(0.5);
    EXPECT_EQ(g_allocations.load() - before, 0) << "threads " << threads;
    EXPECT_GT(e.steps(), 400);
  }
}

TEST(FastEngine, RenumberingOnlyChangesTheLastBits) {
  const FastProblem p = swarm(2000, ModelKind::kPointMass2, 0.3);
  FastOptions plain, morton;
  plain.spatial_renumber = 0;
  morton.spatial_renumber = 1;
  FastEngine a(p, plain), b(p, morton);
  a.run();
  b.run();
  const auto sa = states(a), sb = states(b);
  for (std::size_t i = 0; i < sa.size(); ++i)
    for (std::size_t c = 0; c < sa[i].size(); ++c) EXPECT_NEAR(sa[i][c], sb[i][c], 1e-9);
}

TEST(Spatial, MortonOrderIsAPermutationThatKeepsNeighboursClose) {
  const Swarm sw = random_geometric_swarm(20000, 6.0, 1);
  ASSERT_EQ(sw.x.size(), 20000u);
  // The generator returns points already in Morton order: re-ordering is the identity.
  const std::vector<int> order = morton_order(sw.x, sw.y);
  for (int k = 0; k < 20000; ++k) ASSERT_EQ(order[k], k);
  // Mean degree close to 6 (a little less: the border).
  const double mean_degree = 2.0 * static_cast<double>(sw.edges.size()) / 20000.0;
  EXPECT_GT(mean_degree, 5.5);
  EXPECT_LT(mean_degree, 6.2);
  std::set<std::pair<int, int>> seen;
  long near = 0;
  for (const auto& e : sw.edges) {
    ASSERT_LT(e.i, e.j);
    ASSERT_TRUE(seen.insert({e.i, e.j}).second);
    const double dx = sw.x[e.i] - sw.x[e.j], dy = sw.y[e.i] - sw.y[e.j];
    ASSERT_LT(dx * dx + dy * dy, sw.radius * sw.radius);
    near += (e.j - e.i) < 512;
  }
  // Most neighbours sit within a few cache lines of each other.
  EXPECT_GT(static_cast<double>(near) / static_cast<double>(sw.edges.size()), 0.8);
}

TEST(FastProblem, ValidateNamesTheBadField) {
  FastProblem p = swarm(10, ModelKind::kUnicycle, 1.0);
  auto error_of = [&p] {
    try {
      p.validate();
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  p.delta = -1.0;
  EXPECT_EQ(error_of(), "fast: delta must be >= 0, got -1");
  p.delta = 0.0;  // the ideal bearing (2) needs the coincidence policy's radius
  EXPECT_EQ(error_of(), "fast: delta = 0 needs a coincidence_radius > 0, got 0");
  p.coincidence_radius = 0.05;
  EXPECT_EQ(error_of(), "no error");
  p.controller_rate_hz = -1.0;
  EXPECT_EQ(error_of(), "fast: controller_rate_hz must be >= 0, got -1");
}

}  // namespace
}  // namespace rendezvous::fast
