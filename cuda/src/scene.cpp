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

class Reader
{
public:
  explicit Reader(const std::string& path)
    : Path(path)
    , In(path, std::ios::binary)
  {
    if (!In)
      throw Error("snapshot: cannot open '" + path + "'");
    In.seekg(0, std::ios::end);
    Remaining = uint64_t(In.tellg());
    In.seekg(0);
  }
  template <typename T>
  T get()
  {
    T v;
    bytes(&v, sizeof(T));
    return v;
  }
  template <typename T>
  void array(std::vector<T>& v, uint64_t count, const char* what)
  {
    if (count > Remaining / sizeof(T))
      throw Error("snapshot: '" + Path + "' is truncated in " + what);
    v.resize(count);
    bytes(v.data(), count * sizeof(T));
  }
  void bytes(void* p, uint64_t n)
  {
    if (n > Remaining)
      throw Error("snapshot: '" + Path + "' is truncated");
    In.read(static_cast<char*>(p), std::streamsize(n));
    Remaining -= n;
    if (!In)
      throw Error("snapshot: read from '" + Path + "' failed");
  }
  uint64_t remaining() const { return Remaining; }

private:
  std::string Path;
  std::ifstream In;
  uint64_t Remaining = 0;
};

void putVec(Writer& w, const glm::dvec3& v)
{
  w.put(v.x);
  w.put(v.y);
  w.put(v.z);
}

glm::dvec3 getVec(Reader& r)
{
  glm::dvec3 v;
  v.x = r.get<double>();
  v.y = r.get<double>();
  v.z = r.get<double>();
  return v;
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
  static_assert(sizeof(ColorPoint) == 16 && sizeof(OpacityPoint) == 8);
  Reader r(path);
  char magic[8];
  r.bytes(magic, sizeof(magic));
  if (std::memcmp(magic, kMagic, sizeof(kMagic)) != 0)
    throw Error("snapshot: '" + path + "' is not a VF-Ray snapshot");
  const uint32_t version = r.get<uint32_t>();
  if (version != kPointScalars && version != kCellScalars)
    throw Error(
      "snapshot: '" + path + "' has version " + std::to_string(version) + ", this build reads versions 1 and 2");
  const bool cells = version == kCellScalars;
  Scene s;
  const uint64_t np = r.get<uint64_t>();
  const uint64_t nt = r.get<uint64_t>();
  // Bytes per point and per tet: a float scalar goes with each point or each tet.
  if (np > r.remaining() / (cells ? 12 : 16) || nt > r.remaining() / (cells ? 36 : 32))
    throw Error("snapshot: '" + path + "' is truncated (header claims more data than the file holds)");
  r.array(s.mesh.points, 3 * np, "points");
  if (cells)
    r.array(s.mesh.cellScalars, nt, "cell scalars");
  else
    r.array(s.mesh.scalars, np, "scalars");
  r.array(s.mesh.tets, 4 * nt, "tets");
  r.array(s.tf.color, r.get<uint32_t>(), "colour points");
  r.array(s.tf.opacity, r.get<uint32_t>(), "opacity points");
  s.tf.unitDistance = r.get<float>();
  s.camera.position = getVec(r);
  s.camera.focalPoint = getVec(r);
  s.camera.viewUp = getVec(r);
  s.camera.viewAngle = r.get<double>();
  s.camera.parallelScale = r.get<double>();
  s.camera.parallel = r.get<uint32_t>() != 0;
  s.camera.width = int(r.get<uint32_t>());
  s.camera.height = int(r.get<uint32_t>());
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
