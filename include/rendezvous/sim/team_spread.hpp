#pragma once

#include <vector>

#include <Eigen/Dense>

namespace rendezvous {

/// The spread of a team, its largest pairwise distance max_{i<j} |q_i - q_j| (0 for
/// fewer than two robots), as TeamSample::spread and RunSummary::final_spread record
/// it. Bit-equal to the loop over every pair taking
/// `spread = std::max(spread, (q[i] - q[j]).norm())` from 0: the pair that attains
/// the maximum is found by a pruned search and its distance computed with that same
/// expression.
///
/// The search (near O(n log n) for a team spread over an area; docs/simulator.md,
/// "Recorded sample"): a lower bound L from two farthest-point sweeps, then a k-d tree
/// of the positions searched pair of boxes by pair of boxes, a pair skipped when the
/// largest distance between its two boxes is below L by a relative margin of 1e-9
/// (far above the ~1e-15 relative rounding of a distance), so no skipped pair can
/// attain the maximum. Teams of at most 64 robots, of positions of different
/// sizes, with a non-finite coordinate or whose scale is outside [1e-100, 1e100] take
/// the loop over every pair.
double team_spread(const std::vector<Eigen::VectorXd>& q);

}  // namespace rendezvous
