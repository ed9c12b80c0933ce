// The 8-bit image of a frame (ImageFormat::Rgba8), made from its float image by the same
// code on the host and on the device, so both backends give the same bytes for the same
// floats.
#pragma once

#include "vfray/config.h"

#include <glm/glm.hpp>

#include <cstdint>

namespace vfray
{

/// One channel in 8 bits: x clamped to [0, 1] (NaN to 0), times 255, rounded to
/// nearest. In double, where 255 x and the half added are exact for every float x, so
/// the byte is the nearest to the exact value (the one tie, x = 0.5, rounds up) and no
/// contraction into a multiply-add can change it.
VFRAY_HD inline std::uint8_t toUnorm8(float x)
{
  const double c = x > 0.0f ? (x < 1.0f ? double(x) : 1.0) : 0.0;
  return std::uint8_t(c * 255.0 + 0.5);
}

/// A premultiplied RGBA pixel as the 4 bytes R, G, B, A, in memory order.
VFRAY_HD inline void toRgba8(const glm::vec4& c, std::uint8_t* out)
{
  out[0] = toUnorm8(c.x);
  out[1] = toUnorm8(c.y);
  out[2] = toUnorm8(c.z);
  out[3] = toUnorm8(c.w);
}

} // namespace vfray
