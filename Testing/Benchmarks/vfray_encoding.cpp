// vfray-encoding: what a more compact topology would cost per tet, measured on the host
// from a built layout. It renders nothing and changes nothing: it ranks the layout's
// tets along a Morton curve of their centroids and counts, for each encoding in its
// table, the bytes per tet and the neighbour references that would need an escape.
//
// The encodings (Testing/Benchmarks/README.md#vfray-encoding); every one but conTet
// stores a boundary face as (tet, its three vertex ids), 16 B:
//   conTet    vertList (x, y, z, scalar: 16 B a point), tetList and conTet (16 B a tet
//             each), extFaces (4 B a boundary face), the zero-volume bitset
//   xor32     a tet's four vertex ids as their XOR (4 B: a ray entering by a face has its
//             three ids, the fourth is the XOR of the four with them) and four 32-bit
//             neighbour ids, the slot of a face given by the rank of its opposite vertex
//   delta16   the XOR and four 16-bit differences of the neighbour's index from the
//             tet's own, in Morton order; one value means boundary, one means "far":
//             such a reference goes into an escape table of (slot, neighbour) pairs
//             sorted by slot (16 B each: 64-bit slot and neighbour, for any size)
//   delta16h  delta16 with 16-bit scalars (half floats, where the transfer function's
//             resolution allows)
//   delta24   the XOR and four 24-bit differences: 16 B a tet, one aligned load, and
//             escapes only for neighbours 2^23 or more tets away (what the layout holds
//             for the backends, Layout::compact)
// Each delta row takes the better of the two orders, as built and Morton.
//   usage: vfray-encoding (--snapshot FILE | --scene default|grid [--n N]) [--refine K]
#include "vfray/compact_topology.h"
#include "vfray/generate.h"
#include "vfray/layout.h"
#include "vfray/scene.h"

#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{

/// The 3 x 21 bits of a point quantised in the layout's bounds, interleaved.
uint64_t morton(const glm::vec3& p, const glm::vec3& lo, const glm::vec3& hi)
{
  auto spread = [](uint64_t x) {
    x &= 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffffull;
    x = (x | x << 16) & 0x1f0000ff0000ffull;
    x = (x | x << 8) & 0x100f00f00f00f00full;
    x = (x | x << 4) & 0x10c30c30c30c30c3ull;
    x = (x | x << 2) & 0x1249249249249249ull;
    return x;
  };
  uint64_t key = 0;
  for (int a = 0; a < 3; ++a)
  {
    const float extent = hi[a] - lo[a];
    const double u = extent > 0.0f ? double(p[a] - lo[a]) / double(extent) : 0.0;
    key |= spread(uint64_t(std::clamp(u, 0.0, 1.0) * double((1u << 21) - 1))) << a;
  }
  return key;
}

/// Index of each element in the order of its key (a permutation: old index -> new).
std::vector<uint32_t> rankByKey(const std::vector<uint64_t>& keys)
{
  std::vector<uint32_t> order(keys.size());
  std::iota(order.begin(), order.end(), 0u);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return keys[a] < keys[b]; });
  std::vector<uint32_t> rank(keys.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    rank[order[i]] = uint32_t(i);
  return rank;
}

struct NeighbourCounts
{
  std::size_t slots = 0, boundary = 0, near8 = 0, near16 = 0, far = 0, far24 = 0;
};

/// How far each tet's neighbours lie from it in the index order `rank` (identity: none).
NeighbourCounts neighbourDistances(const vfray::Layout& layout, const std::vector<uint32_t>* rank)
{
  NeighbourCounts c;
  for (std::size_t t = 0; t < layout.conTet.size(); ++t)
  {
    for (int f = 0; f < 4; ++f)
    {
      ++c.slots;
      const uint32_t nb = vfray::component(layout.conTet[t], f);
      if (nb == vfray::kNoTet)
      {
        ++c.boundary;
        continue;
      }
      const std::size_t n = nb;
      const int64_t self = rank ? (*rank)[t] : int64_t(t);
      const int64_t other = rank ? (*rank)[n] : int64_t(n);
      const int64_t d = other - self;
      if (d >= -127 && d <= 127)
        ++c.near8;
      // Two values of each width are taken by the boundary and far markers.
      if (d >= -vfray::kMaxNarrowDelta && d <= vfray::kMaxNarrowDelta)
        ++c.near16;
      else
        ++c.far;
      if (d < -vfray::kMaxDelta || d > vfray::kMaxDelta)
        ++c.far24;
    }
  }
  return c;
}

double perTet(double bytes, std::size_t tets)
{
  return bytes / double(tets);
}

} // namespace

