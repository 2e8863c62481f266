// The velocity path kernels for baseline x86-64 (see velocity_path_kernel_impl.hpp).
#define RDV_KERNEL_NS velocity_isa_base
#define RDV_KERNEL_WIDTH 4
#include "velocity_path_kernel_impl.hpp"
