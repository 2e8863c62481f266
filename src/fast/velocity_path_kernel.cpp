#include "velocity_path_kernel.hpp"

#include "isa.hpp"

namespace rendezvous::fast {

// Both builds' entry points (velocity_path_kernel_base.cpp, _v3.cpp).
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
#undef RDV_DECLARE_VELOCITY_KERNELS

namespace {
/// x86-64-v3 when the processor has it and RENDEZVOUS_MAX_ISA allows it.
bool use_v3() {
#if defined(RENDEZVOUS_FAST_V3)
  static const bool v3 = isa_supported() >= 1;
  return v3;
#else
  return false;
#endif
}
}  // namespace

#if defined(RENDEZVOUS_FAST_V3)
#define RDV_PICK(fn, ...) \
  (use_v3() ? velocity_isa_v3::fn(__VA_ARGS__) : velocity_isa_base::fn(__VA_ARGS__))
#else
#define RDV_PICK(fn, ...) velocity_isa_base::fn(__VA_ARGS__)
#endif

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

}  // namespace rendezvous::fast
