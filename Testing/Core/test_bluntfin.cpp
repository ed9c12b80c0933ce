// Blunt Fin, the paper's own dataset: layout counts (paper Table 1) and the acceptance
// scene at 256x256 against the independent reference. The mesh comes as a snapshot that
// vfray-convert writes from ../shared/data/bluntfin (a ctest fixture); without it the
// tests skip.
#include "render_test_util.h"

#include <cstdlib>
#include <fstream>

namespace
{
const char* snapshotPath()
{
  const char* p = std::getenv("VFRAY_BLUNTFIN_SNAPSHOT");
  return p && std::ifstream(p).good() ? p : nullptr;
}
} // namespace

TEST(BluntFin, LayoutCounts)
{
  const char* path = snapshotPath();
  if (!path)
    GTEST_SKIP() << "Blunt Fin snapshot not available (needs VTK and ../shared/data/bluntfin)";
  const vfray::Scene s = vfray::readSnapshot(path);
  const vfray::Layout L = vfray::buildLayout(vfray::arraysOf(s.mesh));
  EXPECT_EQ(L.stats.numPoints, 40960u);
  EXPECT_EQ(L.stats.numTets, 187395u);
  EXPECT_EQ(L.stats.numFaces, 381548u);
  EXPECT_EQ(L.stats.numBoundaryFaces, 13516u);
  // Tets whose six-fold volume is exactly zero (in float and in double); the next
  // smallest are slivers of relative volume 1.7e-7, which are rendered.
  EXPECT_EQ(L.stats.numZeroVolume, 77u);
  std::printf("Blunt Fin: %.2f bytes/tet\n", L.bytesPerTet());
  // What the backends hold (Layout::bytes): 16 B a point, 12 B a tet of compact topology
  // (narrow records, no neighbour 2^15 tets away; with the zero-volume flags) and 16 B a
  // boundary face: 16.65 B a tet, the target's 20 with room; the paper's layout held 38.
  EXPECT_TRUE(L.compact.narrow);
  EXPECT_TRUE(L.compact.escapeSlots.empty());
  EXPECT_DOUBLE_EQ(L.bytesPerTet(), (16.0 * 40960 + 12.0 * 187395 + 16.0 * 13516) / 187395.0);
  EXPECT_LE(L.bytesPerTet(), 20.0);
}

// Acceptance scene: camera reset to the bounds, azimuth 30, elevation 20, view angle 30;
// density range; blue-green-red; opacity 0 -> 0.6; unit distance 0.5.
TEST(BluntFin, MatchesReferenceAt256)
{
  const char* path = snapshotPath();
  if (!path)
    GTEST_SKIP() << "Blunt Fin snapshot not available (needs VTK and ../shared/data/bluntfin)";
  const vfray::Scene s = vfray::readSnapshot(path);
  ASSERT_EQ(s.camera.width, 256);
  vfray::RenderStats stats;
  vfray_test::renderLibrary(s, {}, &stats);
  EXPECT_EQ(stats.truncatedRays, 0u);
  const vfref::ImageError e = vfray_test::compareWithReference(s);
  std::printf("Blunt Fin 256x256: RMSE(RGB) %.3g, max(RGB) %.3g\n", e.rmseRGB, e.maxRGB);
  // Acceptance asks for RMSE <= 2e-3 and max <= 0.05; float against double quadrature
  // measures ~4e-7 and ~6e-5, so these bounds leave room only for rounding.
  EXPECT_LT(e.rmseRGB, 1e-4);
  EXPECT_LT(e.maxRGB, 5e-3);
}
