#include "lane_kernel.hpp"

#include "rendezvous/error.hpp"

namespace rendezvous::fast {

bool lane_kernel_fits(ModelKind kind, int robots, int edges) {
  return robots >= 1 && robots <= kLanes && edges <= kLaneMaxEdges &&
         2 * num_dofs(kind) + 2 <= kLaneStates;
}

int lane_isa_resolve(int isa) {
  static const bool v3 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  static const bool avx512 = v3 && __builtin_cpu_supports("avx512f");
  if (isa < 0) return avx512 ? 2 : v3 ? 1 : 0;
  require(isa <= 2, "fast: lane_isa must be -1, 0, 1 or 2, got ", isa);
  require(isa != 1 || v3, "fast: lane_isa = 1 needs AVX2 and FMA, which this processor lacks");
  require(isa != 2 || avx512, "fast: lane_isa = 2 needs AVX-512F, which this processor lacks");
  return isa;
}

int lane_step(const LaneGraph& g, const LaneParams& p, LaneTeam* teams, int count, int cur,
              double h, int steps, int isa) {
  switch (isa < 0 ? lane_isa_resolve(isa) : isa) {
    case 2: return lane_isa_avx512::lane_step(g, p, teams, count, cur, h, steps);
    case 1: return lane_isa_v3::lane_step(g, p, teams, count, cur, h, steps);
    default: return lane_isa_base::lane_step(g, p, teams, count, cur, h, steps);
  }
}

}  // namespace rendezvous::fast
