// Scene snapshots (format in vfray/scene.h) and the helpers that build the acceptance
// scenes' camera and transfer function.
#include "vfray/scene.h"
#include "vfray/error.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <limits>

namespace vfray
{
namespace
{
constexpr char kMagic[8] = { 'V', 'F', 'R', 'A', 'Y', 'S', 'N', 'P' };
constexpr uint32_t kPointScalars = 1; // version 1: one scalar per point
constexpr uint32_t kCellScalars = 2;  // version 2: one scalar per tet

class Writer
{
public:
  explicit Writer(const std::string& path)
    : Path(path)
    , Out(path, std::ios::binary)
  {
    if (!Out)
      throw Error("snapshot: cannot open '" + path + "' for writing");
  }
  template <typename T>
  void put(const T& v)
  {
    bytes(&v, sizeof(T));
  }
  template <typename T>
  void array(const std::vector<T>& v)
  {
    bytes(v.data(), v.size() * sizeof(T));
  }
  void bytes(const void* p, std::size_t n)
  {
    Out.write(static_cast<const char*>(p), std::streamsize(n));
    if (!Out)
      throw Error("snapshot: write to '" + Path + "' failed");
  }

private:
  std::string Path;
  std::ofstream Out;
};

/// Reads a snapshot's fields in order. Every count is checked against the bytes left
/// before anything is allocated for it, so a file cut short or corrupt is refused with
/// what it claims and what it holds, and memory never exceeds what the file justifies.
class Reader
{
public:
  Reader(std::istream& in, const std::string& name)
    : Path(name)
    , In(in)
  {
    const std::istream::pos_type start = In.tellg();
    In.seekg(0, std::ios::end);
    const std::istream::pos_type end = In.tellg();
    In.seekg(start);
    if (!In || start < 0 || end < start)
      throw Error(
        "snapshot: cannot tell the size of '" + name + "' (a snapshot is read from a file or a seekable stream)");
    Remaining = uint64_t(end - start);
  }
  /// Throws "snapshot: 'NAME' " + what.
  [[noreturn]] void fail(const std::string& what) const { throw Error("snapshot: '" + Path + "' " + what); }
  template <typename T>
  T get(const char* what)
  {
    T v;
    if (sizeof(T) > Remaining)
      fail("is truncated: it ends at byte " + std::to_string(Offset + Remaining) + " in " + what + " (" +
        std::to_string(sizeof(T)) + " bytes at byte " + std::to_string(Offset) + "); " + kRewrite);
    bytes(&v, sizeof(T));
    return v;
  }
  /// `count` elements, with `after` bytes that must still follow them.
  template <typename T>
  void array(std::vector<T>& v, uint64_t count, const char* what, uint64_t after)
  {
    if (Remaining < after || count > (Remaining - after) / sizeof(T))
      fail("is truncated or corrupt: at byte " + std::to_string(Offset) + " it gives " + std::to_string(count) + " " +
        what + " (" + std::to_string(sizeof(T)) + " bytes each), which with the " + std::to_string(after) +
        " bytes that follow them take " + std::to_string(count * sizeof(T) + after) + ", but " +
        std::to_string(Remaining) + " are left; " + kRewrite);
    v.resize(count);
    bytes(v.data(), count * sizeof(T));
  }
  void bytes(void* p, uint64_t n)
  {
    In.read(static_cast<char*>(p), std::streamsize(n));
    if (!In)
      fail("could not be read at byte " + std::to_string(Offset) + " (an input error)");
    Remaining -= n;
    Offset += n;
  }
  uint64_t remaining() const { return Remaining; }
  uint64_t offset() const { return Offset; }

