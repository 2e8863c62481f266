#pragma once

#include <Eigen/Dense>

namespace rendezvous {

/// Everything robot i may know about one neighbour j (Problem 1, Remark 1):
/// the edge weight a_ij, the measured bearing g_ij and the measured bearing rate
/// gd_ij. There is deliberately no field for the neighbour's position, the
/// relative displacement or the distance: the controller cannot receive them.
struct NeighbourMeasurement {
  double a_ij = 0.0;
  Eigen::VectorXd g_ij;
  Eigen::VectorXd gd_ij;
};

}  // namespace rendezvous
