// The compact topology (compact_topology.h): its fields and escapes hold every
// neighbour, 64-bit ones included, and rays traced through it with CompactFetch give
// the results they give through tetList and conTet (DirectFetch), bit for bit, entering
// by the boundary faces' own records with no tetList, conTet or extFaces in sight, on a
// convex grid, the non-convex shell, a tangled mesh and a refined mesh, with the escape
// table empty and with nearly every neighbour escaped.
#include "vfray/compact_topology.h"
#include "vfray/frame.h"
#include "vfray/generate.h"
#include "vfray/scene.h"
#include "vfray/transfer_function.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <string>

namespace
{

struct Case
{
  const char* name;
  vfray::HostMesh mesh;
};

std::vector<Case> meshes()
{
  auto field = [](const glm::dvec3& p) { return std::sin(3.0 * p.x) + p.y * p.z; };
  std::vector<Case> c;
  c.push_back({ "grid", vfray::structuredTets(6, 5, 4, vfray::HexSplit::Six, vfray::unitCube, field) });
  c.push_back({ "shell", vfray::defaultSceneMesh(6) });
  c.push_back({ "folded", vfray::structuredTets(8, 8, 8, vfray::HexSplit::Five, vfray::foldedCube, field) });
  c.push_back({ "refined", vfray::refine8(vfray::defaultSceneMesh(3)) });
  // A grid with a point moved onto an edge's midpoint: tets of zero volume, whose flags
  // the records hold.
  vfray::HostMesh flat = vfray::structuredTets(6, 5, 4, vfray::HexSplit::Six, vfray::unitCube, field);
  const int64_t* t = &flat.tets[4 * 40];
  for (int d = 0; d < 3; ++d)
    flat.points[3 * std::size_t(t[3]) + d] =
      0.5f * (flat.points[3 * std::size_t(t[0]) + d] + flat.points[3 * std::size_t(t[1]) + d]);
  c.push_back({ "flattened", std::move(flat) });
  return c;
}

/// The neighbour across the face opposite local vertex i, from conTet (or kNoNeighbour).
uint64_t conTetNeighbour(const vfray::Layout& layout, std::size_t t, int i)
{
  const uint32_t nb = vfray::component(layout.conTet[t], (i + 1) & 3);
  return nb == vfray::kNoTet ? vfray::kNoNeighbour : uint64_t(nb);
}

/// Each record width with no escapes and with differences capped at 3, which escapes most.
std::vector<std::pair<int64_t, vfray::RecordWidth>> widths()
{
  return { { vfray::kMaxDelta, vfray::RecordWidth::Wide }, { vfray::kMaxDelta, vfray::RecordWidth::Narrow },
    { int64_t(3), vfray::RecordWidth::Wide }, { int64_t(3), vfray::RecordWidth::Narrow } };
}

/// A case's layout and transfer function, the trace parameters over them (P), and the
/// same with no tetList, conTet or extFaces in the view (PC), which the compact
/// traversal must do without.
struct Traced
{
  vfray::Layout layout;
  vfray::TFTable tf;
  vfray::TraceParams P, PC;

  explicit Traced(const vfray::HostMesh& mesh)
    : layout(vfray::buildLayout(vfray::arraysOf(mesh)))
    , tf(rainbowOf(mesh))
  {
    P.mesh = layout.view();
    P.tf = tf.view();
    P.maxSteps = 1u << 20;
    PC = P;
    PC.mesh = layout.frameView();
  }

private:
  static vfray::TransferFunction rainbowOf(const vfray::HostMesh& mesh)
  {
    const auto range = std::minmax_element(mesh.scalars.begin(), mesh.scalars.end());
    return vfray::rainbowTF(*range.first, *range.second, 0.8f, 0.3f);
  }
};

bool sameBits(float a, float b)
{
  return std::memcmp(&a, &b, sizeof a) == 0;
}

} // namespace

