#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "rendezvous/error.hpp"
#include "rendezvous/safety/lidar.hpp"
#include "rendezvous/safety/qp2.hpp"
#include "rendezvous/safety/safety_filter.hpp"
#include "rendezvous/vehicle/velocity_tracking_unicycle.hpp"
#include "test_util.hpp"

namespace rendezvous {
namespace {

using rendezvous::testing::throws_with;
constexpr double kPi = std::numbers::pi;

/// An LDS-01 scan with the given (beam, range) returns and nothing elsewhere.
LaserScan scan_with(const std::vector<std::pair<int, float>>& returns) {
  LaserScan scan = LidarModel(LidarModel::lds01()).empty_scan();
  for (const auto& [beam, range] : returns) scan.ranges[static_cast<std::size_t>(beam)] = range;
  return scan;
}

TEST(SafetyFilter, LeavesTheCommandAloneFarFromEverything) {
  const SafetyFilter filter({});
  const LidarModel lidar(LidarModel::lds01());
  const std::vector<Disc> discs = {{{2.5, 0.3}, 0.11}, {{-1.0, 2.0}, 0.11}};
  const auto result = filter.filter(lidar.scan({}, discs), Eigen::Vector2d(0.2, 1.5));
  EXPECT_EQ(result.command, Eigen::Vector2d(0.2, 1.5));
  EXPECT_FALSE(result.report.intervened);
  EXPECT_EQ(result.report.correction, 0.0);
  // 2.2 m away and more: no barrier can bind within the limits, so none is built, but
  // the nearest point still gives min_barrier: the disc at (-1, 2), seen from the head
  // point (0.1, 0), less rho (within 1 cm: the points lie on beams from the sensor).
  EXPECT_EQ(result.report.num_constraints, 0);
  const double rho =
      filter.parameters().body_radius + filter.parameters().head_offset + filter.parameters().margin;
  EXPECT_NEAR(result.report.min_barrier, std::hypot(-1.1, 2.0) - 0.11 - rho, 0.01);
  EXPECT_EQ(result.report.num_active, 0);
  EXPECT_FALSE(result.report.infeasible);
  // Nothing in view: no constraint; a command beyond the limits is only clamped.
  const auto empty = filter.filter(lidar.empty_scan(), Eigen::Vector2d(0.5, -4.0));
  EXPECT_EQ(empty.command, Eigen::Vector2d(0.22, -2.84));
  EXPECT_EQ(empty.report.num_constraints, 0);
  EXPECT_FALSE(empty.report.intervened);
  EXPECT_EQ(empty.report.min_barrier, std::numeric_limits<double>::infinity());
  // A non-finite command stops the robot.
  const auto nan = filter.filter(lidar.empty_scan(), Eigen::Vector2d(std::nan(""), 0.1));
  EXPECT_EQ(nan.command, Eigen::Vector2d::Zero());
  EXPECT_TRUE(nan.report.intervened);
}

TEST(SafetyFilter, OneObstacleAheadCapsTheSpeedAtAlphaTimesTheBarrier) {
  SafetyFilter::Parameters p;
  p.alpha = 2.0;
  const SafetyFilter filter(p);
  // One point 0.5 m ahead: h = (0.5 - l) - (R + l + margin) = 0.4 - 0.26 = 0.14; the
  // constraint is v <= alpha h = 0.28 on the head point's forward speed.
  const double rho = p.body_radius + p.head_offset + p.margin;
  const double h = (0.5 - p.head_offset) - rho;
  const auto result = filter.filter(scan_with({{0, 0.5f}}), Eigen::Vector2d(0.22, 0.7));
  EXPECT_FALSE(result.report.intervened);  // 0.22 < 0.28: inactive
  EXPECT_NEAR(result.report.min_barrier, h, 1e-7);
  // Closer: 0.35 m ahead, h = -0.01 + ... v <= alpha h.
  const double h2 = (0.35 - p.head_offset) - rho;
  const auto close = filter.filter(scan_with({{0, 0.35f}}), Eigen::Vector2d(0.2, 0.7));
  ASSERT_TRUE(close.report.intervened);
  EXPECT_EQ(close.report.num_active, 1);
  EXPECT_NEAR(close.command[0], p.alpha * h2, 1e-7);  // KKT: the step is along n = (1, 0)
  EXPECT_NEAR(close.command[1], 0.7, 1e-12);          // omega untouched
  EXPECT_NEAR(close.report.correction, 0.2 - p.alpha * h2, 1e-7);
}

TEST(SafetyFilter, AnObliqueObstacleTurnsAsWellAsSlows) {
  SafetyFilter::Parameters p;
  const SafetyFilter filter(p);
  const double l = p.head_offset, rho = p.body_radius + l + p.margin;
  // A point at 0.38 m, 30 degrees to the left of the sensor (at the axle centre).
  const Eigen::Vector2d o = 0.38 * Eigen::Vector2d(std::cos(kPi / 6), std::sin(kPi / 6));
  const Eigen::Vector2d d = o - Eigen::Vector2d(l, 0.0);
  const Eigen::Vector2d n = d.normalized();
  const double b = p.alpha * (d.norm() - rho);
  const Eigen::Vector2d desired(0.22, l * 0.5);  // u = (v, l omega)
  ASSERT_GT(n.dot(desired), b);
  const Eigen::Vector2d u = desired - (n.dot(desired) - b) * n;  // KKT projection
  const auto result = filter.filter(scan_with({{30, 0.38f}}), Eigen::Vector2d(0.22, 0.5));
  EXPECT_NEAR(result.command[0], u[0], 1e-6);
  EXPECT_NEAR(result.command[1], u[1] / l, 1e-5);
  EXPECT_LT(result.command[1], 0.5);  // turns away to the right
  EXPECT_EQ(result.report.num_active, 1);
}

/// d/dt of the head point's distance to a fixed world point o, by a forward difference
/// of the unicycle kinematics (9) over a short step: independent of (12).
double distance_rate(const Eigen::Vector2d& o, double l, const Eigen::Vector2d& command) {
  const double dt = 1e-7;
  const Eigen::Vector2d p0(l, 0.0);
  const double phi = command[1] * dt;
  const Eigen::Vector2d c1(command[0] * dt, 0.0);  // Euler step of (9) from heading 0
  const Eigen::Vector2d p1 = c1 + l * Eigen::Vector2d(std::cos(phi), std::sin(phi));
  return ((o - p1).norm() - (o - p0).norm()) / dt;
}

TEST(SafetyFilter, RandomScansMatchAGridSearchOverCommands) {
  // Scans with a few returns, each alone in its 10-degree sector, so that every return
  // is one barrier. The oracle grids (v, omega) over the limits, keeps the commands
  // whose finite-difference barrier rates meet dh/dt >= -alpha h, and minimises
  // (dv)^2 + l^2 (domega)^2 (W of docs/safety.md).
  SafetyFilter::Parameters p;
  const SafetyFilter filter(p);
  const double l = p.head_offset, rho = p.body_radius + l + p.margin;
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> sector(0, 35), count(2, 6);
  std::uniform_real_distribution<double> range(0.18, 0.45), unit(-1.0, 1.0);
  int intervened = 0, infeasible = 0;
  for (int instance = 0; instance < 60; ++instance) {
    std::vector<std::pair<int, float>> returns;
    std::vector<Eigen::Vector2d> points;
    const int m = count(rng);
    std::vector<int> sectors;
    for (int k = 0; k < m; ++k) {
      const int s = sector(rng);
      if (std::find(sectors.begin(), sectors.end(), s) != sectors.end()) continue;
      sectors.push_back(s);
      // The sector is seen from the head point; put the return on the sector's
      // bisector from the head point to keep one return per sector.
      const double bisector = -kPi + (s + 0.5) * (2.0 * kPi / 36.0);
      const Eigen::Vector2d o =
          Eigen::Vector2d(l, 0.0) + range(rng) * Eigen::Vector2d(std::cos(bisector), std::sin(bisector));
      if (o.norm() < 0.13) continue;  // a reading below range_min is no measurement
      const int beam =
          static_cast<int>(std::lround(std::atan2(o.y(), o.x()) / (kPi / 180.0)) + 360) % 360;
      bool taken = false;
      for (const auto& r : returns) taken |= r.first == beam;
      if (taken) continue;
      const Eigen::Vector2d on_beam =
          o.norm() * Eigen::Vector2d(std::cos(beam * kPi / 180.0), std::sin(beam * kPi / 180.0));
      returns.push_back({beam, static_cast<float>(o.norm())});
      points.push_back(on_beam);
    }
    const Eigen::Vector2d command(0.22 * unit(rng), 2.84 * unit(rng));
    const auto result = filter.filter(scan_with(returns), command);
    ASSERT_EQ(result.report.num_constraints, static_cast<int>(points.size())) << "instance " << instance;
    // When infeasible, the oracle solves the documented relaxation (h_k -> max(h_k, 0)).
    const bool relaxed = result.report.infeasible;
    infeasible += relaxed;
    intervened += result.report.intervened;
    const auto ok = [&](const Eigen::Vector2d& c, double tol) {
      for (const Eigen::Vector2d& o : points) {
        double h = (o - Eigen::Vector2d(l, 0.0)).norm() - rho;
        if (relaxed) h = std::max(h, 0.0);
        if (distance_rate(o, l, c) < -p.alpha * h - tol) return false;
      }
      return true;
    };
    EXPECT_TRUE(ok(result.command, 1e-5)) << "instance " << instance;
    const auto cost = [&](const Eigen::Vector2d& c) {
      return (c[0] - command[0]) * (c[0] - command[0]) +
             l * l * (c[1] - command[1]) * (c[1] - command[1]);
    };
    double best = std::numeric_limits<double>::infinity();
    const int n = 161;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const Eigen::Vector2d c(0.22 * (2.0 * i / (n - 1) - 1.0), 2.84 * (2.0 * j / (n - 1) - 1.0));
        if (ok(c, -1e-5)) best = std::min(best, cost(c));  // strictly feasible grid points
      }
    EXPECT_LE(cost(result.command), best + 1e-6) << "instance " << instance;
  }
  std::printf("random scans: %d of 60 intervened, %d infeasible\n", intervened, infeasible);
  EXPECT_GT(intervened, 20);
  EXPECT_GT(infeasible, 2);
}

TEST(SafetyFilter, OdometryMovesAHeldScanIntoTheCurrentFrame) {
  const SafetyFilter filter({});
  // Scan at the origin: a point 1.0 m ahead. The robot has since driven 0.75 m forward
  // and turned 90 degrees left: the point is now 0.25 m to its right.
  const LaserScan scan = scan_with({{0, 1.0f}});
  const Pose2d then{0.0, 0.0, 0.0}, now{0.75, 0.0, kPi / 2.0};
  const Eigen::Vector2d command(0.1, -2.0);  // turning right, towards the point
  const auto held = filter.filter(scan, then, now, command);
  const auto fresh = filter.filter(scan_with({{270, 0.25f}}), command);
  EXPECT_TRUE(held.report.intervened);
  EXPECT_NEAR(held.command[0], fresh.command[0], 1e-6);
  EXPECT_NEAR(held.command[1], fresh.command[1], 1e-5);
  EXPECT_NEAR(held.report.min_barrier, fresh.report.min_barrier, 1e-6);
}

/// The filter's QP with every sector's barrier, however far (docs/safety.md, steps 2-6),
/// built here from the held points: the oracle of the reach cut-off below.
Eigen::Vector2d every_barrier_command(const SafetyFilter::Parameters& p,
                                      const std::vector<Eigen::Vector2d>& world, const Pose2d& pose,
                                      const Eigen::Vector2d& command, double* min_barrier,
                                      int* barriers) {
  const double l = p.head_offset, rho = p.body_radius + l + p.margin;
  const Eigen::Vector2d head = Eigen::Vector2d(pose.x, pose.y) +
                               l * Eigen::Vector2d(std::cos(pose.heading), std::sin(pose.heading));
  const Eigen::Matrix2d to_body = Eigen::Rotation2Dd(pose.heading).toRotationMatrix().transpose();
  std::vector<double> nearest(36, std::numeric_limits<double>::infinity());
  std::vector<Eigen::Vector2d> offset(36);
  *min_barrier = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector2d& w : world) {
    const Eigen::Vector2d o = to_body * (w - head);
    const int k = std::min(35, static_cast<int>((std::atan2(o.y(), o.x()) + kPi) / (2.0 * kPi) * 36.0));
    if (o.norm() < nearest[k]) nearest[k] = o.norm(), offset[k] = o;
    *min_barrier = std::min(*min_barrier, o.norm() - rho);
  }
  std::vector<HalfPlane> planes;
  for (int k = 0; k < 36; ++k)
    if (std::isfinite(nearest[k]))
      planes.push_back({offset[k] / nearest[k], p.alpha * (nearest[k] - rho)});
  *barriers = static_cast<int>(planes.size());
  const Eigen::Vector2d desired(command[0], l * command[1]);
  const Eigen::Vector2d box(p.limits.max_linear, l * p.limits.max_angular);
  Qp2Solution solution = solve_qp2(desired, planes, box, 1e-6);
  if (!solution.feasible) {
    for (HalfPlane& h : planes) h.b = std::max(h.b, 0.0);
    solution = solve_qp2(desired, planes, box, 1e-6);
  }
  return {solution.u[0], solution.u[1] / l};
}

