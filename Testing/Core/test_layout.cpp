// The compact layout: counts on generated meshes, symmetric connectivity, orientation,
// and a clear error for each kind of bad input. Also the snapshot format (vfray/scene.h):
// point scalars as version 1, cell scalars as version 2, read back as written.
#include "vfray/camera.h"
#include "vfray/error.h"
#include "vfray/generate.h"
#include "vfray/layout.h"
#include "vfray/scene.h"
#include "vfray/transfer_function.h"

#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>

namespace
{
vfray::HostMesh grid(int n, vfray::HexSplit split)
{
  return vfray::structuredTets(n, n, n, split, vfray::unitCube, [](const glm::dvec3& p) { return p.x; });
}

void expectThrowWith(const vfray::HostMesh& m, const std::string& needle)
{
  try
  {
    vfray::buildLayout(vfray::arraysOf(m));
    ADD_FAILURE() << "no error; expected one mentioning '" << needle << "'";
  }
  catch (const vfray::Error& e)
  {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

double signedVolume(const vfray::Layout& L, int t)
{
  const glm::ivec4 v = L.tetList[t];
  const glm::dvec3 a(L.vertList[v.x]), b(L.vertList[v.y]), c(L.vertList[v.z]), d(L.vertList[v.w]);
  return glm::dot(b - a, glm::cross(c - a, d - a));
}
} // namespace

TEST(Layout, StructuredGridCounts)
{
  for (auto split : { vfray::HexSplit::Six, vfray::HexSplit::Five })
  {
    const int n = 3, per = split == vfray::HexSplit::Six ? 6 : 5;
    const vfray::Layout L = vfray::buildLayout(vfray::arraysOf(grid(n, split)));
    const std::size_t tets = std::size_t(per) * n * n * n, boundary = 12 * n * n;
    EXPECT_EQ(L.stats.numTets, tets);
    EXPECT_EQ(L.stats.numBoundaryFaces, boundary);
    EXPECT_EQ(L.stats.numFaces, (4 * tets + boundary) / 2);
    EXPECT_EQ(L.stats.numZeroVolume, 0u);
    EXPECT_EQ(L.extFaces.size(), boundary);
  }
}

TEST(Layout, ConnectivityIsSymmetricAndTetsPositive)
{
  const vfray::Layout L = vfray::buildLayout(vfray::arraysOf(vfray::refine8(grid(2, vfray::HexSplit::Five))));
  std::size_t boundary = 0;
  for (std::size_t t = 0; t < L.tetList.size(); ++t)
  {
    EXPECT_GT(signedVolume(L, int(t)), 0.0) << "tet " << t;
    for (int f = 0; f < 4; ++f)
    {
      const uint32_t nb = L.conTet[t][f];
      if (nb == vfray::kNoTet)
      {
        ++boundary;
        continue;
      }
      EXPECT_EQ(L.conTet[nb][vfray::faceAcross(L.tetList[t], f, L.tetList[nb])], t) << "tet " << t << " face " << f;
    }
  }
  EXPECT_EQ(boundary, L.extFaces.size());
}

// conTet and extFaces against an independent match of every face: each face's sorted
// ids keyed in a map, its tets in order, the boundary faces in the order of their keys.
// Meshes with no folded face but one: a refined grid, the shell, a flat tet that is
// reoriented, and a tet given twice, whose four shared faces are all folds and cut (a
// wrong face across would leave a side uncut).
TEST(Layout, ConTetIsEveryFaceMatched)
{
  std::vector<vfray::HostMesh> meshes = { vfray::refine8(grid(3, vfray::HexSplit::Five)), vfray::defaultSceneMesh(5) };
  // Built whole (points, scalars, tets, cell scalars): GCC 16 warns (-Wnonnull) on the
  // copy inside a vector's assignment from a list.
  const vfray::HostMesh flat{ { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.3f, 0.3f, 0 }, { 0, 1, 2, 3, 4 },
    { 0, 1, 2, 3, 4, 2, 1, 0 }, {} };
  meshes.push_back(flat);
  const vfray::HostMesh twice{ { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1 }, { 0, 1, 2, 3 }, { 0, 1, 2, 3, 3, 2, 1, 0 }, {} };
  {
    const vfray::Layout L = vfray::buildLayout(vfray::arraysOf(twice));
    EXPECT_EQ(L.stats.numFoldedFaces, 4u);
    EXPECT_EQ(L.conTet, decltype(L.conTet)(2, glm::uvec4(vfray::kNoTet)));
    std::vector<uint64_t> sides = L.extFaces;
    std::sort(sides.begin(), sides.end());
    EXPECT_EQ(sides, (std::vector<uint64_t>{ 0, 1, 2, 3, 4, 5, 6, 7 }));
  }
  for (const vfray::HostMesh& m : meshes)
  {
    const vfray::Layout L = vfray::buildLayout(vfray::arraysOf(m));
    ASSERT_EQ(L.stats.numFoldedFaces, 0u);
    std::map<std::array<int, 3>, std::vector<uint64_t>> faces; // tet << 2 | face
    for (std::size_t t = 0; t < L.tetList.size(); ++t)
      for (int f = 0; f < 4; ++f)
      {
        std::array<int, 3> key;
        for (int k = 0; k < 3; ++k)
          key[std::size_t(k)] = L.tetList[t][vfray::faceVertex(f, k)];
        std::sort(key.begin(), key.end());
        faces[key].push_back(uint64_t(t) << 2 | uint64_t(f));
      }
    decltype(L.conTet) conTet(L.tetList.size(), glm::uvec4(vfray::kNoTet));
    std::vector<uint64_t> ext;
    for (const auto& [key, sides] : faces)
    {
      ASSERT_LE(sides.size(), 2u);
      if (sides.size() == 1)
        ext.push_back(sides[0]);
      else
        for (int k = 0; k < 2; ++k)
        {
          const uint64_t mine = sides[std::size_t(k)], theirs = sides[std::size_t(1 - k)];
          conTet[std::size_t(mine >> 2)][int(mine & 3)] = uint32_t(theirs >> 2);
          // The face across, from the ids, is the one this match gave.
          ASSERT_EQ(vfray::faceAcross(L.tetList[mine >> 2], int(mine & 3), L.tetList[theirs >> 2]), int(theirs & 3));
        }
    }
    EXPECT_EQ(L.conTet, conTet);
    EXPECT_EQ(L.extFaces, ext);
    EXPECT_EQ(L.stats.numFaces, faces.size());
  }
}

// The folded faces cut are those whose two tets lie on one side of them, found here
// from the points: the two vertices off the face on the same side of its plane (the
// layout tells them from how its tets wind the face's ids).
TEST(Layout, FoldedFacesAreThoseWithBothTetsOnOneSide)
{
  for (vfray::HexSplit split : { vfray::HexSplit::Five, vfray::HexSplit::Six })
  {
    const vfray::HostMesh m =
      vfray::structuredTets(6, 6, 6, split, vfray::foldedCube, [](const glm::dvec3& p) { return p.x + p.y * p.z; });
    const vfray::Layout L = vfray::buildLayout(vfray::arraysOf(m));
    auto point = [&](int v) { return glm::dvec3(L.vertList[std::size_t(v)]); };
    std::map<std::array<int, 3>, std::vector<int>> faces; // the tets' vertices off the face
    for (const glm::ivec4& tv : L.tetList)
      for (int f = 0; f < 4; ++f)
      {
        std::array<int, 3> key;
        for (int k = 0; k < 3; ++k)
          key[std::size_t(k)] = vfray::component(tv, vfray::faceVertex(f, k));
        std::sort(key.begin(), key.end());
        faces[key].push_back(tv.x ^ tv.y ^ tv.z ^ tv.w ^ key[0] ^ key[1] ^ key[2]);
      }
    std::set<std::array<int, 3>> folds;
    for (const auto& [key, off] : faces)
    {
      if (off.size() != 2)
        continue;
      const glm::dvec3 a = point(key[0]), n = glm::cross(point(key[1]) - a, point(key[2]) - a);
      const double sd = glm::dot(n, point(off[0]) - a), se = glm::dot(n, point(off[1]) - a);
      if (sd != 0.0 && se != 0.0 && (sd > 0.0) == (se > 0.0))
        folds.insert(key);
    }
    // The faces the layout cut: both sides listed among the boundary faces.
    std::map<std::array<int, 3>, int> sides;
    for (const uint64_t ext : L.extFaces)
    {
      std::array<int, 3> key;
      for (int k = 0; k < 3; ++k)
        key[std::size_t(k)] = vfray::component(L.tetList[ext >> 2], vfray::faceVertex(int(ext & 3), k));
      std::sort(key.begin(), key.end());
      ++sides[key];
    }
    std::set<std::array<int, 3>> cut;
    for (const auto& [key, count] : sides)
      if (count == 2)
        cut.insert(key);
    EXPECT_GT(folds.size(), 10u);
    EXPECT_EQ(cut, folds);
    EXPECT_EQ(L.stats.numFoldedFaces, folds.size());
  }
}

// faceAcross, which conTet's users take the neighbour's face from, on tets of every
// orientation (each order of the ids of a tet and of its neighbour), on a neighbour
// that is the same cell (duplicated: the same four ids, in any order), and on ids near
// 2^31, the largest a layout holds.
TEST(Layout, FaceAcrossByIds)
{
  const int big = std::numeric_limits<int32_t>::max() - 1;
  const std::array<int, 5> ids = { 7, big, 3, big - 5, 1 << 30 }; // the tet's four, and the neighbour's fourth
  std::array<int, 4> order = { 0, 1, 2, 3 };
  auto faceIds = [](const glm::ivec4& tv, int f) {
    std::array<int, 3> k = { tv[vfray::faceVertex(f, 0)], tv[vfray::faceVertex(f, 1)], tv[vfray::faceVertex(f, 2)] };
    std::sort(k.begin(), k.end());
    return k;
  };
  std::size_t checked = 0;
  do
  {
    const glm::ivec4 tv(ids[order[0]], ids[order[1]], ids[order[2]], ids[order[3]]);
    for (int f = 0; f < 4; ++f)
    {
      EXPECT_EQ(vfray::faceWithout(tv, vfray::component(tv, (f + 3) & 3)), f);
      // The neighbour: the face's three ids and another, or the tet's own fourth (a
      // duplicated cell), in every order.
      for (const int fourth : { ids[4], vfray::component(tv, (f + 3) & 3) })
      {
        const std::array<int, 3> shared = faceIds(tv, f);
        std::array<int, 4> nbIds = { shared[0], shared[1], shared[2], fourth };
        std::sort(nbIds.begin(), nbIds.end());
        do
        {
          const glm::ivec4 nb(nbIds[0], nbIds[1], nbIds[2], nbIds[3]);
          const int g = vfray::faceAcross(tv, f, nb);
          ASSERT_GE(g, 0);
          ASSERT_LT(g, 4);
          ASSERT_EQ(faceIds(nb, g), shared)
            << "face " << f << " of (" << tv.x << ", " << tv.y << ", " << tv.z << ", " << tv.w << ") across to ("
            << nb.x << ", " << nb.y << ", " << nb.z << ", " << nb.w << ")";
          ++checked;
        } while (std::next_permutation(nbIds.begin(), nbIds.end()));
      }
    }
  } while (std::next_permutation(order.begin(), order.end()));
  EXPECT_EQ(checked, 24u * 4u * 2u * 24u);
}

TEST(Layout, RefineSplitsEveryTetIntoEight)
{
  const vfray::HostMesh base = grid(2, vfray::HexSplit::Six);
  const vfray::Layout a = vfray::buildLayout(vfray::arraysOf(base));
  const vfray::Layout b = vfray::buildLayout(vfray::arraysOf(vfray::refine8(base)));
  EXPECT_EQ(b.stats.numTets, 8 * a.stats.numTets);
  EXPECT_EQ(b.stats.numBoundaryFaces, 4 * a.stats.numBoundaryFaces);
  // One new point per edge; a ball has V - E + F - T = 1.
  const std::size_t edges = a.stats.numPoints + a.stats.numFaces - a.stats.numTets - 1;
  EXPECT_EQ(b.stats.numPoints, a.stats.numPoints + edges);
}

TEST(Layout, InvertedTetsAreReoriented)
{
  vfray::HostMesh m = grid(2, vfray::HexSplit::Six);
  const std::size_t before = vfray::buildLayout(vfray::arraysOf(m)).stats.numReoriented;
  for (std::size_t t = 0; t < m.numTets(); ++t)
    std::swap(m.tets[4 * t], m.tets[4 * t + 1]);
  const vfray::Layout L = vfray::buildLayout(vfray::arraysOf(m));
  EXPECT_EQ(L.stats.numReoriented, m.numTets() - before);
  for (std::size_t t = 0; t < L.tetList.size(); ++t)
    EXPECT_GT(signedVolume(L, int(t)), 0.0);
}

TEST(Layout, ZeroVolumeTetKeepsConnectivity)
{
  // A tet and a flat tet on its face (0, 1, 2): point 4 lies in that face's plane.
  const vfray::HostMesh m{ { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0.3f, 0.3f, 0 }, { 0, 1, 2, 3, 4 },
    { 0, 1, 2, 3, 0, 1, 2, 4 }, {} };
  const vfray::Layout L = vfray::buildLayout(vfray::arraysOf(m));
  EXPECT_EQ(L.stats.numZeroVolume, 1u);
  EXPECT_TRUE(L.view().isZeroVolume(1));
  EXPECT_FALSE(L.view().isZeroVolume(0));
  EXPECT_EQ(L.stats.numFaces, 7u);
  EXPECT_EQ(L.stats.numBoundaryFaces, 6u);
}

// A flat tet between the two triangulations of one quad (a cell cut through its vertices
// or along its edges leaves such pieces), one vertex a hair's breadth below the quad's
// plane, as rounding the cut's new points to float leaves them: folded over all four
// neighbours by the rounding alone, it is taken as of zero volume and no face is cut.
// Lifted above the plane by as much it fills a gap and is kept; 0.05 below, its folds
// are cells that overlap, and are cut.
TEST(Layout, TetsFlatWithinRoundingFoldNothing)
{
  auto build = [](float lift) {
    vfray::HostMesh m;
    m.points = { 0, 0, 0, 1, 0, 0, 1, 1, lift, 0, 1, 0, 0.5f, 0.5f, 1, 0.5f, 0.5f, -1 };
    m.scalars = { 0, 1, 2, 3, 4, 5 };
    // Two tets above the quad (0, 1, 2, 3) split along 0-2, two below along 1-3, and the
    // flat tet between them, its ids in the order that inverts it below the plane.
    m.tets = { 0, 1, 2, 4, 0, 2, 3, 4, 0, 3, 1, 5, 1, 3, 2, 5, 0, 1, 3, 2 };
    return vfray::buildLayout(vfray::arraysOf(m));
  };
  {
    const vfray::Layout L = build(-1e-7f);
    EXPECT_EQ(L.stats.numFoldedFaces, 0u);
    EXPECT_EQ(L.stats.numZeroVolume, 1u);
    EXPECT_TRUE(L.view().isZeroVolume(4));
    EXPECT_EQ(L.stats.numReoriented, 0u);
    EXPECT_EQ(L.stats.numFaces, 14u);
    EXPECT_EQ(L.stats.numBoundaryFaces, 8u);
    for (int f = 0; f < 4; ++f)
      EXPECT_NE(L.conTet[4][f], vfray::kNoTet);
  }
  {
    const vfray::Layout L = build(1e-7f);
    EXPECT_EQ(L.stats.numFoldedFaces, 0u);
    EXPECT_EQ(L.stats.numZeroVolume, 0u);
    EXPECT_EQ(L.stats.numReoriented, 0u);
  }
  {
    const vfray::Layout L = build(-0.05f);
    EXPECT_EQ(L.stats.numFoldedFaces, 4u);
    EXPECT_EQ(L.stats.numZeroVolume, 0u);
    EXPECT_EQ(L.stats.numReoriented, 1u);
    EXPECT_EQ(L.stats.numBoundaryFaces, 16u);
  }
}

TEST(Layout, SameResultForAnyThreadCount)
{
  const vfray::HostMesh m = vfray::refine8(grid(3, vfray::HexSplit::Five));
  omp_set_num_threads(1);
  const vfray::Layout a = vfray::buildLayout(vfray::arraysOf(m));
  omp_set_num_threads(2);
  const vfray::Layout b = vfray::buildLayout(vfray::arraysOf(m));
  EXPECT_EQ(a.conTet, b.conTet);
  EXPECT_EQ(a.extFaces, b.extFaces);
  EXPECT_EQ(a.tetList, b.tetList);
}

TEST(Layout, BytesPerTetCountsEveryArray)
{
  // No zero-volume tet: no bitset is held.
  const vfray::Layout L = vfray::buildLayout(vfray::arraysOf(grid(4, vfray::HexSplit::Six)));
  ASSERT_EQ(L.stats.numZeroVolume, 0u);
  EXPECT_TRUE(L.zeroVolume.empty());
  EXPECT_EQ(L.view().zeroVolume, nullptr);
  const double nt = double(L.stats.numTets);
  // What the backends hold: vertices, 12 B a tet of compact topology (narrow records, no
  // escapes in a mesh this small), 16 B a boundary face. The host keeps tetList, conTet
  // and extFaces beside them.
  ASSERT_TRUE(L.compact.escapeSlots.empty());
  ASSERT_TRUE(L.compact.narrow);
  EXPECT_DOUBLE_EQ(L.bytesPerTet(), (16.0 * L.stats.numPoints + 12.0 * nt + 16.0 * L.stats.numBoundaryFaces) / nt);
  EXPECT_EQ(L.hostBytes(), L.bytes() + std::size_t(32.0 * nt + 8.0 * double(L.stats.numBoundaryFaces)));

  // One flattened tet: the bitset, one bit per tet in 32-bit words.
  vfray::HostMesh m = grid(4, vfray::HexSplit::Six);
  const int64_t* t = &m.tets[0];
  for (int d = 0; d < 3; ++d)
    m.points[3 * std::size_t(t[3]) + d] = m.points[3 * std::size_t(t[0]) + d] +
      (m.points[3 * std::size_t(t[1]) + d] - m.points[3 * std::size_t(t[0]) + d]) * 0.5f;
  const vfray::Layout Z = vfray::buildLayout(vfray::arraysOf(m));
  ASSERT_GT(Z.stats.numZeroVolume, 0u);
  // The records hold the flags, in the bit their XOR leaves free: no bitset on the
  // device, which the host keeps for itself.
  EXPECT_DOUBLE_EQ(Z.bytesPerTet(), (16.0 * Z.stats.numPoints + 12.0 * nt + 16.0 * Z.stats.numBoundaryFaces) / nt);
  EXPECT_EQ(Z.hostBytes(),
    Z.bytes() + std::size_t(32.0 * nt + 8.0 * double(Z.stats.numBoundaryFaces) + 4.0 * std::ceil(nt / 32.0)));
  const vfray::MeshView host = Z.view(), frame = Z.frameView();
  ASSERT_EQ(frame.zeroVolume, nullptr);
  std::size_t flagged = 0;
  for (uint32_t k = 0; k < uint32_t(nt); ++k)
  {
    ASSERT_EQ(frame.isZeroVolume(k), host.isZeroVolume(k)) << "tet " << k;
    flagged += frame.isZeroVolume(k) ? 1 : 0;
  }
  EXPECT_EQ(flagged, Z.stats.numZeroVolume);
}

TEST(LayoutErrors, EmptyMesh)
{
  vfray::HostMesh m;
  expectThrowWith(m, "empty");
  m.points = { 0, 0, 0 };
  m.scalars = { 0 };
  expectThrowWith(m, "empty");
}

TEST(LayoutErrors, NonFiniteCoordinatesAndScalars)
{
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  vfray::HostMesh m = grid(1, vfray::HexSplit::Six);
  m.points[3 * 5 + 1] = nan;
  expectThrowWith(m, "point 5 has a NaN or infinite coordinate");
  m = grid(1, vfray::HexSplit::Six);
  m.points[3 * 2] = inf;
  expectThrowWith(m, "point 2 has a NaN or infinite coordinate");
  m = grid(1, vfray::HexSplit::Six);
  m.scalars[7] = nan;
  expectThrowWith(m, "scalar of point 7 is NaN");
}

TEST(LayoutErrors, OutOfRangeAndRepeatedIds)
{
  vfray::HostMesh m = grid(1, vfray::HexSplit::Six);
  m.tets[4 * 3 + 2] = 8;
  expectThrowWith(m, "tet 3");
  m = grid(1, vfray::HexSplit::Six);
  m.tets[4 * 4 + 1] = -1;
  expectThrowWith(m, "tet 4");
  m = grid(1, vfray::HexSplit::Six);
  m.tets[4 * 2 + 3] = m.tets[4 * 2];
  expectThrowWith(m, "tet 2");
  expectThrowWith(m, "repeats a point");
}

TEST(LayoutErrors, ArrayLengthsThatDisagree)
{
  // Read past their ends (scalars), or cut short silently (a partial tet), before.
  vfray::HostMesh m = grid(1, vfray::HexSplit::Six);
  m.scalars.pop_back();
  expectThrowWith(m, "7 point scalars for 8 points");
  m = grid(1, vfray::HexSplit::Six);
  m.tets.pop_back();
  expectThrowWith(m, "23 tet point ids, not 4 per tet");
  m = grid(1, vfray::HexSplit::Six);
  m.points.pop_back();
  expectThrowWith(m, "23 point coordinates, not 3 per point");
  m = grid(1, vfray::HexSplit::Six);
  m.cellScalars.assign(m.numTets() + 1, 0.0f);
  m.scalars.clear();
  expectThrowWith(m, "7 cell scalars for 6 tets");
}

namespace
{
/// A mesh that claims numPoints points and numTets tets over arrays of one tet's worth:
/// refused from its counts alone with `message`, before anything is read or its memory
/// asked for.
void expectRefusedByCount(std::size_t numPoints, std::size_t numTets, const std::string& message)
{
  const float points[12] = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1 }, scalars[4] = { 0, 1, 2, 3 };
  const int64_t tets[4] = { 0, 1, 2, 3 };
  vfray::MeshArrays m;
  m.points = points;
  m.scalars = scalars;
  m.tets = tets;
  m.numPoints = numPoints;
  m.numTets = numTets;
  try
  {
    vfray::buildLayout(m);
    ADD_FAILURE() << "no error for " << numPoints << " points, " << numTets << " tets";
  }
  catch (const vfray::HostMemoryError& e)
  {
    ADD_FAILURE() << "its memory was asked for: " << e.what();
  }
  catch (const vfray::Error& e)
  {
    EXPECT_EQ(std::string(e.what()), message);
  }
}
} // namespace

// Tet indices are 32-bit: 2^32 - 1 tets at most, and a mesh of more is refused from its
// count alone.
TEST(LayoutErrors, TetsPastTheLimit)
{
  static_assert(vfray::kMaxTets == (uint64_t(1) << 32) - 1 && vfray::kMaxTets == vfray::kNoTet);
  for (const uint64_t n : { uint64_t(vfray::kMaxTets) + 1, uint64_t(1) << 40 })
    expectRefusedByCount(4, std::size_t(n),
      "mesh: " + std::to_string(n) +
        " tets exceed the layout's limit of 4294967295 (2^32 - 1: tet indices are 32-bit)");
}

// Point counts past 31-bit ids: refused from the count alone.
TEST(LayoutErrors, PointsPastTheLimit)
{
  static_assert(vfray::kMaxPoints == (uint64_t(1) << 31) - 1);
  for (const uint64_t n : { uint64_t(vfray::kMaxPoints) + 1, uint64_t(1) << 40 })
    expectRefusedByCount(std::size_t(n), 1,
      "mesh: " + std::to_string(n) +
        " points exceed the layout's limit of 2147483647 (2^31 - 1: vertex ids are 31-bit)");
}

TEST(LayoutErrors, FaceSharedByThreeTets)
{
  vfray::HostMesh m;
  m.points = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0.5f, 0.5f, 1 };
  m.scalars = { 0, 0, 0, 0, 0, 0 };
  m.tets = { 0, 1, 2, 3, 0, 1, 2, 4, 0, 1, 2, 5 };
  expectThrowWith(m, "shared by 3 tets");
}

