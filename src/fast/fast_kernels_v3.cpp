// The general kernels for x86-64-v3 (AVX2 and FMA), compiled with -mavx2 -mfma (see
// CMakeLists.txt); only called when the processor reports both.
#define RDV_KERNEL_NS kernel_isa_v3
#include "fast_kernels_impl.hpp"
