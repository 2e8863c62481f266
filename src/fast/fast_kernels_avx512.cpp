// The general kernels for AVX-512F, compiled with -mavx512f -mfma (see CMakeLists.txt):
// the node pass runs 8 robots per vector (RDV_NODE_WIDTH), the edges 4 as in the
// x86-64-v3 build. Only called when the processor reports avx512f and
// RENDEZVOUS_MAX_ISA allows it (Soa::isa). Empty where the compiler has no such
// target (RENDEZVOUS_FAST_AVX512 unset).
#if defined(RENDEZVOUS_FAST_AVX512)
#define RDV_KERNEL_NS kernel_isa_avx512
#define RDV_NODE_WIDTH 8
#include "fast_kernels_impl.hpp"
#endif
