#include "isa.hpp"
#include "lane_kernel.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>

#include "rendezvous/error.hpp"

namespace rendezvous::fast {

bool lane_kernel_fits(ModelKind kind, int robots, int edges) {
  return kind != ModelKind::kTwoLinkArm && kind != ModelKind::kUnderwater && robots >= 1 &&
         robots <= kLanes && edges <= kLaneMaxEdges && 2 * num_dofs(kind) + 2 <= kLaneStates;
}

namespace {

/// RENDEZVOUS_MAX_ISA, parsed once: the best build the process may use (0, 1, 2), or
/// -1 for a value that is none of the names.
int isa_cap() {
  static const int cap = [] {
    const char* env = std::getenv("RENDEZVOUS_MAX_ISA");
    if (env == nullptr || *env == '\0') return 2;
    const std::string v = env;
    if (v == "baseline") return 0;
    if (v == "x86-64-v3") return 1;
    if (v == "avx512") return 2;
    return -1;
  }();
  return cap;
}

}  // namespace

int isa_supported() {
  static const int best = [] {
    // The best build compiled in (CMakeLists.txt), then the best the processor runs.
    int built = 0, cpu = 0;
#if defined(RENDEZVOUS_FAST_V3)
    built = 1;
#if defined(RENDEZVOUS_FAST_AVX512)
    built = 2;
#endif
    const bool v3 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    cpu = v3 && __builtin_cpu_supports("avx512f") ? 2 : v3 ? 1 : 0;
#endif
    return std::min({built, cpu, std::max(isa_cap(), 0)});
  }();
  return best;
}

int lane_isa_resolve(int isa) {
  require(isa_cap() >= 0, "fast: RENDEZVOUS_MAX_ISA must be baseline, x86-64-v3 or avx512, got '",
          std::getenv("RENDEZVOUS_MAX_ISA"), "'");
  const bool v3 = isa_supported() >= 1, avx512 = isa_supported() >= 2;
  if (isa < 0) return isa_supported();
  require(isa <= 2, "fast: lane_isa must be -1, 0, 1 or 2, got ", isa);
  require(isa != 1 || v3,
          "fast: lane_isa = 1 needs AVX2 and FMA, which this processor lacks (or RENDEZVOUS_MAX_ISA "
          "excludes, "
          "or this build has no x86-64-v3 kernel)");
  require(
      isa != 2 || avx512,
      "fast: lane_isa = 2 needs AVX-512F, which this processor lacks (or RENDEZVOUS_MAX_ISA excludes, "
      "or this build has no AVX-512 kernel)");
  return isa;
}

int lane_step(const LaneGraph& g, const LaneParams& p, LaneTeam* teams, int count, int cur, double h,
              int steps, double h_last, int isa, LaneKeep* keep) {
  isa = isa < 0 ? lane_isa_resolve(isa) : isa;
  if (keep != nullptr && keep->isa != isa) {  // Blocks of another width: back, then anew
    lane_sync(g, p, *keep);
    keep->live = keep->dirty = false;
    keep->isa = isa;
  }
  switch (isa) {
#if defined(RENDEZVOUS_FAST_AVX512)
    case 2: return lane_isa_avx512::lane_step(g, p, teams, count, cur, h, steps, h_last, keep);
#endif
#if defined(RENDEZVOUS_FAST_V3)
    case 1: return lane_isa_v3::lane_step(g, p, teams, count, cur, h, steps, h_last, keep);
#endif
    default: return lane_isa_base::lane_step(g, p, teams, count, cur, h, steps, h_last, keep);
  }
}

LaneKeep::~LaneKeep() {
  if (mem != nullptr) ::operator delete (mem, std::align_val_t{64});
}

void* lane_keep_memory(LaneKeep& keep, std::size_t bytes) {
  if (keep.bytes < bytes) {
    if (keep.mem != nullptr) ::operator delete (keep.mem, std::align_val_t{64});
    keep.mem = nullptr;
    keep.bytes = 0;
    keep.mem = ::operator new (bytes, std::align_val_t{64});
    std::memset(keep.mem, 0, bytes);
    keep.bytes = bytes;
  }
  return keep.mem;
}

void lane_sync(const LaneGraph& g, const LaneParams& p, LaneKeep& keep) {
  if (!keep.live || !keep.dirty) return;
  keep.dirty = false;
  switch (keep.isa) {
#if defined(RENDEZVOUS_FAST_AVX512)
    case 2: return lane_isa_avx512::lane_sync(g, p, keep);
#endif
#if defined(RENDEZVOUS_FAST_V3)
    case 1: return lane_isa_v3::lane_sync(g, p, keep);
#endif
    default: return lane_isa_base::lane_sync(g, p, keep);
  }
}

}  // namespace rendezvous::fast