  static constexpr const char* kRewrite = "write the snapshot again (vfray-convert -o, vfray-bench --save-snapshot)";

private:
  std::string Path;
  std::istream& In;
  uint64_t Remaining = 0;
  uint64_t Offset = 0;
};

void putVec(Writer& w, const glm::dvec3& v)
{
  w.put(v.x);
  w.put(v.y);
  w.put(v.z);
}

glm::dvec3 getVec(Reader& r, const char* what)
{
  glm::dvec3 v;
  v.x = r.get<double>(what);
  v.y = r.get<double>(what);
  v.z = r.get<double>(what);
  return v;
}

/// An image size as the camera holds it (int).
int getSize(Reader& r, const char* what)
{
  const uint32_t v = r.get<uint32_t>(what);
  if (v > uint32_t(std::numeric_limits<int>::max()))
    r.fail("has " + std::string(what) + " " + std::to_string(v) + " at byte " + std::to_string(r.offset() - 4) +
      ", past the limit of " + std::to_string(std::numeric_limits<int>::max()) + " pixels: it is corrupt; " +
      Reader::kRewrite);
  return int(v);
}
} // namespace

void writeSnapshot(const std::string& path, const Scene& s)
{
  const HostMesh& m = s.mesh;
  const bool cells = !m.cellScalars.empty();
  if (m.points.size() % 3 != 0 || m.tets.size() % 4 != 0 || (cells && !m.scalars.empty()) ||
    (cells ? m.cellScalars.size() != m.numTets() : m.scalars.size() != m.numPoints()))
    throw Error("snapshot: inconsistent mesh arrays");
  Writer w(path);
  w.bytes(kMagic, sizeof(kMagic));
  w.put(cells ? kCellScalars : kPointScalars);
  w.put(uint64_t(m.numPoints()));
  w.put(uint64_t(m.numTets()));
  w.array(m.points);
  w.array(cells ? m.cellScalars : m.scalars);
  w.array(m.tets);
  w.put(uint32_t(s.tf.color.size()));
  w.array(s.tf.color);
  w.put(uint32_t(s.tf.opacity.size()));
  w.array(s.tf.opacity);
  w.put(s.tf.unitDistance);
  putVec(w, s.camera.position);
  putVec(w, s.camera.focalPoint);
  putVec(w, s.camera.viewUp);
  w.put(s.camera.viewAngle);
  w.put(s.camera.parallelScale);
  w.put(uint32_t(s.camera.parallel ? 1 : 0));
  w.put(uint32_t(s.camera.width));
  w.put(uint32_t(s.camera.height));
}

Scene readSnapshot(const std::string& path)
{
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw Error("snapshot: cannot open '" + path + "'");
  return readSnapshot(in, path);
}

Scene readSnapshot(std::istream& in, const std::string& path)
{
  static_assert(sizeof(ColorPoint) == 16 && sizeof(OpacityPoint) == 8);
  Reader r(in, path);
  char magic[8];
  if (r.remaining() < sizeof(magic))
    r.fail("is not a VF-Ray snapshot: " + std::to_string(r.remaining()) + " bytes, fewer than its 8-byte magic");
  r.bytes(magic, sizeof(magic));
  if (std::memcmp(magic, kMagic, sizeof(kMagic)) != 0)
    r.fail("is not a VF-Ray snapshot (its first 8 bytes are not \"VFRAYSNP\")");
  const uint32_t version = r.get<uint32_t>("the version");
  if (version != kPointScalars && version != kCellScalars)
    r.fail("has version " + std::to_string(version) + ", this build reads versions 1 and 2");
  const bool cells = version == kCellScalars;
  Scene s;
  const uint64_t np = r.get<uint64_t>("the point count");
  const uint64_t nt = r.get<uint64_t>("the tet count");
  // The layout's limits, before the sizes below are computed from the counts (which
  // then cannot overflow).
  if (np > kMaxPoints)
    r.fail("gives " + std::to_string(np) + " points, past the layout's limit of " + std::to_string(kMaxPoints) +
      ": its header is corrupt; " + Reader::kRewrite);
  if (nt > kMaxTets)
    r.fail("gives " + std::to_string(nt) + " tets, past the layout's limit of " + std::to_string(kMaxTets) +
      ": its header is corrupt; " + Reader::kRewrite);
  // The transfer function's counts, unit distance and camera (with no transfer
  // function points): what follows the mesh at least.
  constexpr uint64_t kTail = 4 + 4 + 4 + 11 * 8 + 3 * 4;
  // Bytes per point and per tet: a float scalar goes with each point or each tet.
  const uint64_t mesh = np * (cells ? 12 : 16) + nt * (cells ? 36 : 32);
  if (mesh + kTail > r.remaining())
    r.fail("is truncated or corrupt: its header gives " + std::to_string(np) + " points and " + std::to_string(nt) +
      " tets, which take " + std::to_string(mesh) + " bytes and the scene's " + std::to_string(kTail) + " more, but " +
      std::to_string(r.remaining()) + " bytes follow the header; " + Reader::kRewrite);
  r.array(s.mesh.points, 3 * np, "point coordinates", 0);
  if (cells)
    r.array(s.mesh.cellScalars, nt, "cell scalars", 0);
  else
    r.array(s.mesh.scalars, np, "point scalars", 0);
  r.array(s.mesh.tets, 4 * nt, "tet point ids", 0);
  const uint32_t nc = r.get<uint32_t>("the colour point count");
  r.array(s.tf.color, nc, "colour points", kTail - 4);
  const uint32_t no = r.get<uint32_t>("the opacity point count");
  // Every count read: the file must end where the fields end. (A count that is wrong
  // but fits in the file would otherwise show as a misplaced field further on.)
  const uint64_t rest = 8 * uint64_t(no) + kTail - 8, size = r.offset() + r.remaining(), want = r.offset() + rest;
  if (r.remaining() != rest)
    r.fail(std::string(want > size ? "is truncated or corrupt" : "is corrupt") + ": its counts (" + std::to_string(np) +
      " points, " + std::to_string(nt) + " tets, " + std::to_string(nc) + " colour and " + std::to_string(no) +
      " opacity points) make a version-" + std::to_string(version) + " snapshot of " + std::to_string(want) +
      " bytes, but the file has " + std::to_string(size) + "; " + Reader::kRewrite);
  r.array(s.tf.opacity, no, "opacity points", kTail - 8);
  s.tf.unitDistance = r.get<float>("the unit distance");
  s.camera.position = getVec(r, "the camera position");
  s.camera.focalPoint = getVec(r, "the focal point");
  s.camera.viewUp = getVec(r, "the view up");
  s.camera.viewAngle = r.get<double>("the view angle");
  s.camera.parallelScale = r.get<double>("the parallel scale");
  const uint32_t parallel = r.get<uint32_t>("the projection");
  if (parallel > 1)
    r.fail("has projection " + std::to_string(parallel) + " at byte " + std::to_string(r.offset() - 4) +
      " (0 perspective, 1 parallel): it is corrupt; " + Reader::kRewrite);
  s.camera.parallel = parallel == 1;
  s.camera.width = getSize(r, "image width");
  s.camera.height = getSize(r, "image height");
  return s;
}

void meshBounds(const HostMesh& m, double b[6])
{
  for (int k = 0; k < 3; ++k)
  {
    b[2 * k] = std::numeric_limits<double>::infinity();
    b[2 * k + 1] = -std::numeric_limits<double>::infinity();
  }
  for (std::size_t i = 0; i < m.numPoints(); ++i)
    for (int k = 0; k < 3; ++k)
    {
      b[2 * k] = std::min(b[2 * k], double(m.points[3 * i + k]));
      b[2 * k + 1] = std::max(b[2 * k + 1], double(m.points[3 * i + k]));
    }
}

CameraDesc orbitCamera(
  const HostMesh& mesh, double azimuthDeg, double elevationDeg, double viewAngle, int width, int height)
{
  double b[6];
  meshBounds(mesh, b);
  return orbitCamera(b, azimuthDeg, elevationDeg, viewAngle, width, height);
}

CameraDesc orbitCamera(
  const double bounds[6], double azimuthDeg, double elevationDeg, double viewAngle, int width, int height)
{
  CameraDesc cam;
  cam.width = width;
  cam.height = height;
  cam = resetCamera(cam, bounds);
  cam.viewAngle = viewAngle;
  cam = azimuth(cam, azimuthDeg);
  return elevation(cam, elevationDeg);
}

TransferFunction rainbowTF(float smin, float smax, float maxOpacity, float unitDistance)
{
  TransferFunction tf;
  const float mid = 0.5f * (smin + smax);
  tf.color = { { smin, 0.2f, 0.2f, 1.0f }, { mid, 0.2f, 1.0f, 0.2f }, { smax, 1.0f, 0.2f, 0.2f } };
  tf.opacity = { { smin, 0.0f }, { smax, maxOpacity } };
  tf.unitDistance = unitDistance;
  return tf;
}

TransferFunction bandTF(float smin, float smax, float lo, float hi, float opacity, float unitDistance)
{
  TransferFunction tf = rainbowTF(smin, smax, 0.0f, unitDistance);
  const float q = 0.25f * (hi - lo);
  tf.opacity = { { lo, 0.0f }, { lo + q, opacity }, { hi - q, opacity }, { hi, 0.0f } };
  return tf;
}

} // namespace vfray