TEST(CompactTopology, FieldsHoldEveryDifference)
{
  for (bool narrow : { false, true })
  {
    const int64_t most = narrow ? vfray::kMaxNarrowDelta : vfray::kMaxDelta;
    // The extremes are neither marker.
    EXPECT_NE(-most, int64_t(vfray::kDeltaFar));
    EXPECT_NE(-most, int64_t(vfray::kDeltaBoundary));
    for (int slot = 0; slot < 4; ++slot)
      for (int32_t v : { int32_t(0), int32_t(1), int32_t(-1), int32_t(most), int32_t(-most), vfray::kDeltaBoundary,
             vfray::kDeltaFar, int32_t(most / 3), int32_t(-most / 5) })
      {
        // The other fields hold something else, which must survive.
        glm::uvec4 c(0x12345678u, 0xffffffffu, 0xffffffffu, 0xffffffffu);
        for (int other = 0; other < 4; ++other)
          vfray::setDeltaField(c, other, other == slot ? v : int32_t(-7 - other), narrow);
        EXPECT_EQ(vfray::deltaField(c, slot, narrow), v) << "slot " << slot << (narrow ? " narrow" : " wide");
        for (int other = 0; other < 4; ++other)
        {
          if (other != slot)
          {
            EXPECT_EQ(vfray::deltaField(c, other, narrow), -7 - other) << "slot " << other << " beside " << slot;
          }
        }
        EXPECT_EQ(c.x, 0x12345678u);
        if (narrow)
        {
          EXPECT_EQ(c.w, 0xffffffffu); // not a narrow record's
        }
      }
  }
}

// Tet indices past 2^32, as a mesh of billions of tets has: differences from them, and
// escaped neighbours, come back whole, in records of either width.
TEST(CompactTopology, NeighboursPastTwoToTheThirtyTwo)
{
  const uint64_t tet = (uint64_t(1) << 32) + 12345;
  for (bool narrow : { false, true })
  {
    const int64_t most = narrow ? vfray::kMaxNarrowDelta : vfray::kMaxDelta;
    glm::uvec4 record(0u);
    vfray::setDeltaField(record, 0, int32_t(most), narrow);
    vfray::setDeltaField(record, 1, int32_t(-most), narrow);
    vfray::setDeltaField(record, 2, vfray::kDeltaBoundary, narrow);
    vfray::setDeltaField(record, 3, vfray::kDeltaFar, narrow);
    // Other tets' escapes around this one's, as a sorted table has them.
    const std::vector<uint64_t> slots = { 17, tet * 4 + 1, tet * 4 + 3, (tet + 1) * 4, uint64_t(9) << 34 };
    const std::vector<uint64_t> far = { 1, 2, uint64_t(5) << 32, 4, 5 };
    const vfray::EscapeTable escapes{ slots.data(), far.data(), slots.size() };
    EXPECT_EQ(vfray::neighbourOf(record, tet, 0, escapes, narrow), tet + uint64_t(most));
    EXPECT_EQ(vfray::neighbourOf(record, tet, 1, escapes, narrow), tet - uint64_t(most));
    EXPECT_EQ(vfray::neighbourOf(record, tet, 2, escapes, narrow), vfray::kNoNeighbour);
    EXPECT_EQ(vfray::neighbourOf(record, tet, 3, escapes, narrow), uint64_t(5) << 32);
    for (std::size_t k = 0; k < slots.size(); ++k)
      EXPECT_EQ(escapes.find(slots[k]), far[k]);
  }
}

