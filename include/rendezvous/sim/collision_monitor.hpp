#pragma once

#include <limits>
#include <map>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "rendezvous/sim/body_grid.hpp"
#include "rendezvous/sim/run_result.hpp"
#include "rendezvous/sim/simulation_setup.hpp"

namespace rendezvous {

/// The collision report of a run (docs/bodies.md): it is shown the team's bodies at
/// t = 0 and at the end of every integrator step (and after an event), finds every
/// overlapping pair with a BodyGrid (all pairs, neighbours or not) and the minimum
/// clearance, and writes RunSummary's collision fields. Both engines report through
/// this one piece of code. Counting is step by step: a step that ends with a pair
/// overlapping adds its length to that pair's (and the team's) contact time; a pair
/// that overlaps at the end of a step but did not at the end of the one before is a
/// collision (contact onset) at that time.
class CollisionMonitor {
 public:
  /// Radii from RobotSetup::footprint(); `setup` must outlive the monitor.
  explicit CollisionMonitor(const SimulationSetup& setup);

  /// The team at time t (>= the last time seen); y in the reference layout
  /// [x_0; theta_hat_0; x_1; theta_hat_1; ...]. A non-finite state is ignored.
  void observe(double t, const Eigen::Ref<const Eigen::VectorXd>& y);
  /// The same, given the body centres (robot after robot, num_dofs() coordinates each)
  /// instead of the state; the caller vouches that the team's state is finite (a
  /// non-finite centre is still ignored). For an engine that holds the state in its own
  /// arrays (FastEngine::team_components with centre_slice()): no layout conversion.
  void observe_centres(double t, std::span<const double> centres);
  /// The skip of a quiet step: max(minimum clearance so far, 0) once the monitor has seen
  /// the team with a closest pair and no pair was in contact at the last time seen;
  /// otherwise -infinity (the next step needs observe() or observe_centres()).
  double quiet_above() const;
  /// The team at time t when the caller has shown, on its own copy of the state, that
  /// every pair's gap is >= quiet_above() >= 0 (gap_at_least of body_grid.hpp): then no
  /// pair is in contact and none is closer than the minimum so far, and with none in
  /// contact at the last time seen the report (docs/bodies.md) is what observe() of that
  /// state gives: the same collisions, contact time and minimum clearance. Only the
  /// time seen moves on; the centres kept for the unchanged-centres test stay those of
  /// the last full pass, which had no contact, so that test stays exact. An engine that
  /// tests its own arrays (FastEngine::team_bodies_apart) then copies no centres.
  void observe_quiet(double t);
  /// The team at time t when the caller has shown that its body centres are bit for bit
  /// those of the last time seen (e.g. FastEngine::team_centres_unchanged: a team at rest
  /// after rendezvous, where the speeds are far below one ulp of the positions per step):
  /// what observe() gives for them, each touching pair's contact time grows by the step
  /// (docs/bodies.md), with no copy and no comparison of the centres here. After
  /// observe_quiet() the centres last seen are also those of a quiet step, so the same holds.
  void observe_same_centres(double t);
  /// observe_same_centres(t) for each of `times` in turn (ascending; none: nothing), in one
  /// call: a run of inner steps of an engine's burst (FastEngine::inner_step_times) that
  /// kept the team's centres. Each touching pair's contact time adds the steps one
  /// by one, as the calls one by one would (the same bits).
  void observe_same_centres(std::span<const double> times);
  /// Whether a full pass compares every pair directly, in one loop (a team of at most
  /// BodyGrid::kDirect bodies: observe_small()), rather than through the grid.
  bool every_pair() const { return !touching_pair_.empty() || radii_.size() < 2; }
  /// The bodies' radii, robot by robot (RobotSetup::footprint()).
  std::span<const double> radii() const { return radii_; }
  /// k when every robot's body_centre(x) is x.segment(k, num_dofs()) of its physical
  /// state x; -1 when some robot's centre is computed otherwise.
  int centre_slice() const;
  int dim() const { return dim_; }
  /// The closest pair of bodies in state y (gap = the minimum clearance).
  ClosestBodies closest(const Eigen::Ref<const Eigen::VectorXd>& y);
  /// Writes the collision fields of summary (collisions ... min_clearance_pair).
  void write(RunSummary& summary) const;