TEST(SafetyFilter, HeldObstaclesMatchTheQpWithEveryBarrierFromAnyLaterPose) {
  // Random scenes of discs seen from a scan pose, filtered from a later pose: the
  // filter leaves out the barriers that cannot bind (points beyond reach); the oracle
  // keeps every sector's barrier. Same command, same min_barrier.
  SafetyFilter::Parameters p;
  const SafetyFilter filter(p);
  const LidarModel lidar(LidarModel::lds01());
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), spread(0.3, 2.0);
  int intervened = 0, left_out = 0;
  for (int instance = 0; instance < 300; ++instance) {
    const Pose2d then{unit(rng), unit(rng), kPi * unit(rng)};
    std::vector<Disc> discs;
    for (int k = 0; k < 4; ++k) {
      const double angle = kPi * unit(rng), r = spread(rng);
      discs.push_back({{then.x + r * std::cos(angle), then.y + r * std::sin(angle)}, 0.113});
    }
    const Pose2d now{then.x + 0.05 * unit(rng), then.y + 0.05 * unit(rng),
                     then.heading + 0.3 * unit(rng)};
    const Eigen::Vector2d command(0.22 * unit(rng), 2.84 * unit(rng));
    const SafetyFilter::Obstacles held = filter.obstacles(lidar.scan(then, discs), then);
    const auto result = filter.filter(held, now, command);
    double oracle_min_barrier = 0.0;
    int barriers = 0;
    const Eigen::Vector2d oracle =
        every_barrier_command(p, held.points, now, command, &oracle_min_barrier, &barriers);
    EXPECT_NEAR(result.command[0], oracle[0], 1e-9) << "instance " << instance;
    EXPECT_NEAR(result.command[1], oracle[1], 1e-8) << "instance " << instance;
    EXPECT_NEAR(result.report.min_barrier, oracle_min_barrier, 1e-12) << "instance " << instance;
    // The four-argument form is the same computation.
    const auto direct = filter.filter(lidar.scan(then, discs), then, now, command);
    EXPECT_EQ(direct.command, result.command);
    intervened += result.report.intervened;
    left_out += result.report.num_constraints < barriers;
  }
  std::printf("held scans: %d of 300 intervened, %d with barriers left out\n", intervened, left_out);
  EXPECT_GT(intervened, 30);
  EXPECT_GT(left_out, 30);
}

