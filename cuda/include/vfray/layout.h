// Input mesh (host arrays the caller owns) and the compact layout of the paper (§4.1):
// vertList, tetList, conTet and extFaces, plus a bitset of zero-volume tets, and the
// compact topology that replaces tetList, conTet and extFaces where rays are traced.
#pragma once

#include "vfray/compact_topology.h"
#include "vfray/config.h"
#include "vfray/default_init.h"

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace vfray
{

/// Face i of a tet is (v_i, v_(i+1)%4, v_(i+2)%4); its opposite vertex is v_(i+3)%4.
/// The layout stores every tet positively oriented, so faces 1 and 3 wind outward and
/// faces 0 and 2 inward; a zero-volume tet is oriented as if lifted off its plane away
/// from a neighbour.
VFRAY_HD inline int faceVertex(int face, int k)
{
  return (face + k) & 3;
}
VFRAY_HD inline float faceOutwardSign(int face)
{
  return (face & 1) ? 1.0f : -1.0f;
}
/// Vertex k (0 to 2) of face `face` wound outward: (f, f+1, f+2) where faceOutwardSign
/// is +1, else (f, f+2, f+1).
VFRAY_HD inline int outwardFaceVertex(int face, int k)
{
  return faceVertex(face, (face & 1) || k == 0 ? k : 3 - k);
}
/// v[i] by selects, which keep v in registers on the device where v[i] would not.
VFRAY_HD_INLINE int component(const glm::ivec4& v, int i)
{
  return i == 0 ? v.x : i == 1 ? v.y : i == 2 ? v.z : v.w;
}
VFRAY_HD_INLINE uint32_t component(const glm::uvec4& v, int i)
{
  return i == 0 ? v.x : i == 1 ? v.y : i == 2 ? v.z : v.w;
}
/// The vertex ids of face f of the tet of ids tv, wound outward (outwardFaceVertex).
VFRAY_HD inline glm::ivec3 outwardFaceIds(const glm::ivec4& tv, int f)
{
  return { component(tv, outwardFaceVertex(f, 0)), component(tv, outwardFaceVertex(f, 1)),
    component(tv, outwardFaceVertex(f, 2)) };
}

/// A boundary face's vertex ids: face f of the tet of ids tv wound outward, turned to
/// begin at its smallest id. The two sides of a cut fold lie on one side of their face
/// and so wind it alike: they get the same ids in the same order, hence bit for bit
/// the same entry distance, and the ray enters them in their faces' order.
VFRAY_HD inline glm::ivec3 boundaryFaceIds(const glm::ivec4& tv, int f)
{
  const glm::ivec3 v = outwardFaceIds(tv, f);
  if (v.x < v.y && v.x < v.z)
    return v;
  return v.y < v.z ? glm::ivec3(v.y, v.z, v.x) : glm::ivec3(v.z, v.x, v.y);
}

/// A tet index that names no tet: the neighbour across a boundary face (conTet), and
/// what a step's fetch gives there. Tet indices are 32-bit, so a layout holds at most
/// kMaxTets = kNoTet tets (indices 0 to kNoTet - 1).
constexpr uint32_t kNoTet = 0xffffffffu;
/// Largest tet count of a layout (buildLayout's and gridLayout's).
constexpr std::size_t kMaxTets = kNoTet;
/// Largest point count of a layout: vertex ids are 32-bit and signed (tetList), and bit
/// 31 of a record's XOR is the zero-volume flag.
constexpr std::size_t kMaxPoints = 0x7fffffffu;
/// Largest boundary face count of a layout: MeshView and CompactView count them in 32
/// bits.
constexpr std::size_t kMaxBoundaryFaces = 0xffffffffu;

/// The local face of the tet of vertex ids tv that leaves out vertex id v, one of its
/// four: the face opposite local vertex i is (i + 1) & 3.
VFRAY_HD_INLINE int faceWithout(const glm::ivec4& tv, int v)
{
  return tv.x == v ? 1 : tv.y == v ? 2 : tv.z == v ? 3 : 0;
}

/// The local face of a neighbour (vertex ids nb) across face f of the tet of ids tv: the
/// face that leaves out the neighbour's one vertex off the shared face (the XOR of its
/// ids with the face's three). conTet holds tet indices only, and the face is found by
/// the ids, not by looking for the tet among the neighbour's entries: duplicated cells
/// (two tets of the same four vertices) are each other's neighbour across every face.
VFRAY_HD_INLINE int faceAcross(const glm::ivec4& tv, int f, const glm::ivec4& nb)
{
  const int off = nb.x ^ nb.y ^ nb.z ^ nb.w ^ tv.x ^ tv.y ^ tv.z ^ tv.w ^ component(tv, (f + 3) & 3);
  return faceWithout(nb, off);
}

/// A tetrahedral mesh as flat host arrays: xyz per point, four point ids per tet, and
/// one scalar per point or (cellScalars, with scalars empty) one per tet. Owned by
/// whoever fills it (a generator, a snapshot, a VTK grid).
struct HostMesh
{
  std::vector<float> points;      ///< 3 per point
  std::vector<float> scalars;     ///< 1 per point, or empty
  std::vector<int64_t> tets;      ///< 4 per tet
  std::vector<float> cellScalars; ///< 1 per tet, or empty

  std::size_t numPoints() const { return points.size() / 3; }
  std::size_t numTets() const { return tets.size() / 4; }
};

/// Non-owning view of the input arrays, so callers with their own storage (VTK) need
/// not copy into a HostMesh. Exactly one of scalars (per point) and cellScalars (per
/// tet) is set.
struct MeshArrays
{
  const float* points = nullptr;
  const float* scalars = nullptr;
  const int64_t* tets = nullptr;
  std::size_t numPoints = 0;
  std::size_t numTets = 0;
  const float* cellScalars = nullptr;
  /// Where the points are measured from: point i lies at origin + points[3i..3i+2]. A
  /// caller with double coordinates far from the origin subtracts a nearby origin before
  /// rounding to float, which keeps the mesh's precision.
  glm::dvec3 origin{ 0.0 };
};

/// The view of a HostMesh. Throws vfray::Error where its arrays' lengths disagree (a
/// partial point or tet, scalars of another count), which the view could not express.
MeshArrays arraysOf(const HostMesh& m);

/// What the layout build found, for reports and tests.
struct LayoutStats
{
  std::size_t numPoints = 0;
  std::size_t numTets = 0;
  std::size_t numFaces = 0;         ///< distinct triangles
  std::size_t numBoundaryFaces = 0; ///< triangles of one tet, and both sides of each folded face
  std::size_t numFoldedFaces = 0;   ///< faces whose two tets lie on one side (cut: a tangled mesh)
  std::size_t numReoriented = 0;    ///< inverted tets whose orientation was flipped
  std::size_t numZeroVolume = 0;    ///< kept for connectivity, contribute nothing
  bool cellScalars = false;         ///< one scalar per tet (else one per point)
  float scalarMin = 0.0f;
  float scalarMax = 0.0f;
  glm::vec3 boundsMin{ 0.0f }; ///< axis-aligned bounds of the points (world coordinates)
  glm::vec3 boundsMax{ 0.0f };
};

/// The layout's own coordinates: world = origin + scale * local. The scale is the power
/// of two that brings the mesh's largest extent into [1, 2), so that every product the
/// rays take of coordinates stays in float's range whatever the mesh's units, and
/// scaling by it is exact: a mesh and its camera scaled by a power of two draw the same
/// image bit for bit. The origin is the input's (MeshArrays::origin).
struct LayoutFrame
{
  glm::dvec3 origin{ 0.0 };
  float scale = 1.0f;
  glm::vec3 boundsMin{ 0.0f }; ///< axis-aligned bounds of vertList (local coordinates)
  glm::vec3 boundsMax{ 0.0f };

  glm::vec3 toLocal(const glm::dvec3& world) const { return glm::vec3((world - origin) / double(scale)); }
  glm::dvec3 toWorld(const glm::vec3& local) const { return origin + double(scale) * glm::dvec3(local); }
};

/// Trivially copyable view that per-ray code reads (host or device pointers). A frame's
/// stages read the vertices, the compact topology and the bits; tets, conTet and extFaces
/// are the host layout's, for the host's own searches and for tests, and null in a
/// backend's frame.
struct MeshView
{
  const glm::vec4* verts = nullptr; ///< x, y, z, scalar
  CompactView topo;
  const glm::ivec4* tets = nullptr;     ///< 4 vertex ids, positively oriented
  const glm::uvec4* conTet = nullptr;   ///< per face: the neighbour, kNoTet at the boundary (its face: faceAcross)
  const uint64_t* extFaces = nullptr;   ///< (tet << 2 | face) of each boundary face
  const uint32_t* zeroVolume = nullptr; ///< the host's bitset: bit t set when tet t has zero volume
  const float* cellScalars = nullptr;   ///< per tet, or null: the scalars are vertex w
  uint32_t numTets = 0;
  uint32_t numExtFaces = 0;   ///< at most kMaxBoundaryFaces
  bool anyZeroVolume = false; ///< some tet has zero volume (else none is looked up)

  /// From the host's bitset where the view has it, else from the tet's record
  /// (kZeroVolumeBit), as a frame reads it.
  VFRAY_HD bool isZeroVolume(uint32_t t) const
  {
    if (!anyZeroVolume)
      return false;
    return zeroVolume ? ((zeroVolume[t >> 5] >> (t & 31)) & 1u) != 0 : topo.zeroVolume(t);
  }
};
static_assert(std::is_trivially_copyable_v<MeshView>);

/// A value that names one object for as long as it lives: copies are not allowed,
/// and a move leaves 0 behind. Backends compare it to know whether what they hold on the
/// device is still current.
class Identity
{
public:
  Identity();
  Identity(Identity&& o) noexcept
    : Value(o.Value)
  {
    o.Value = 0;
  }
  Identity& operator=(Identity&& o) noexcept
  {
    Value = o.Value;
    o.Value = 0;
    return *this;
  }
  Identity(const Identity&) = delete;
  Identity& operator=(const Identity&) = delete;
  uint64_t value() const { return Value; }

private:
  uint64_t Value;
};

/// The compact layout on the host. Move-only: it is large.
struct Layout
{
  std::vector<glm::vec4> vertList; ///< x, y, z (in `frame`) and the point's scalar (0 with cell scalars)
  DefaultInitVector<glm::ivec4> tetList;
  DefaultInitVector<glm::uvec4> conTet; ///< per face, the neighbour: kNoTet at the boundary (MeshView)
  std::vector<uint64_t> extFaces;       ///< (tet << 2 | face), 64-bit: tets past 2^30 take more than 32
  std::vector<uint32_t> zeroVolume;     ///< empty when no tet has zero volume; the host's (the records hold it too)
  std::vector<float> cellScalars;       ///< per tet with cell scalars, else empty
  /// tetList, conTet and extFaces encoded (buildCompactTopology): what the backends hold
  /// and the rays read in their place.
  CompactTopology compact;
  LayoutStats stats;
  LayoutFrame frame;
  Identity id;        ///< new for every layout built: geometry and connectivity
  Identity scalarsId; ///< new whenever the scalars change (built, or updateScalars)

  Layout() = default;
  Layout(Layout&&) = default;
  Layout& operator=(Layout&&) = default;
  Layout(const Layout&) = delete;
  Layout& operator=(const Layout&) = delete;

  /// Bytes of what a backend holds on the device for the mesh: vertList, the compact
  /// topology and the cell scalars.
  std::size_t bytes() const;
  double bytesPerTet() const { return stats.numTets ? double(bytes()) / double(stats.numTets) : 0.0; }
  /// Bytes of every array above, tetList, conTet and extFaces included (the host's).
  std::size_t hostBytes() const;
  /// Every array, for the host.
  MeshView view() const;
  /// What a frame's stages read (MeshView): the host's arrays less tetList, conTet,
  /// extFaces and the zero-volume bitset, as a backend's device view.
  MeshView frameView() const;
};

/// Largest extent of a mesh along an axis: lengths along its rays (in world units, as
/// the transfer function's unit distance measures them) stay below float's maximum.
constexpr double kMaxExtent = 1e38;

/// The frame of a layout whose points (world coordinates less `origin`) lie within
/// [lo, hi]: the scale as LayoutFrame says, its bounds left for the caller to set once
/// the points are in it. Throws vfray::Error for an extent beyond kMaxExtent.
LayoutFrame layoutFrame(const glm::dvec3& lo, const glm::dvec3& hi, const glm::dvec3& origin);

/// Validates the input and builds the layout in parallel, in time about linear in the
/// tets (only the boundary faces are sorted). Throws vfray::Error naming the problem (and
/// the first offending point or cell) for NaN or infinite coordinates or scalars,
/// out-of-range ids, a vertex repeated in a tet, a face shared by more than two tets, an
/// empty mesh, neither or both of scalars and cellScalars, an extent beyond kMaxExtent,
/// or more boundary faces than 32-bit counts hold; before anything is read or allocated,
/// for more than kMaxTets tets or more points than 32-bit vertex ids address.
Layout buildLayout(const MeshArrays& mesh);

/// Replaces the scalars of a layout (same geometry, another array or component): `count`
/// values, per point when the layout has point scalars, per tet when it has cell
/// scalars. O(n); renews scalarsId and keeps id, so a backend moves only the scalars.
/// Throws vfray::Error (the layout unchanged) for a wrong count or a NaN or infinite
/// value.
void updateScalars(Layout& layout, const float* values, std::size_t count);

} // namespace vfray