int main(int argc, char** argv)
{
  std::string snapshot, scene = "default";
  int n = 0, refine = 0;
  try
  {
    for (int i = 1; i < argc; ++i)
    {
      const std::string k = argv[i];
      if (i + 1 >= argc)
        throw std::invalid_argument("missing value of " + k);
      const std::string v = argv[++i];
      if (k == "--snapshot")
        snapshot = v;
      else if (k == "--scene")
        scene = v;
      else if (k == "--n")
        n = std::stoi(v);
      else if (k == "--refine")
        refine = std::stoi(v);
      else
        throw std::invalid_argument("unknown option " + k);
    }
    vfray::HostMesh mesh;
    std::string what;
    if (!snapshot.empty())
    {
      mesh = vfray::readSnapshot(snapshot).mesh;
      what = snapshot;
    }
    else if (scene == "default")
    {
      mesh = vfray::defaultSceneMesh(n > 0 ? n : 16);
      what = "the default scene";
    }
    else if (scene == "grid")
    {
      const int k = n > 0 ? n : 32;
      mesh = vfray::structuredTets(
        k, k, k, vfray::HexSplit::Six, vfray::unitCube, [](const glm::dvec3& p) { return p.x + p.y * p.z; });
      what = "a grid of " + std::to_string(k) + "^3 hexahedra, 6 tets each";
    }
    else
      throw std::invalid_argument("unknown scene '" + scene + "' (default or grid)");
    for (int r = 0; r < refine; ++r)
      mesh = vfray::refine8(mesh);
    if (refine)
      what += ", refined x" + std::to_string(1 << (3 * refine));

    const vfray::Layout layout = vfray::buildLayout(vfray::arraysOf(mesh));
    const std::size_t tets = layout.stats.numTets, points = layout.stats.numPoints;
    const std::size_t ext = layout.extFaces.size();
    std::printf("mesh: %s: %zu tets, %zu points (%.3f a tet), %zu boundary faces (%.4f a tet)\n", what.c_str(), tets,
      points, double(points) / double(tets), ext, double(ext) / double(tets));

    // Tets by the Morton key of their centroid.
    const auto start = std::chrono::steady_clock::now();
    std::vector<uint64_t> keys(tets);
    for (std::size_t t = 0; t < tets; ++t)
    {
      glm::vec3 c(0.0f);
      for (int k = 0; k < 4; ++k)
        c += glm::vec3(layout.vertList[std::size_t(vfray::component(layout.tetList[t], k))]);
      keys[t] = morton(0.25f * c, layout.frame.boundsMin, layout.frame.boundsMax);
    }
    const std::vector<uint32_t> rank = rankByKey(keys);
    const double orderSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    const NeighbourCounts asBuilt = neighbourDistances(layout, nullptr);
    const NeighbourCounts curve = neighbourDistances(layout, &rank);
    const double inner = double(asBuilt.slots - asBuilt.boundary);
    std::printf("face slots: %zu, %zu of them at the boundary\n", asBuilt.slots, asBuilt.boundary);
    std::printf("%-14s %12s %12s %12s %12s\n", "order", "|d|<=127", "16-bit", "far (16)", "far (24)");
    for (const auto& [name, c] : { std::pair{ "as built", asBuilt }, std::pair{ "Morton", curve } })
      std::printf("%-14s %11.2f%% %11.2f%% %11.4f%% %11.4f%%\n", name, 100.0 * double(c.near8) / inner,
        100.0 * double(c.near16) / inner, 100.0 * double(c.far) / inner, 100.0 * double(c.far24) / inner);
    std::printf("Morton order of the tets: %.2f s (one thread)\n", orderSeconds);

    // Bytes per tet, all in. The paper's boundary face is (tet << 2 | face), 4 B (the
    // host's extFaces takes 8, for tets past 2^30). The XOR leaves a bit free for the
    // zero-volume flag, which conTet's layout held in a bitset.
    const double bitset = layout.zeroVolume.empty() ? 0.0 : 4.0 * double((tets + 31) / 32);
    const double extBytes = 4.0 * double(ext);
    // Without tetList a boundary face must carry its three vertex ids (a ray starts there
    // with them): (tet, v0, v1, v2), 16 B.
    const double extXor = 16.0 * double(ext);
    const double verts = 16.0 * double(points), vertsHalf = 14.0 * double(points);
    // The better of the two orders for each width.
    const double escapes = 16.0 * double(std::min(curve.far, asBuilt.far));
    const double escapes24 = 16.0 * double(std::min(curve.far24, asBuilt.far24));
    struct Row
    {
      const char* name;
      double vertices, topology, boundary;
    };
    const Row rows[] = {
      { "conTet", verts, 32.0 * double(tets) + bitset, extBytes },
      { "xor32", verts, 20.0 * double(tets), extXor },
      { "delta16", verts, 12.0 * double(tets) + escapes, extXor },
      { "delta16h", vertsHalf, 12.0 * double(tets) + escapes, extXor },
      { "delta24", verts, 16.0 * double(tets) + escapes24, extXor },
    };
    std::printf("%-10s %10s %10s %10s %10s\n", "encoding", "vertices", "topology", "boundary", "bytes/tet");
    for (const Row& r : rows)
      std::printf("%-10s %10.2f %10.2f %10.2f %10.2f\n", r.name, perTet(r.vertices, tets), perTet(r.topology, tets),
        perTet(r.boundary, tets), perTet(r.vertices + r.topology + r.boundary, tets));
    // The layout's records are delta16's (narrow) or delta24's in the order as built
    // (RecordWidth): their escapes must be the ones counted here, and their bytes, counted
    // as the rows are, what the layout holds.
    const bool narrow = layout.compact.narrow;
    const std::size_t far = narrow ? asBuilt.far : asBuilt.far24;
    const char* name = narrow ? "delta16" : "delta24";
    if (layout.compact.escapeSlots.size() != far)
    {
      std::fprintf(stderr, "vfray-encoding: the layout's records (%s) escape %zu references, the count here %zu\n",
        name, layout.compact.escapeSlots.size(), far);
      return 1;
    }
    const double held = perTet(verts + (narrow ? 12.0 : 16.0) * double(tets) + 16.0 * double(far) + extXor, tets);
    std::printf("layout.bytesPerTet(): %.2f (%s records)\n", layout.bytesPerTet(), name);
    if (std::abs(held - layout.bytesPerTet()) > 1e-9 * held)
    {
      std::fprintf(stderr, "vfray-encoding: %s as built (%.6f) is not the layout's bytes per tet (%.6f)\n", name, held,
        layout.bytesPerTet());
      return 1;
    }
    return 0;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "vfray-encoding: %s\n", e.what());
    return 1;
  }
}