TEST(SafetyFilter, InsideTheMarginOnBothSidesItReportsInfeasibleAndDoesNotCloseIn) {
  SafetyFilter::Parameters p;
  const SafetyFilter filter(p);
  // Points 0.25 m ahead of and behind the head point: both barriers negative.
  const LaserScan scan = scan_with({{0, 0.35f}, {180, 0.15f}});
  const auto result = filter.filter(scan, Eigen::Vector2d(0.2, 1.0));
  EXPECT_TRUE(result.report.infeasible);
  EXPECT_LT(result.report.min_barrier, 0.0);
  EXPECT_NEAR(result.command[0], 0.0, 1e-6);  // neither forward nor back
  EXPECT_NEAR(result.command[1], 1.0, 1e-6);  // turning on the spot keeps both distances
}

TEST(SafetyFilter, BadParametersAreNamed) {
  SafetyFilter::Parameters p;
  p.margin = -0.01;
  EXPECT_TRUE(throws_with<InvalidArgument>([&] { SafetyFilter{p}; }, "margin must be >= 0, got -0.01"));
  p = {};
  p.head_offset = 0.0;
  EXPECT_TRUE(
      throws_with<InvalidArgument>([&] { SafetyFilter{p}; }, "head_offset must be non-zero, got 0"));
  p = {};
  p.body_radius = -0.1;
  EXPECT_TRUE(
      throws_with<InvalidArgument>([&] { SafetyFilter{p}; }, "body_radius must be > 0, got -0.1"));
}

