// The general kernels for baseline x86-64 (see fast_kernels_impl.hpp).
#define RDV_KERNEL_NS kernel_isa_base
#include "fast_kernels_impl.hpp"
