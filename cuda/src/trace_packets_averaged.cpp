// The OpenMP backend's packets in Averaged mode (packet_tracer.h).
#include "packet_tracer.h"

namespace vfray::packets
{
template TraceCounts tracePackets<IntegrationMode::Averaged>(
  const FrameParams&, const uint32_t*, Entry*, glm::vec4*, float*, int);
} // namespace vfray::packets
