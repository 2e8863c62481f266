#include "rendezvous/sensing/bearing_noise.hpp"

#include <cmath>
#include <numbers>

namespace rendezvous {

std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t derive_seed(std::uint64_t base, std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  std::uint64_t z = mix64(base);
  z = mix64(z ^ a);
  z = mix64(z ^ b);
  return mix64(z ^ c);
}

double NoiseStream::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  // Box-Muller; 1 - u is in (0, 1], so the log is finite.
  const double u1 = 1.0 - uniform();
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double a = 2.0 * std::numbers::pi * u2;
  spare_ = r * std::sin(a);
  has_spare_ = true;
  return r * std::cos(a);
}

Eigen::VectorXd perturb_bearing(const Eigen::Ref<const Eigen::VectorXd>& g, double sigma_rad,
                                NoiseStream& stream) {
  Eigen::VectorXd out = g;
  if (sigma_rad == 0.0 || g.squaredNorm() == 0.0) return out;
  const int d = static_cast<int>(g.size());
  Eigen::VectorXd w(d);
  for (int k = 0; k < d; ++k) w[k] = sigma_rad * stream.normal();
  w -= g * g.dot(w);  // tangent part at g
  const double a = w.norm();
  if (a == 0.0) return out;
  out = std::cos(a) * g + (std::sin(a) / a) * w;
  out /= out.norm();  // unit length to rounding
  return out;
}

Eigen::VectorXd rotate_bearing(const Eigen::Ref<const Eigen::VectorXd>& g, double angle) {
  Eigen::VectorXd out = g;
  if (angle == 0.0 || g.size() < 2) return out;
  const double c = std::cos(angle), s = std::sin(angle);
  out[0] = c * g[0] - s * g[1];
  out[1] = s * g[0] + c * g[1];
  return out;
}

}  // namespace rendezvous