TEST(CompactTopology, EveryNeighbourDecodes)
{
  for (const Case& c : meshes())
  {
    const vfray::Layout layout = vfray::buildLayout(vfray::arraysOf(c.mesh));
    // The layout's own choice of width for these small meshes is narrow.
    EXPECT_TRUE(layout.compact.narrow) << c.name;
    for (const auto& [maxDelta, width] : widths())
    {
      const vfray::CompactTopology topo = vfray::buildCompactTopology(layout, maxDelta, width);
      EXPECT_EQ(topo.narrow, width == vfray::RecordWidth::Narrow);
      const vfray::CompactView v = topo.view();
      std::size_t checked = 0;
      for (std::size_t t = 0; t < layout.tetList.size(); ++t)
      {
        const glm::ivec4 tv = layout.tetList[t];
        const int ids[4] = { tv.x, tv.y, tv.z, tv.w };
        int rank[4];
        vfray::vertexRanks(ids, rank);
        ASSERT_EQ(vfray::xorOfIds(topo.record(t)), tv.x ^ tv.y ^ tv.z ^ tv.w);
        ASSERT_EQ(v.zeroVolume(t), layout.view().isZeroVolume(uint32_t(t)));
        for (int i = 0; i < 4; ++i, ++checked)
          ASSERT_EQ(v.neighbour(t, rank[i]), conTetNeighbour(layout, t, i))
            << c.name << " tet " << t << " vertex " << i;
      }
      std::printf("%s, %s records, differences to %lld: %zu tets, %zu neighbours checked, %zu escaped, %.2f "
                  "bytes/tet\n",
        c.name, topo.narrow ? "narrow" : "wide", (long long)maxDelta, layout.tetList.size(), checked,
        topo.escapeSlots.size(), double(topo.bytes()) / double(layout.tetList.size()));
      if (std::string(c.name) == "flattened")
      {
        EXPECT_GT(layout.stats.numZeroVolume, 0u);
      }
      if (maxDelta == vfray::kMaxDelta)
        EXPECT_EQ(topo.escapeSlots.size(), 0u) << c.name; // both widths: no neighbour 2^15 away
      else
        EXPECT_GT(topo.escapeSlots.size(), layout.tetList.size()) << c.name;
    }
  }
}

TEST(CompactTopology, TracesAsTetListAndConTet)
{
  using S = vfray::Unspecialised<vfray::IntegrationMode::Exact>;
  for (const Case& c : meshes())
  {
    const Traced traced(c.mesh);
    const vfray::Layout& layout = traced.layout;
    const vfray::TraceParams& P = traced.P;
    const vfray::TraceParams& PC = traced.PC;
    const vfray::Camera cam = vfray::localCamera(layout.frame, vfray::orbitCamera(c.mesh, 35.0, 25.0, 30.0, 40, 40));
    for (const auto& [maxDelta, width] : widths())
    {
      const vfray::CompactTopology topo = vfray::buildCompactTopology(layout, maxDelta, width);
      vfray::DirectFetch direct;
      vfray::CompactFetch compact;
      vfray::TraceParams PT = PC;
      PT.mesh.topo = topo.view();
      // Its entries are the boundary faces' own records.
      ASSERT_EQ(topo.boundary.size(), std::size_t(P.mesh.numExtFaces));
      std::size_t rays = 0, steps = 0;
      for (int j = 0; j < cam.height; ++j)
        for (int i = 0; i < cam.width; ++i)
        {
          const vfray::RayFrame r = vfray::rayFrame<S>(cam, i, j);
          for (uint32_t k = 0; k < P.mesh.numExtFaces; ++k)
          {
            vfray::CrossFace face;
            float t, s;
            if (!vfray::boundaryEntry(P.mesh, r, P.mesh.extFaces[k], face, t, s) || t < 0.0f)
              continue;
            vfray::CrossFace faceC;
            float tc, sc;
            ASSERT_TRUE(vfray::compactBoundaryEntry(PT.mesh, r, topo.boundary[k], faceC, tc, sc)) << c.name;
            ASSERT_TRUE(sameBits(t, tc) && sameBits(s, sc)) << c.name << " entry " << k;
            ASSERT_EQ(std::memcmp(&face, &faceC, sizeof face), 0) << c.name << " entry " << k;
            ASSERT_EQ(topo.boundary[k].tet, P.mesh.extFaces[k] >> 2);
            vfray::RayState a, b;
            a.tFar = b.tFar = INFINITY;
            vfray::traceFrom<S>(P, r, uint32_t(P.mesh.extFaces[k] >> 2), face, t, s, a, direct);
            vfray::traceFrom<S>(PT, r, topo.boundary[k].tet, faceC, tc, sc, b, compact);
            ++rays;
            steps += a.steps;
            ASSERT_EQ(a.steps, b.steps) << c.name << " pixel " << i << ", " << j;
            const glm::vec4 ca = a.acc.rgba(), cb = b.acc.rgba();
            for (int q = 0; q < 4; ++q)
              ASSERT_TRUE(sameBits(ca[q], cb[q])) << c.name << " pixel " << i << ", " << j << " channel " << q;
            ASSERT_TRUE(sameBits(a.tCursor, b.tCursor)) << c.name;
          }
        }
      std::printf("%s, %s records, differences to %lld: %zu entries traced, %zu steps, the same bit for bit\n", c.name,
        topo.narrow ? "narrow" : "wide", (long long)maxDelta, rays, steps);
      EXPECT_GT(rays, 100u) << c.name;
    }
  }
}

