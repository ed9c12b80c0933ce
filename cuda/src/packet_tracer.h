// The packet tracer of trace_packets.h for each instruction set, and the threads that run
// it: included only by the files that instantiate trace_packets.h's tracePackets, one a
// row of kIntegrationModes (trace_packets_<mode>.cpp), so the build compiles them in
// parallel.
#pragma once

#include "trace_packets.h"
#include "vfray/frame.h"
#include "vfray/frame_params.h"

#include <atomic>
#include <cstdint>
#include <cstring>

// Vectors of 8 floats are two SSE registers on a baseline x86-64, whose ABI for passing
// them by value differs from AVX's; every function here is inlined, none is exported.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

// Four lanes on the baseline instruction set (SSE2 on x86-64).
#define VFRAY_PACKET_ISA baseline
#define VFRAY_PACKET_LANES 4
#include "trace_packet_lanes.h"
#undef VFRAY_PACKET_ISA
#undef VFRAY_PACKET_LANES

// Eight lanes with AVX2 on x86-64 where GCC builds it, chosen at run time where the CPU
// has it. Only the packet tracer is compiled for AVX2 (no FMA: nothing is contracted);
// what it calls of the headers is either inlined into it or the baseline code.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define VFRAY_PACKETS_AVX2 1
#pragma GCC push_options
#pragma GCC target("avx2")
#define VFRAY_PACKET_ISA avx2
#define VFRAY_PACKET_LANES 8
#include "trace_packet_lanes.h"
#undef VFRAY_PACKET_ISA
#undef VFRAY_PACKET_LANES
#pragma GCC pop_options
#endif

#pragma GCC diagnostic pop

namespace vfray
{
namespace packets
{

/// Whether this CPU runs the AVX2 packets.
inline bool hasAvx2()
{
#if defined(VFRAY_PACKETS_AVX2)
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
#else
  return false;
#endif
}

/// Every pixel of the frame in packets on `threads` threads, rows taken in turn, in
/// FrameSpec S.
template <class S>
TraceCounts tracePacketsIn(
  const FrameParams& F, const uint32_t* offsets, Entry* entries, glm::vec4* rgba, float* depth, int threads)
{
  std::atomic<int> nextRow{ 0 };
  std::size_t hit = 0, steps = 0, truncated = 0;
  const bool wide = hasAvx2();
#pragma omp parallel num_threads(threads) reduction(+ : hit, steps, truncated)
  {
    TraceCounts c;
#if defined(VFRAY_PACKETS_AVX2)
    if (wide)
      c = avx2::PacketTracer<S>(F, offsets, entries, rgba, depth, nextRow).run();
    else
#endif
      c = baseline::PacketTracer<S>(F, offsets, entries, rgba, depth, nextRow).run();
    hit += c.raysHit;
    steps += c.tetSteps;
    truncated += c.truncatedRays;
  }
  (void)wide;
  return { hit, steps, truncated };
}

template <IntegrationMode M>
TraceCounts tracePackets(
  const FrameParams& F, const uint32_t* offsets, Entry* entries, glm::vec4* rgba, float* depth, int threads)
{
  TraceCounts c;
  withFrameSpec<M>(frameFeatures(F), F.specialise,
    [&](auto spec) { c = tracePacketsIn<decltype(spec)>(F, offsets, entries, rgba, depth, threads); });
  return c;
}

} // namespace packets
} // namespace vfray
