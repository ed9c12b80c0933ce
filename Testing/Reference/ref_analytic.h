// Analytic images for scenes whose integral along a ray needs no mesh: a field linear on
// the unit cube is linear along every chord, so only the chord is clipped (no tets, no
// sorting) and integrated by the reference's quadrature.
#pragma once

#include "vfray/scene.h"

#include <vector>

namespace vfref
{

/// The premultiplied RGBA image (4 per pixel, row 0 at the bottom) of a field that is
/// linear on the unit cube [0,1]^3, seen through s.camera with s.tf; s.mesh is not read.
std::vector<double> analyticCube(const vfray::Scene& s, double (*field)(const glm::dvec3&));

} // namespace vfref