namespace
{
/// A small scene: a 2^3 grid, its camera and transfer function; with `cells`, one scalar
/// per tet (a different value each) and no point scalars.
vfray::Scene snapshotScene(bool cells)
{
  vfray::Scene s;
  s.mesh = grid(2, vfray::HexSplit::Five);
  if (cells)
  {
    s.mesh.scalars.clear();
    for (std::size_t t = 0; t < s.mesh.numTets(); ++t)
      s.mesh.cellScalars.push_back(0.25f * float(t) - 1.0f);
  }
  s.tf = vfray::rainbowTF(-1.0f, 2.0f, 0.6f, 0.5f);
  s.camera = vfray::orbitCamera(s.mesh, 30.0, 20.0, 30.0, 40, 30);
  return s;
}

std::string fileBytes(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

uint32_t versionOf(const std::string& bytes)
{
  uint32_t v = 0;
  bytes.copy(reinterpret_cast<char*>(&v), sizeof(v), 8);
  return v;
}
} // namespace

TEST(Snapshot, PointAndCellScalarsRoundTrip)
{
  for (const bool cells : { false, true })
  {
    const vfray::Scene s = snapshotScene(cells);
    const std::string path = testing::TempDir() + (cells ? "cells.vfs" : "points.vfs");
    vfray::writeSnapshot(path, s);
    const std::string bytes = fileBytes(path);
    // Version 1 (point scalars, the format every older reader reads) or 2 (cell scalars).
    EXPECT_EQ(versionOf(bytes), cells ? 2u : 1u);
    const std::size_t np = s.mesh.numPoints(), nt = s.mesh.numTets();
    const std::size_t header = 8 + 4 + 16, tf = 4 + 16 * s.tf.color.size() + 4 + 8 * s.tf.opacity.size() + 4;
    const std::size_t camera = 11 * 8 + 3 * 4;
    EXPECT_EQ(bytes.size(), header + 12 * np + 4 * (cells ? nt : np) + 32 * nt + tf + camera);

    const vfray::Scene r = vfray::readSnapshot(path);
    EXPECT_EQ(r.mesh.points, s.mesh.points);
    EXPECT_EQ(r.mesh.tets, s.mesh.tets);
    EXPECT_EQ(r.mesh.scalars, s.mesh.scalars);
    EXPECT_EQ(r.mesh.cellScalars, s.mesh.cellScalars);
    EXPECT_EQ(r.tf.color.size(), s.tf.color.size());
    EXPECT_EQ(r.tf.unitDistance, s.tf.unitDistance);
    EXPECT_EQ(r.camera.position, s.camera.position);
    EXPECT_EQ(r.camera.width, 40);
    EXPECT_EQ(r.camera.height, 30);
    // The layout takes what was read as it took the original.
    const vfray::Layout L = vfray::buildLayout(vfray::arraysOf(r.mesh));
    EXPECT_EQ(L.stats.cellScalars, cells);
    EXPECT_EQ(L.cellScalars.size(), cells ? nt : 0u);
  }
}

TEST(Snapshot, BadMeshesAndFilesAreRefused)
{
  const std::string path = testing::TempDir() + "bad.vfs";
  auto expectThrow = [](auto&& f, const std::string& needle) {
    try
    {
      f();
      ADD_FAILURE() << "no error; expected one mentioning '" << needle << "'";
    }
    catch (const vfray::Error& e)
    {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  // Both kinds of scalars, or cell scalars of the wrong count.
  vfray::Scene both = snapshotScene(true);
  both.mesh.scalars.assign(both.mesh.numPoints(), 0.0f);
  expectThrow([&] { vfray::writeSnapshot(path, both); }, "inconsistent mesh arrays");
  vfray::Scene short_ = snapshotScene(true);
  short_.mesh.cellScalars.pop_back();
  expectThrow([&] { vfray::writeSnapshot(path, short_); }, "inconsistent mesh arrays");

  // A version-2 file cut short in its cell scalars, and an unknown version.
  vfray::writeSnapshot(path, snapshotScene(true));
  std::string bytes = fileBytes(path);
  const std::size_t np = snapshotScene(true).mesh.numPoints();
  std::ofstream(path, std::ios::binary) << bytes.substr(0, 28 + 12 * np + 8);
  expectThrow([&] { vfray::readSnapshot(path); }, "truncated");
  bytes[8] = 3;
  std::ofstream(path, std::ios::binary) << bytes;
  expectThrow([&] { vfray::readSnapshot(path); }, "has version 3, this build reads versions 1 and 2");
}

namespace
{
/// What a renderer does with a snapshot file: read it, build the layout of its mesh,
/// the table of its transfer function and its camera. The first error's message, or
/// "" where all four succeed.
std::string loadAll(const std::string& path)
{
  try
  {
    const vfray::Scene s = vfray::readSnapshot(path);
    vfray::buildLayout(vfray::arraysOf(s.mesh));
    vfray::TFTable table(s.tf);
    vfray::Camera::fromDesc(s.camera);
    return "";
  }
  catch (const vfray::Error& e)
  {
    EXPECT_NE(std::string(e.what()), "") << path;
    return e.what();
  }
}

std::vector<std::string> filesIn(const std::string& dir)
{
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}
} // namespace

// The fuzzer's seed corpus (Testing/Fuzz): each valid file loads whole; each file cut
// short is refused by the reader, and each corrupted in one field is refused by the
// reader or where that field is used, with a message naming the field and its value.
TEST(Snapshot, FuzzCorpusLoadsOrIsRefusedWithTheField)
{
  const std::map<std::string, std::string> corrupt = {
    { "camera_height_zero", "camera: image size must be positive, got 16x0" },
    { "camera_parallel_2", "has projection 2 at byte 288 (0 perspective, 1 parallel)" },
    { "camera_position_nan", "camera: position and focal point coincide or are not finite" },
    { "camera_width_huge", "has image width 4294967295 at byte 292, past the limit of 2147483647 pixels" },
    { "colour_count_huge",
      "at byte 128 it gives 4294967295 colour points (16 bytes each), which with the 108 bytes "
      "that follow them take 68719476828, but 172 are left" },
    { "colour_count_zero",
      "is corrupt: its counts (4 points, 1 tets, 0 colour and 0 opacity points) make a "
      "version-1 snapshot of 236 bytes, but the file has 300" },
    { "colour_nan", "transfer function: the colour function has a NaN or infinite value" },
    { "id_negative", "mesh: tet 0 (points -1, 1, 2, 3) has a point id outside [0, 4)" },
    { "id_past_int32", "mesh: tet 0 (points 0, 1, 4294967296, 3) has a point id outside [0, 4)" },
    { "id_past_points", "mesh: tet 0 (points 0, 4, 2, 3) has a point id outside [0, 4)" },
    { "id_repeated", "mesh: tet 0 (points 0, 1, 2, 0) repeats a point" },
    { "magic", "is not a VF-Ray snapshot (its first 8 bytes are not \"VFRAYSNP\")" },
    { "point_far", "mesh: its extent of 3e+38 exceeds 1e+38" },
    { "point_inf", "mesh: point 0 has a NaN or infinite coordinate" },
    { "point_nan", "mesh: point 0 has a NaN or infinite coordinate" },
    { "points_huge", "gives 1099511627776 points, past the layout's limit of 2147483647" },
    { "points_past_limit", "gives 2147483648 points, past the layout's limit of 2147483647" },
    { "points_zero",
      "its counts (0 points, 1 tets, 0 colour and 0 opacity points) make a version-1 snapshot of "
      "172 bytes, but the file has 300" },
    { "scalar_nan", "mesh: the scalar of point 0 is NaN or infinite" },
    { "tets_huge", "gives 18446744073709551615 tets, past the layout's limit of 4294967295" },
    { "tets_past_limit", "gives 4294967296 tets, past the layout's limit of 4294967295" },
    { "tets_zero",
      "its counts (4 points, 0 tets, 0 colour and 0 opacity points) make a version-1 snapshot of 204 "
      "bytes, but the file has 300" },
    { "trailing_bytes",
      "is corrupt: its counts (4 points, 1 tets, 3 colour and 2 opacity points) make a version-1 "
      "snapshot of 300 bytes, but the file has 305" },
    { "unit_distance_zero", "transfer function: unit distance must be positive and finite" },
    { "version_0", "has version 0, this build reads versions 1 and 2" },
    { "version_2_of_point_scalars",
      "its counts (4 points, 1 tets, 0 colour and 3 opacity points) make a version-2 "
      "snapshot of 248 bytes, but the file has 300" },
    { "version_3", "has version 3, this build reads versions 1 and 2" },
  };
  std::size_t valid = 0, truncated = 0, corrupted = 0;
  for (const std::string& path : filesIn(std::string(VFRAY_FUZZ_DIR) + "/corpus"))
  {
    const std::string name = std::filesystem::path(path).stem().string();
    const std::string error = loadAll(path);
    if (name.rfind("valid_", 0) == 0)
    {
      EXPECT_EQ(error, "") << name;
      ++valid;
    }
    else if (name.rfind("truncated_", 0) == 0)
    {
      EXPECT_TRUE(error.find("' is truncated") != std::string::npos ||
        error.find("' is not a VF-Ray snapshot: 4 bytes, fewer than its 8-byte magic") != std::string::npos)
        << name << ": " << error;
      ++truncated;
    }
    else
    {
      ASSERT_EQ(name.rfind("corrupt_", 0), 0u) << "a corpus file of no known kind: " << path;
      const auto it = corrupt.find(name.substr(8));
      ASSERT_NE(it, corrupt.end()) << "no expected error for " << name << " (it gave: " << error << ")";
      EXPECT_NE(error.find(it->second), std::string::npos) << name << ": " << error;
      ++corrupted;
    }
  }
  EXPECT_EQ(valid, 6u);
  EXPECT_EQ(truncated, 18u);
  EXPECT_EQ(corrupted, corrupt.size());
}

// The reader from memory is the reader from a file.
TEST(Snapshot, StreamAndFileReadTheSame)
{
  const std::string path = std::string(VFRAY_FUZZ_DIR) + "/corpus/valid_grid_cells.vfs";
  std::istringstream in(fileBytes(path));
  const vfray::Scene a = vfray::readSnapshot(path), b = vfray::readSnapshot(in, "bytes");
  EXPECT_EQ(a.mesh.points, b.mesh.points);
  EXPECT_EQ(a.mesh.tets, b.mesh.tets);
  EXPECT_EQ(a.mesh.cellScalars, b.mesh.cellScalars);
  EXPECT_EQ(a.camera.position, b.camera.position);
  std::istringstream cut(fileBytes(path).substr(0, 100));
  try
  {
    vfray::readSnapshot(cut, "bytes");
    ADD_FAILURE() << "a snapshot cut short was read";
  }
  catch (const vfray::Error& e)
  {
    EXPECT_NE(std::string(e.what()).find("snapshot: 'bytes' is truncated or corrupt"), std::string::npos) << e.what();
  }
}
