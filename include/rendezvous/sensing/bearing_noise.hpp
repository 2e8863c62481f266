#pragma once

#include <cstdint>
#include <random>

#include <Eigen/Dense>

namespace rendezvous {

/// mix64: the splitmix64 finaliser, the seed mixer of the realism streams.
/// derive_seed chains it so that
/// every (scenario seed, stream kind, robot, neighbour slot) gets its own stream,
/// independent of the order in which streams are created.
std::uint64_t mix64(std::uint64_t z);
std::uint64_t derive_seed(std::uint64_t base, std::uint64_t a, std::uint64_t b = 0, std::uint64_t c = 0);

/// One deterministic random stream: std::mt19937_64 with the project's own
/// uniform and normal draws (53-bit uniform, Box-Muller), so equal seeds give equal
/// numbers on every standard library (std::normal_distribution does not).
class NoiseStream {
 public:
  explicit NoiseStream(std::uint64_t seed = 0) : rng_(seed) {}

  /// Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }
  /// Standard normal N(0, 1) by Box-Muller (both values of a pair are used).
  double normal();

 private:
  std::mt19937_64 rng_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// Angular perturbation of a unit bearing on S^{d-1}: draw w ~ N(0, sigma^2 I_d),
/// project it onto the tangent space at g, and move along the great circle by the
/// exponential map g' = cos|w_t| g + sin|w_t| w_t/|w_t|. The result is unit length
/// (to rounding). In 2-D the angle between g and g' is N(0, sigma^2) exactly (a
/// rotation by a normal angle); in d dimensions each of the d-1 tangent
/// directions gets std sigma. sigma = 0 or g = 0 (no bearing) returns g
/// unchanged, bit for bit, and draws nothing.
Eigen::VectorXd perturb_bearing(const Eigen::Ref<const Eigen::VectorXd>& g, double sigma_rad,
                                NoiseStream& stream);

/// Rotates a bearing by `angle` [rad] in the plane of its first two components:
/// a camera mounted with a heading misalignment (2-D: a plain rotation; 3-D: about
/// the vertical axis). angle = 0 returns g unchanged.
Eigen::VectorXd rotate_bearing(const Eigen::Ref<const Eigen::VectorXd>& g, double angle);

}  // namespace rendezvous
