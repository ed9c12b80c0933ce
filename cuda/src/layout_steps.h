// Steps that buildLayout and gridLayout share, so that both give the same frame, bounds
// and scalar range for the same points.
#pragma once

#include "vfray/layout.h"

#include <cstddef>

namespace vfray
{

/// Axis-aligned bounds of n points of `stride` floats, xyz first.
void boundsOf(const float* p, std::size_t n, std::size_t stride, glm::dvec3& lo, glm::dvec3& hi);

/// With the points in the layout's frame: the frame's bounds, the world bounds and the
/// scalar range of the stats.
void setBoundsAndScalarRange(Layout& L);

} // namespace vfray
