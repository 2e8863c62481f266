#pragma once

namespace rendezvous {

/// The optimised engine's kernels (src/fast), one per model family: what a model
/// declares it runs on (RobotModel::kernel_spec). A model with no kernel runs on the
/// reference Simulator only.
enum class KernelKind {
  kUnicycle,    ///< Section IV: x = [x_o, y_o, phi, v, omega], theta = [m, I/l^2]
  kPointMass2,  ///< planar point mass: x = [q; qd] in R^2, theta = [m] or [m, b]
  kPointMass3,  ///< spatial point mass: x = [q; qd] in R^3, theta = [m] or [m, b]
  kTwoLinkArm,  ///< model/two_link_arm.hpp: x = [q1, q2, qd1, qd2], theta = [t1, ..., t5]
  kUnderwater,  ///< model/underwater_vehicle.hpp: x = [q; qd] in R^3, theta (10 entries)
};

/// What a model's kernel reads from it besides its state and its true theta(): the
/// closed-form parameters of the unicycle and point-mass kernels, and the one known
/// constant that every robot of a team must share (the kernels take it once per run).
struct KernelSpec {
  KernelKind kind = KernelKind::kUnicycle;
  double mass = 0.0;         ///< m (unicycle (10), point mass); 0 where unused
  double inertia = 0.0;      ///< I (unicycle (10)); also the velocity path's virtual inertia
  double head_offset = 0.0;  ///< l (unicycle (11))
  double drag = 0.0;         ///< b (point mass)
  double gravity = 0.0;      ///< g (point mass, two-link arm): one value per team
};

}  // namespace rendezvous
