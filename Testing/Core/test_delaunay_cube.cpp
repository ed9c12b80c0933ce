// The third tessellation of the linear cube: Delaunay (Qhull) of its corners and random
// interior points, written by Testing/Tools/delaunay_cube.py and converted to a snapshot
// (a ctest fixture; without it the test skips). A linear field is exact on it too, so
// the image must be the analytic one (acceptance: RMSE <= 1e-4).
#include "render_test_util.h"

#include <cstdlib>
#include <fstream>

TEST(Render, LinearCubeDelaunayIsAnalytic)
{
  const char* path = std::getenv("VFRAY_DELAUNAY_SNAPSHOT");
  if (!path || !std::ifstream(path).good())
    GTEST_SKIP() << "Delaunay cube snapshot not available (needs VTK, scipy and vfray-convert)";
  const vfray::Scene s = vfray::readSnapshot(path);
  ASSERT_GT(s.mesh.numTets(), 2000u);
  const std::vector<double> exact =
    vfray_test::analyticCube(s, [](const glm::dvec3& p) { return p.x + 2.0 * p.y + 3.0 * p.z; });
  const vfray::Image img = vfray_test::renderLibrary(s);
  vfray_test::expectSaneAgainst(exact, img);
  const vfref::ImageError e = vfref::compare(exact, vfray_test::flat(img));
  std::printf("linear cube, Delaunay (%zu tets): RMSE %.3g max %.3g\n", s.mesh.numTets(), e.rmseRGBA, e.maxRGBA);
  EXPECT_LT(e.rmseRGBA, 1e-4);
  EXPECT_LT(e.maxRGBA, 1e-3);
}
