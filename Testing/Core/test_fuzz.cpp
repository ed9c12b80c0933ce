// Property-based tests of buildLayout and the renderer: random meshes (structured grids
// mapped, jittered until they tangle, folded; tet soups with repeated, out-of-range and
// shared ids; flattened, inverted and duplicated tets; NaN coordinates and scalars),
// random point or cell scalars, random transfer functions (steps, zero and opaque
// ranges, unit distances from 1e-3 to 1e3) and random cameras (outside, inside, on a
// vertex, on a face, parallel). Each case ends in a vfray::Error with a message, or an
// image with no NaN and alpha in [0, 1] that, where the reference applies (a mesh with no
// folded face), is within the reference's bound at every pixel. Never a crash or a hang.
//
// The seeds are fixed: VFRAY_FUZZ_CASES cases (default 300) from VFRAY_FUZZ_SEED (default
// 1), and the seeds of faults that longer runs found; a long run on demand, e.g.
// VFRAY_FUZZ_CASES=100000 test_fuzz.
#include "render_test_util.h"

#include "vfray/error.h"
#include "vfray/generate.h"
#include "vfray/layout.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <map>
#include <random>
#include <string>

namespace
{

std::size_t envOr(const char* name, std::size_t fallback)
{
  const char* v = std::getenv(name);
  return v && *v ? std::size_t(std::strtoull(v, nullptr, 10)) : fallback;
}

/// An error message with its numbers as '#', cut after 70 characters: its kind.
std::string kindOf(const std::string& message)
{
  std::string k;
  for (char ch : message)
    if (!std::isdigit(static_cast<unsigned char>(ch)))
      k += ch;
    else if (k.empty() || k.back() != '#')
      k += '#';
  return k.substr(0, 70);
}

struct Case
{
  vfray::Scene scene;
  std::string what; ///< how it was made, for the failure message
  /// A perspective eye inside, on a vertex or on a face, which may sit in cells that
  /// overlap: the renderer follows the layer of the one tet it starts in, the reference
  /// every cell holding the point.
  bool eyeInMesh = false;
};

Case makeCase(uint64_t seed)
{
  std::mt19937_64 rng(seed);
  auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  auto pick = [&](int n) { return int(std::uniform_int_distribution<int>(0, n - 1)(rng)); };
  auto chance = [&](double p) { return uniform(0.0, 1.0) < p; };
  Case c;
  vfray::HostMesh& m = c.scene.mesh;
  if (chance(0.6))
  {
    const int n = 1 + pick(4);
    const vfray::HexSplit split = chance(0.5) ? vfray::HexSplit::Six : vfray::HexSplit::Five;
    const int map = pick(3);
    const vfray::GridMap maps[3] = { vfray::unitCube, vfray::cShell, vfray::foldedCube };
    m = vfray::structuredTets(
      n, n, n, split, maps[map], [](const glm::dvec3& p) { return std::sin(3.0 * p.x) + p.y * p.z; });
    c.what = "grid n=" + std::to_string(n) + " map " + std::to_string(map);
    if (chance(0.4))
    {
      const double amount = uniform(0.0, 0.8) / n; // up to most of a cell: tangles
      for (float& x : m.points)
        x = float(x + uniform(-amount, amount));
      c.what += " jittered";
    }
  }
  else
  {
    const int np = 4 + pick(30), nt = 1 + pick(20);
    for (int i = 0; i < 3 * np; ++i)
      m.points.push_back(float(uniform(-1.0, 1.0)));
    for (int i = 0; i < np; ++i)
      m.scalars.push_back(float(uniform(-2.0, 2.0)));
    const bool repeats = chance(0.1); // else four distinct points a tet
    for (int t = 0; t < nt; ++t)
    {
      int64_t v[4];
      for (int k = 0; k < 4; ++k)
        do
          v[k] = pick(np);
        while (!repeats && std::find(v, v + k, v[k]) != v + k);
      m.tets.insert(m.tets.end(), v, v + 4);
    }
    c.what = "soup " + std::to_string(np) + " points " + std::to_string(nt) + " tets";
  }
  const std::size_t np = m.numPoints(), nt = m.numTets();
  // Degenerate and hostile edits.
  if (chance(0.15) && nt > 0)
  {
    const std::size_t t = std::size_t(pick(int(nt)));
    for (int k = 0; k < 3; ++k) // the apex onto its base's centroid: zero volume
      m.points[3 * std::size_t(m.tets[4 * t + 3]) + std::size_t(k)] =
        (m.points[3 * std::size_t(m.tets[4 * t]) + std::size_t(k)] +
          m.points[3 * std::size_t(m.tets[4 * t + 1]) + std::size_t(k)] +
          m.points[3 * std::size_t(m.tets[4 * t + 2]) + std::size_t(k)]) /
        3.0f;
    c.what += " flattened";
  }
  if (chance(0.15) && nt > 0)
  {
    const std::size_t t = std::size_t(pick(int(nt)));
    std::swap(m.tets[4 * t], m.tets[4 * t + 1]);
    c.what += " inverted";
  }
  if (chance(0.1) && nt > 0)
  {
    const std::size_t t = std::size_t(pick(int(nt)));
    for (int k = 0; k < 4; ++k)
      m.tets.push_back(m.tets[4 * t + std::size_t(k)]);
    c.what += " duplicated";
  }
  if (chance(0.03))
  {
    m.points[std::size_t(pick(int(3 * np)))] = NAN;
    c.what += " NaN point";
  }
  if (chance(0.03))
  {
    m.tets[std::size_t(pick(int(m.tets.size())))] = chance(0.5) ? -1 : int64_t(np);
    c.what += " bad id";
  }
  if (chance(0.3))
  {
    m.cellScalars.clear();
    for (std::size_t t = 0; t < m.numTets(); ++t)
      m.cellScalars.push_back(float(uniform(-2.0, 2.0)));
    m.scalars.clear();
    c.what += " cell scalars";
  }
  if (chance(0.03))
  {
    std::vector<float>& s = m.scalars.empty() ? m.cellScalars : m.scalars;
    s[std::size_t(pick(int(s.size())))] = NAN;
    c.what += " NaN scalar";
  }

  // The transfer function: 1 to 5 points each, sometimes two at one scalar (a step).
  vfray::TransferFunction& tf = c.scene.tf;
  float s = float(uniform(-2.5, 0.0));
  for (int k = 0, n = 1 + pick(5); k < n; ++k)
  {
    tf.color.push_back({ s, float(uniform(0, 1)), float(uniform(0, 1)), float(uniform(0, 1)) });
    s += chance(0.2) ? 0.0f : float(uniform(0.1, 1.5));
  }
  s = float(uniform(-2.5, 0.0));
  for (int k = 0, n = 1 + pick(5); k < n; ++k)
  {
    tf.opacity.push_back({ s, chance(0.2) ? 0.0f : float(uniform(0, 1)) });
    s += chance(0.2) ? 0.0f : float(uniform(0.1, 1.5));
  }
  tf.unitDistance = float(std::pow(10.0, uniform(-3.0, 3.0)));

  // The camera: 20 x 20 pixels, outside, inside, on a vertex or on a face's centroid.
  vfray::CameraDesc& cam = c.scene.camera;
  cam.width = cam.height = 20;
  cam.viewAngle = uniform(10.0, 80.0);
  double bounds[6];
  vfray::meshBounds(m, bounds);
  const glm::dvec3 lo(bounds[0], bounds[2], bounds[4]), hi(bounds[1], bounds[3], bounds[5]);
  const glm::dvec3 centre = 0.5 * (lo + hi);
  const double size = std::isfinite(glm::length(hi - lo)) ? std::max(glm::length(hi - lo), 1e-3) : 1.0;
  const int where = pick(4);
  glm::dvec3 eye;
  if (where == 0 || !std::isfinite(size))
    eye = centre + size * glm::normalize(glm::dvec3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)) + 1e-9) * 2.0;
  else if (where == 1)
    eye = glm::dvec3(uniform(lo.x, hi.x), uniform(lo.y, hi.y), uniform(lo.z, hi.z));
  else
  {
    const std::size_t t = std::size_t(pick(int(std::max<std::size_t>(m.numTets(), 1))));
    glm::dvec3 v[3];
    for (int k = 0; k < 3; ++k)
    {
      const int64_t id = m.numTets() ? m.tets[4 * t + std::size_t(k)] : 0;
      const std::size_t p = id >= 0 && std::size_t(id) < np ? std::size_t(id) : 0;
      v[k] = glm::dvec3(m.points[3 * p], m.points[3 * p + 1], m.points[3 * p + 2]);
    }
    eye = where == 2 ? v[0] : (v[0] + v[1] + v[2]) / 3.0;
  }
  cam.position = eye;
  cam.focalPoint = centre + glm::dvec3(uniform(-0.1, 0.1), uniform(-0.1, 0.1), uniform(-0.1, 0.1)) * size;
  if (glm::length(cam.focalPoint - cam.position) < 1e-6 * size || !std::isfinite(glm::length(cam.position)))
    cam.focalPoint = cam.position + glm::dvec3(0.3, 0.2, 1.0);
  cam.viewUp = glm::dvec3(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
  cam.parallel = chance(0.2);
  cam.parallelScale = 0.5 * size;
  c.what += " camera " + std::to_string(where) + (cam.parallel ? " parallel" : "");
  c.eyeInMesh = where != 0 && std::isfinite(size) && !cam.parallel;
  return c;
}

} // namespace

