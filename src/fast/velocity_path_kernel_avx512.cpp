// The velocity path kernels for AVX-512F (8 doubles per vector), compiled with
// -mavx512f -mfma (see CMakeLists.txt); only called when the processor reports
// avx512f. Empty where the compiler has no such target (RENDEZVOUS_FAST_AVX512 unset).
#if defined(RENDEZVOUS_FAST_AVX512)
#define RDV_KERNEL_NS velocity_isa_avx512
#define RDV_KERNEL_WIDTH 8
#include "velocity_path_kernel_impl.hpp"
#endif