// A ray that starts inside a tet (the eye's) takes its exit's neighbour from the compact
// topology, given the tet's ids from the host, as it does from conTet: bit for bit.
TEST(CompactTopology, StartsInsideAsTetListAndConTet)
{
  using S = vfray::Unspecialised<vfray::IntegrationMode::Exact>;
  for (const Case& c : meshes())
  {
    const Traced traced(c.mesh);
    const vfray::Layout& layout = traced.layout;
    const vfray::TraceParams& P = traced.P;
    const vfray::TraceParams& PC = traced.PC;
    const vfray::CompactTopology topo = vfray::buildCompactTopology(layout, 3, vfray::RecordWidth::Narrow);
    vfray::TraceParams PT = PC;
    PT.mesh.topo = topo.view();
    std::size_t rays = 0, steps = 0;
    for (std::size_t t = 0; t < layout.tetList.size(); t += layout.tetList.size() / 5 + 1)
    {
      if (P.mesh.isZeroVolume(uint32_t(t)))
        continue;
      const glm::ivec4 tv = layout.tetList[t];
      const glm::vec3 centroid = 0.25f *
        (glm::vec3(layout.vertList[std::size_t(tv.x)]) + glm::vec3(layout.vertList[std::size_t(tv.y)]) +
          glm::vec3(layout.vertList[std::size_t(tv.z)]) + glm::vec3(layout.vertList[std::size_t(tv.w)]));
      vfray::CameraDesc desc;
      desc.position = layout.frame.toWorld(centroid);
      desc.focalPoint = layout.frame.toWorld(0.5f * (layout.frame.boundsMin + layout.frame.boundsMax));
      desc.viewAngle = 120.0;
      desc.width = desc.height = 12;
      const vfray::Camera cam = vfray::localCamera(layout.frame, desc);
      for (int j = 0; j < cam.height; ++j)
        for (int i = 0; i < cam.width; ++i)
        {
          const vfray::RayFrame r = vfray::rayFrame<S>(cam, i, j);
          vfray::RayState a, b;
          a.tFar = b.tFar = INFINITY;
          vfray::traceFromInside<S>(P, r, uint32_t(t), 0.0f, 0.5f, a);
          vfray::CompactFetch compact;
          vfray::traceFromInside<S>(PT, r, uint32_t(t), tv, 0.0f, 0.5f, b, compact);
          ++rays;
          steps += a.steps;
          ASSERT_EQ(a.steps, b.steps) << c.name << " tet " << t;
          const glm::vec4 ca = a.acc.rgba(), cb = b.acc.rgba();
          for (int q = 0; q < 4; ++q)
            ASSERT_TRUE(sameBits(ca[q], cb[q])) << c.name << " tet " << t << " channel " << q;
        }
    }
    std::printf("%s: %zu rays from inside, %zu steps, the same bit for bit\n", c.name, rays, steps);
    EXPECT_GT(steps, rays * 2) << c.name << ": the rays should cross more than the eye's tet";
  }
}