 private:
  bool load(const Eigen::Ref<const Eigen::VectorXd>& y);
  /// observe() once centres_ holds the team's centres.
  void observe_loaded(double t);
  /// observe() when the centres are those of the last time seen.
  void observe_unchanged(double t);
  /// observe_loaded() of a team of at most BodyGrid::kDirect bodies: the every-pair pass
  /// of BodyGrid::closest_below_and_contacts (the same pairs skipped, the same gaps, the
  /// first minimum in (i, j) order) and the report's update in one loop over the pairs,
  /// each pair's record found through touching_pair_ instead of a merge with touching_.
  void observe_small(double t);
  /// observe_small()'s loop over the pairs, for Dim coordinates (0: dim_ at run time).
  template <int Dim>
  void small_pass(double t);
  /// The entry of pairs_ for a contact onset of bodies i < j at t, counted.
  CollisionPair* onset(int i, int j, double t);
  /// The full pass of observe_loaded(): the closest pair below the minimum so far and
  /// the contacts into now_, and (a team of more than BodyGrid::kDirect bodies whose
  /// minimum is known) the candidate pairs for the steps that follow.
  ClosestBodies full_pass();
  /// Whether every body is within budget_ of its centre at the last full pass (then
  /// only the candidate pairs can be in contact or below the minimum clearance).
  bool within_budget() const;
  /// The candidate pairs' gaps at centres_: the closest one below the minimum so far
  /// (the first in (i, j) order on a tie) and the contacts into now_. A candidate whose
  /// squared distance shows a gap >= max(minimum so far, 0) (gap_at_least) is neither and
  /// is skipped without a square root.
  ClosestBodies candidates_pass();

  const SimulationSetup& setup_;
  std::vector<int> offset_;  ///< of x_i in y
  /// Per robot, k when the model's body_centre(x) is x.segment(k, d), found by asking
  /// the model at two probe states (then the centre is read from y directly, with no
  /// call and no allocation per step); -1: body_centre() is called.
  std::vector<int> slice_;
  std::vector<double> radii_, centres_;
  std::vector<double> last_;  ///< the centres at the last time seen
  int dim_ = 2;
  BodyGrid grid_;
  std::vector<BodyContact> now_;
  std::vector<std::pair<int, int>> touching_,
      touching_next_;                                 ///< pairs overlapping at the last time seen
  std::vector<CollisionPair*> record_, record_next_;  ///< their entries of pairs_
  std::vector<double> steps_;  ///< observe_same_centres(times): the steps between the times
  /// A team of at most BodyGrid::kDirect bodies (observe_small(); touching_ is not kept):
  /// per pair, in (i, j) order, its entry of pairs_ when it overlapped at the last time
  /// seen, else null.
  std::vector<CollisionPair*> touching_pair_;
  /// The same pairs' bounds on d2 of gap_at_least (gap_at_least_bound) for the skip
  /// bound_skip_ (NaN: none worked out yet).
  std::vector<double> pair_bound_;
  double bound_skip_ = std::numeric_limits<double>::quiet_NaN();
  std::map<std::pair<int, int>, CollisionPair> pairs_;
  bool seen_ = false;
  double t_last_ = 0.0;
  long collisions_ = 0;
  std::optional<double> first_collision_;
  double contact_time_ = 0.0;
  double max_penetration_ = 0.0;
  ClosestBodies min_;
  double min_time_ = 0.0;
  /// The candidate pairs (docs/bodies.md "Steps between full passes"): every pair whose
  /// gap at the last full pass was < max(minimum then, 0) + 2 budget_ + a rounding
  /// margin. While no body has moved more than budget_ from ref_ (its centre then), no
  /// other pair can be in contact or below the minimum clearance, so a step evaluates
  /// these pairs alone, each gap computed as the full pass does (BodyGrid::pair_gap).
  /// The budget is 32 steps of the step's displacement (collision_monitor.cpp, kBudgetSteps).
  std::vector<BodyContact> candidates_;
  std::vector<double> ref_;  ///< the centres at the last full pass with candidates
  double budget_ = -1.0;     ///< < 0: no candidates (the next step makes a full pass)
};

}  // namespace rendezvous
