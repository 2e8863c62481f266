#include "lane_kernel.hpp"

namespace rendezvous::fast {

bool lane_kernel_fits(ModelKind kind, int robots, int edges) {
  return robots >= 1 && robots <= kLanes && edges <= kLaneMaxEdges &&
         2 * num_dofs(kind) + 2 <= kLaneStates;
}

void lane_step(const LaneGraph& g, const LaneParams& p, LaneTeam* teams, int count, int cur,
               double h, bool baseline) {
  static const bool avx512 = __builtin_cpu_supports("avx512f");
  if (avx512 && !baseline) lane_isa_avx512::lane_step(g, p, teams, count, cur, h);
  else lane_isa_base::lane_step(g, p, teams, count, cur, h);
}

}  // namespace rendezvous::fast
