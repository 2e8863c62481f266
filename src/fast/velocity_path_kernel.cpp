#include "velocity_path_kernel.hpp"

namespace rendezvous::fast {

// Every build's entry points (velocity_path_kernel_base.cpp, _v3.cpp, _avx512.cpp).
#define RDV_DECLARE_VELOCITY_KERNELS(NS)                                     \
  namespace NS {                                                             \
  void velocity_kinematics(const VelocityArrays& s, int b, int e);           \
  void velocity_command(const VelocityArrays& s, int b, int e, double dt);   \
  void velocity_apply_exact(const VelocityArrays& s, int b, int e);          \
  void velocity_plant_step(const VelocityArrays& s, int b, int e, double h); \
  }
RDV_DECLARE_VELOCITY_KERNELS(velocity_isa_base)
#if defined(RENDEZVOUS_FAST_V3)
RDV_DECLARE_VELOCITY_KERNELS(velocity_isa_v3)
#endif
#if defined(RENDEZVOUS_FAST_AVX512)
RDV_DECLARE_VELOCITY_KERNELS(velocity_isa_avx512)
#endif
#undef RDV_DECLARE_VELOCITY_KERNELS

// VelocityArrays::isa, resolved by the caller (lane_isa_resolve): 2 exists only with
// RENDEZVOUS_FAST_AVX512, 1 only with RENDEZVOUS_FAST_V3.
#if defined(RENDEZVOUS_FAST_AVX512)
#define RDV_PICK_AVX512(fn, ...) \
  case 2:                        \
    return velocity_isa_avx512::fn(__VA_ARGS__);
#else
#define RDV_PICK_AVX512(fn, ...)
#endif
#if defined(RENDEZVOUS_FAST_V3)
#define RDV_PICK_V3(fn, ...) \
  case 1:                    \
    return velocity_isa_v3::fn(__VA_ARGS__);
#else
#define RDV_PICK_V3(fn, ...)
#endif
#define RDV_PICK(fn, ...)                               \
  switch (s.isa) {                                      \
    RDV_PICK_AVX512(fn, __VA_ARGS__)                    \
    RDV_PICK_V3(fn, __VA_ARGS__)                        \
    default: return velocity_isa_base::fn(__VA_ARGS__); \
  }

void velocity_kinematics(const VelocityArrays& s, int b, int e) {
  RDV_PICK(velocity_kinematics, s, b, e);
}
void velocity_command(const VelocityArrays& s, int b, int e, double dt) {
  RDV_PICK(velocity_command, s, b, e, dt);
}
void velocity_apply_exact(const VelocityArrays& s, int b, int e) {
  RDV_PICK(velocity_apply_exact, s, b, e);
}
void velocity_plant_step(const VelocityArrays& s, int b, int e, double h) {
  RDV_PICK(velocity_plant_step, s, b, e, h);
}
#undef RDV_PICK
#undef RDV_PICK_V3
#undef RDV_PICK_AVX512

}  // namespace rendezvous::fast