/// Closed loop: robots on a circle driven straight at its centre, at the Burger's top
/// speed, scanned at 5 Hz by the LDS-01 model, filtered at 100 Hz, moved by a
/// zero-lag VelocityTrackingUnicycle with Euler steps. `reverse`: the robots face
/// outwards and back in (the protected disc's rear, where it is tight). Returns the
/// minimum body clearance.
double head_on_clearance(int robots, bool filtered, bool reverse, double margin, int* interventions) {
  const double radius = 0.11, dt = 0.01;
  SafetyFilter::Parameters fp;
  fp.body_radius = radius;
  fp.margin = margin;
  const SafetyFilter filter(fp);
  const LidarModel lidar(LidarModel::lds01());
  VelocityTrackingUnicycle::Parameters up;
  up.time_constant = 0.0;
  up.head_offset = fp.head_offset;
  const VelocityTrackingUnicycle unicycle(up);
  std::vector<Pose2d> pose(robots), scan_pose(robots);
  std::vector<LaserScan> scan(robots);
  for (int i = 0; i < robots; ++i) {
    const double a = 2.0 * kPi * i / robots;
    pose[i] = {1.2 * std::cos(a), 1.2 * std::sin(a), reverse ? a : a + kPi};
  }
  double clearance = std::numeric_limits<double>::infinity();
  *interventions = 0;
  for (int step = 0; step < 1000; ++step) {
    if (step % 20 == 0) {  // 5 Hz
      for (int i = 0; i < robots; ++i) {
        std::vector<Disc> others;
        for (int j = 0; j < robots; ++j)
          if (j != i) others.push_back({{pose[j].x, pose[j].y}, radius});
        scan[i] = lidar.scan(pose[i], others);
        scan_pose[i] = pose[i];
      }
    }
    std::vector<Pose2d> next = pose;
    for (int i = 0; i < robots; ++i) {
      Eigen::Vector2d command(reverse ? -0.22 : 0.22, 0.0);
      if (filtered) {
        const auto result = filter.filter(scan[i], scan_pose[i], pose[i], command);
        command = result.command;
        *interventions += result.report.intervened;
      }
      const Eigen::Vector2d eta = unicycle.exact_velocity(command);
      next[i] = {pose[i].x + dt * eta[0] * std::cos(pose[i].heading),
                 pose[i].y + dt * eta[0] * std::sin(pose[i].heading), pose[i].heading + dt * eta[1]};
    }
    pose = next;
    for (int i = 0; i < robots; ++i)
      for (int j = i + 1; j < robots; ++j)
        clearance =
            std::min(clearance, std::hypot(pose[i].x - pose[j].x, pose[i].y - pose[j].y) - 2.0 * radius);
  }
  return clearance;
}

TEST(SafetyFilter, HeadOnRobotsKeepTheMarginInClosedLoop) {
  int interventions = 0;
  for (bool reverse : {false, true}) {
    for (int robots : {2, 3, 5}) {
      EXPECT_LT(head_on_clearance(robots, false, reverse, 0.05, &interventions), 0.0)
          << robots << " robots collide unfiltered";
      const double clearance = head_on_clearance(robots, true, reverse, 0.05, &interventions);
      std::printf(
          "%d robots %s: minimum clearance %.6f m with the filter (margin 0.05), %d interventions\n",
          robots, reverse ? "reversing" : "head-on", clearance, interventions);
      EXPECT_GE(clearance, 0.05 - 1e-6) << robots << " robots";  // float ranges: ~1e-8 m
      EXPECT_GT(interventions, 0);
    }
  }
}

}  // namespace
}  // namespace rendezvous
