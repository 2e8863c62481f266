// The lane kernel for baseline x86-64 (see lane_kernel.hpp).
#define RDV_LANE_NS lane_isa_base
#include "lane_kernel_impl.hpp"