TEST(Fuzz, EveryCaseIsAnImageOrAnError)
{
  const std::size_t cases = envOr("VFRAY_FUZZ_CASES", 300), first = envOr("VFRAY_FUZZ_SEED", 1);
  std::size_t errors = 0, images = 0, tangled = 0, compared = 0, overlapping = 0; // pixels for the last two
  std::map<std::string, std::size_t> kinds;                                       // errors by message, numbers left out
  double worst = 0.0;
  std::string worstCase;
  // And the seeds of faults found by longer runs, fixed since: 34 and 267 (a parallel
  // ray's pieces behind the view plane, face schedule), 747 (an eye on a tet's face
  // inside another tet of a soup took the first tet's scalar).
  std::vector<uint64_t> seeds;
  for (std::size_t k = 0; k < cases; ++k)
    seeds.push_back(first + k);
  for (uint64_t found : { 34, 267, 747 })
    if (found < first || found >= first + cases)
      seeds.push_back(found);
  for (const uint64_t seed : seeds)
  {
    const Case c = makeCase(seed);
    SCOPED_TRACE("seed " + std::to_string(seed) + ": " + c.what);
    vfray::Image img;
    vfref::Image ref;
    std::size_t folded = 0;
    try
    {
      const vfray::Layout layout = vfray::buildLayout(vfray::arraysOf(c.scene.mesh));
      folded = layout.stats.numFoldedFaces;
      // The reference takes point scalars: cells on points of their own, at their values.
      vfray::Scene refScene = c.scene;
      if (!c.scene.mesh.cellScalars.empty())
        refScene.mesh = vfray::splitCells(c.scene.mesh, c.scene.mesh.cellScalars);
      ref = vfref::render(refScene);
      const vfray::TFTable tf(c.scene.tf);
      img = vfray_test::renderLayout(
        layout, tf, vfray::Camera::fromDesc(c.scene.camera), vfray::RenderOptions{}, nullptr, &ref.overlaps);
      // The OpenMP backend's packets against its rays one at a time: bit for bit.
      if (vfray_test::testBackend() != vfray::Backend::CUDA && !std::getenv("VFRAY_TEST_SCHEDULE"))
      {
        vfray::RenderOptions single;
        single.packets = false;
        vfray::Image one;
        vfray::OpenMPRenderer().render(layout, tf, vfray::Camera::fromDesc(c.scene.camera), single, one);
        EXPECT_EQ(vfray_test::flat(img), vfray_test::flat(one)) << "packets and one ray at a time differ";
        EXPECT_EQ(img.depth, one.depth);
      }
    }
    catch (const vfray::Error& e)
    {
      EXPECT_GT(std::string(e.what()).size(), 10u) << "an error should say what is wrong";
      ++errors;
      ++kinds[kindOf(e.what())];
      continue;
    }
    ++images;
    std::size_t bad = 0;
    for (const glm::vec4& p : img.rgba)
      bad += std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && p.w >= 0.0f && p.w <= 1.0f ? 0 : 1;
    EXPECT_EQ(bad, 0u) << "pixels not finite or alpha outside [0, 1]";

    tangled += folded ? 1 : 0;
    // Where cells overlap along a ray (a tangled mesh, a soup, segments tied at the
    // start), both take the largest scalar of the cells holding each point; but from an
    // eye in the mesh the renderer follows one cell's layer (Case::eyeInMesh): there
    // those pixels are left out.
    double d = 0.0;
    std::size_t pixels = 0;
    for (std::size_t p = 0; p < img.rgba.size(); ++p)
    {
      if (ref.overlaps[p] > 0 && c.eyeInMesh)
      {
        ++overlapping;
        continue;
      }
      ++pixels;
      for (int k = 0; k < 4; ++k)
        d = std::max(d, std::fabs(double(img.rgba[p][k]) - ref.rgba[4 * p + std::size_t(k)]));
    }
    compared += pixels;
    if (d > worst)
    {
      worst = d;
      worstCase = "seed " + std::to_string(seed) + ": " + c.what;
    }
    // Float geometry against double, and the Exact mode's own error (~1e-6).
    EXPECT_LE(d, 2e-3) << "a pixel differs from the reference by " << d;
  }
  std::printf(
    "%zu cases from seed %zu: %zu errors, %zu images (%zu of tangled meshes); %zu pixels against the "
    "reference, %zu where cells overlap seen from an eye in the mesh left out; largest difference %.3g (%s)\n",
    seeds.size(), first, errors, images, tangled, compared, overlapping, worst, worstCase.c_str());
  for (const auto& k : kinds)
    std::printf("  %5zu x %s\n", k.second, k.first.c_str());
  EXPECT_GT(images, cases / 2) << "most cases should draw";
  EXPECT_GT(errors, 0u) << "some cases should be refused";
}
