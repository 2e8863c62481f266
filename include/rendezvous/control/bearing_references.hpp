#pragma once

#include <span>
#include <string_view>

#include <Eigen/Dense>

#include "rendezvous/control/neighbour_measurement.hpp"
#include "rendezvous/model/robot_structure.hpp"

namespace rendezvous {

/// The references of (5) that robot i derives from its own state and its
/// measurements alone (Problem 1): every law of the paper's family starts here.
struct BearingReferences {
  Eigen::VectorXd qd_r;     ///< (5): sum_j a_ij g_ij
  Eigen::VectorXd qdd_r;    ///< sum_j a_ij gd_ij (NOTES item 3)
  Eigen::VectorXd s;        ///< (5): s = qd - qd_r
  int active_bearings = 0;  ///< number of non-zero g_ij
};

/// Computes BearingReferences after checking the measurements and theta_hat.
/// Throws InvalidArgument whose message starts with `label` and names the
/// neighbour and the field (e.g. "<label>: neighbour 0 bearing must have 2 entries, got g: 3").
BearingReferences bearing_references(const RobotStructure& structure,
                                     const Eigen::Ref<const Eigen::VectorXd>& own_state,
                                     std::span<const NeighbourMeasurement> neighbours,
                                     const Eigen::Ref<const Eigen::VectorXd>& theta_hat,
                                     std::string_view label);

/// bearing_references() into `out`, whose vectors keep their storage between calls (no
/// allocation once they have num_dofs() entries): the one evaluation of these formulas,
/// which bearing_references() calls. Throws as it does.
void bearing_references_into(const RobotStructure& structure,
                             const Eigen::Ref<const Eigen::VectorXd>& own_state,
                             std::span<const NeighbourMeasurement> neighbours,
                             const Eigen::Ref<const Eigen::VectorXd>& theta_hat, std::string_view label,
                             BearingReferences& out);

}  // namespace rendezvous
