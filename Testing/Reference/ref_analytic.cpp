#include "ref_analytic.h"

#include "ref_camera.h"
#include "ref_quadrature.h"

#include <algorithm>
#include <cmath>

namespace vfref
{

std::vector<double> analyticCube(const vfray::Scene& s, double (*field)(const glm::dvec3&))
{
  const RayCamera cam = RayCamera::fromDesc(s.camera);
  const TransferEval tf(s.tf);
  std::vector<double> img(4 * std::size_t(cam.width) * cam.height, 0.0);
  for (int j = 0; j < cam.height; ++j)
    for (int i = 0; i < cam.width; ++i)
    {
      Vec3 o, d;
      cam.ray(i, j, o, d);
      double t0 = 0.0, t1 = 1e300;
      bool hit = true;
      for (int k = 0; k < 3 && hit; ++k)
      {
        const double ok = k == 0 ? o.x : k == 1 ? o.y : o.z, dk = k == 0 ? d.x : k == 1 ? d.y : d.z;
        if (dk == 0.0)
          hit = ok >= 0.0 && ok <= 1.0;
        else
        {
          double a = (0.0 - ok) / dk, b = (1.0 - ok) / dk;
          if (a > b)
            std::swap(a, b);
          t0 = std::max(t0, a);
          t1 = std::min(t1, b);
        }
      }
      if (!hit || !(t1 > t0))
        continue;
      auto at = [&](double t) { return glm::dvec3(o.x + t * d.x, o.y + t * d.y, o.z + t * d.z); };
      RayAccum acc;
      integrateStretch(tf, field(at(t0)), field(at(t1)), t1 - t0, 1e-12, acc);
      const std::size_t p = 4 * (std::size_t(j) * cam.width + i);
      for (int k = 0; k < 3; ++k)
        img[p + k] = acc.rgb[k];
      img[p + 3] = -std::expm1(-acc.depth);
    }
  return img;
}

} // namespace vfref
