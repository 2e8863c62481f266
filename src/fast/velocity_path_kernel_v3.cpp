// The velocity path kernels for x86-64-v3 (AVX2 and FMA), compiled with -mavx2 -mfma
// (see CMakeLists.txt); only called when the processor reports both. Empty where the
// compiler has no such target (RENDEZVOUS_FAST_V3 unset).
#if defined(RENDEZVOUS_FAST_V3)
#define RDV_KERNEL_NS velocity_isa_v3
#define RDV_KERNEL_WIDTH 4
#include "velocity_path_kernel_impl.hpp"
#endif
