// The screen footprint (RenderOptions::cullFootprint): faces wholly behind the eye or
// beside the view are culled in stage 1, and a face reaching behind a perspective eye
// is bounded by the pixels that can see it instead of the whole screen. Each scene is
// rendered with and without, and the images must be the same bit for bit: the faces and
// pixels dropped are only those no used entry comes from (an entry behind a perspective
// eye is dropped, and tracePixel skips those), so every pixel sorts and traces the same
// entries. The work saved is measured as stage 3a's entry tests (boxPixels).
#include "render_test_util.h"

#include "vfray/frame.h"
#include "vfray/generate.h"

#include <cstdio>
#include <random>

namespace
{
using vfray_test::renderLayout;

struct Work
{
  vfray::RenderStats on, off;
};

vfray::TransferFunction sceneTF(const vfray::HostMesh& mesh)
{
  const auto range = std::minmax_element(mesh.scalars.begin(), mesh.scalars.end());
  return vfray::rainbowTF(*range.first, *range.second, 0.8f, 0.3f);
}

/// Renders with the footprint culled and not; the images (RGBA and depth) must be
/// identical, and so must the rays hit and the traversal's steps.
Work expectSameImage(
  const vfray::Layout& layout, const vfray::TFTable& tf, const vfray::CameraDesc& desc, const char* name)
{
  SCOPED_TRACE(name);
  const vfray::Camera cam = vfray::Camera::fromDesc(desc);
  Work w;
  vfray::RenderOptions opt;
  opt.cullFootprint = true;
  const vfray::Image a = renderLayout(layout, tf, cam, opt, &w.on);
  opt.cullFootprint = false;
  const vfray::Image b = renderLayout(layout, tf, cam, opt, &w.off);
  EXPECT_EQ(vfray_test::flat(a), vfray_test::flat(b));
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(w.on.raysHit, w.off.raysHit);
  EXPECT_EQ(w.on.tetSteps, w.off.tetSteps);
  EXPECT_EQ(w.on.eyeInside, w.off.eyeInside);
  EXPECT_LE(w.on.visibleFaces, w.off.visibleFaces);
  EXPECT_LE(w.on.boxPixels, w.off.boxPixels);
  std::printf("%s: visible faces %zu / %zu, box pixels %zu / %zu (culled / not), rays hit %zu%s\n", name,
    w.on.visibleFaces, w.off.visibleFaces, w.on.boxPixels, w.off.boxPixels, w.on.raysHit,
    w.on.eyeInside ? ", eye inside" : "");
  return w;
}

Work expectSameImage(const vfray::Scene& s, const char* name)
{
  const vfray::Layout layout = vfray::buildLayout(vfray::arraysOf(s.mesh));
  return expectSameImage(layout, vfray::TFTable(s.tf), s.camera, name);
}

/// The default scene (the C shell: radius 0.5 to 1, 270 degrees, height -0.5 to 0.5)
/// with a camera looking from `eye` towards `at`.
vfray::Scene shellScene(const glm::dvec3& eye, const glm::dvec3& at, double viewAngle, int size = 64)
{
  vfray::Scene s;
  s.mesh = vfray::defaultSceneMesh(6);
  s.tf = sceneTF(s.mesh);
  s.camera.position = eye;
  s.camera.focalPoint = at;
  s.camera.viewUp = { 0.0, 0.0, 1.0 };
  s.camera.viewAngle = viewAngle;
  s.camera.width = s.camera.height = size;
  return s;
}

vfray::Scene orbitScene(int size = 64)
{
  vfray::Scene s;
  s.mesh = vfray::defaultSceneMesh(6);
  s.tf = sceneTF(s.mesh);
  s.camera = vfray::orbitCamera(s.mesh, 30.0, 20.0, 30.0, size, size);
  return s;
}

/// The camera moved by `offset` (position and focal point).
vfray::CameraDesc panned(vfray::CameraDesc c, const glm::dvec3& offset)
{
  c.position += offset;
  c.focalPoint += offset;
  return c;
}

glm::dvec3 rightOf(const vfray::CameraDesc& c)
{
  return glm::normalize(glm::cross(c.focalPoint - c.position, c.viewUp));
}

} // namespace

// The eye in the shell's hole, the inner wall all around it: the faces beside and
// behind the eye each had the whole screen.
TEST(Footprint, EyeInsideTheHole)
{
  const Work w = expectSameImage(shellScene({ 0.0, 0.0, 0.05 }, { -0.3, 0.5, 0.0 }, 70.0), "eye in the hole");
  EXPECT_FALSE(w.on.eyeInside);
  EXPECT_GT(w.on.raysHit, 0u);
  EXPECT_LT(w.on.boxPixels * 4, w.off.boxPixels);
}

// The eye inside the wall (in a tet), looking partly across the hole: traced from the
// eye's tet, re-entering through the inner wall, whose faces beside the eye reach
// behind it.
TEST(Footprint, EyeInsideTheMesh)
{
  const glm::dvec3 eye(0.7386, 0.1302, 0.1); // radius 0.75, 10 degrees
  const double a = 130.0 * 3.14159265358979323846 / 180.0;
  const Work w =
    expectSameImage(shellScene(eye, eye + glm::dvec3(std::cos(a), std::sin(a), -0.1), 70.0), "eye in the mesh");
  EXPECT_TRUE(w.on.eyeInside);
  EXPECT_GT(w.on.entries, 64u * 64u / 8) << "rays should re-enter the mesh";
  EXPECT_LT(w.on.boxPixels * 10, w.off.boxPixels);
}

// The eye close above the top cap, looking along it: the mesh fills the lower half of
// the screen and the cap's faces reach behind the eye.
TEST(Footprint, CameraCloseAboveTheMesh)
{
  const Work w = expectSameImage(shellScene({ 0.0, 0.75, 0.56 }, { -1.0, 0.75, 0.5 }, 50.0), "close above the cap");
  EXPECT_GT(w.on.raysHit, 64u * 64u / 3);
  EXPECT_LT(w.on.boxPixels * 4, w.off.boxPixels);
}

// The orbit camera dollied in: at 0.3 of its distance the mesh overfills the screen
// (faces off it culled, the pixels tested the same); at 0.14 the eye is close above the
// hole, among faces reaching behind it.
TEST(Footprint, CameraCloseMeshOverfillsTheScreen)
{
  for (double f : { 0.3, 0.14 })
  {
    vfray::Scene s = orbitScene();
    s.camera.position = s.camera.focalPoint + f * (s.camera.position - s.camera.focalPoint);
    const Work w = expectSameImage(s, f == 0.3 ? "dollied in to 0.3" : "dollied in to 0.14");
    EXPECT_FALSE(w.on.eyeInside);
    EXPECT_GT(w.on.raysHit, 64u * 64u / 3);
    EXPECT_LT(w.on.visibleFaces * 2, w.off.visibleFaces);
    if (f < 0.3)
    {
      EXPECT_LT(w.on.boxPixels * 10, w.off.boxPixels);
    }
  }
}

// Half the mesh off screen: faces off the left edge are culled in stage 1 (their boxes
// were empty already, so the pixels tested are the same).
TEST(Footprint, MeshPartlyOffScreen)
{
  vfray::Scene s = orbitScene();
  s.camera = panned(s.camera, 0.9 * rightOf(s.camera));
  const Work w = expectSameImage(s, "partly off screen");
  EXPECT_GT(w.on.raysHit, 0u);
  EXPECT_LT(w.on.visibleFaces, w.off.visibleFaces);
}

// Looking away from the mesh: nothing in view, nothing done.
TEST(Footprint, MeshWhollyBehindTheCamera)
{
  vfray::Scene s = orbitScene();
  s.camera.focalPoint = s.camera.position + (s.camera.position - s.camera.focalPoint);
  const Work w = expectSameImage(s, "behind");
  EXPECT_EQ(w.on.raysHit, 0u);
  EXPECT_EQ(w.on.visibleFaces, 0u);
  EXPECT_EQ(w.on.boxPixels, 0u);
  EXPECT_GT(w.off.boxPixels, 0u);
}

// Looking 90 degrees away: the mesh beside the eye, reaching behind it; and 45 degrees
// away: the mesh wholly in front, beside the view.
TEST(Footprint, MeshWhollyOffToTheSide)
{
  for (double degrees : { 90.0, 45.0 })
  {
    vfray::Scene s = orbitScene();
    const glm::dvec3 view = s.camera.focalPoint - s.camera.position;
    const double a = degrees * 3.14159265358979323846 / 180.0;
    s.camera.focalPoint = s.camera.position + std::cos(a) * view + std::sin(a) * glm::length(view) * rightOf(s.camera);
    const Work w = expectSameImage(s, degrees == 90.0 ? "beside the eye" : "beside the view");
    EXPECT_EQ(w.on.raysHit, 0u);
    EXPECT_EQ(w.on.visibleFaces, 0u);
    EXPECT_EQ(w.on.boxPixels, 0u);
    EXPECT_GT(w.off.visibleFaces, 0u);
    if (degrees == 90.0)
    {
      EXPECT_GT(w.off.boxPixels, 0u);
    }
  }
}

// Parallel rays start on the plane through the camera position and are integrated from
// there on, entries behind it included: only side planes cull.
TEST(Footprint, ParallelProjectionPartlyOffScreen)
{
  vfray::Scene s = orbitScene();
  s.camera.parallel = true;
  s.camera = panned(s.camera, 1.0 * rightOf(s.camera) + 0.6 * glm::dvec3(0.0, 0.0, 1.0));
  const Work w = expectSameImage(s, "parallel, partly off screen");
  EXPECT_GT(w.on.raysHit, 0u);
  EXPECT_LT(w.on.visibleFaces, w.off.visibleFaces);
  vfray::Scene inside = orbitScene();
  inside.camera.parallel = true;
  inside.camera.parallelScale = 0.4;
  inside.camera.position = inside.camera.focalPoint + 0.01 * (inside.camera.position - inside.camera.focalPoint);
  const Work v = expectSameImage(inside, "parallel, camera plane through the mesh");
  EXPECT_GT(v.on.raysHit, 0u);
  EXPECT_LT(v.on.visibleFaces, v.off.visibleFaces);
}

// A unit-cube grid seen square on, with pixel centres exactly on the projected
// vertices and edges (parallel: exactly in float; perspective: up to rounding), and
// the view's edges through vertex columns.
TEST(Footprint, PixelCentresOnProjectedVertices)
{
  const vfray::Scene grid = vfray_test::vertexGridScene(glm::dvec3(0.5, 0.5, 2.0));
  const vfray::Layout layout = vfray::buildLayout(vfray::arraysOf(grid.mesh));
  const vfray::TFTable tf(grid.tf);
  auto from = [](const glm::dvec3& eye) { return vfray_test::vertexGridScene(eye).camera; };
  for (const glm::dvec3& shift : vfray_test::vertexGridShifts())
  {
    // The parallel view's pixels of the same size as the perspective ones at distance 1.
    vfray::CameraDesc c = from(glm::dvec3(0.5, 0.5, 3.0) + shift);
    c.parallel = true;
    c.parallelScale = 33.0 / 64.0;
    expectSameImage(layout, tf, c, "parallel, centres on vertices");
    // Perspective with the front face (z = 1) at distance 1.
    expectSameImage(layout, tf, from(glm::dvec3(0.5, 0.5, 2.0) + shift), "perspective, centres on vertices");
    // The eye in the front face's plane, then just inside the cube.
    expectSameImage(layout, tf, from(glm::dvec3(0.5, 0.5, 1.0) + shift), "perspective, eye in a boundary plane");
    expectSameImage(layout, tf, from(glm::dvec3(0.5, 0.5, 0.999) + shift), "perspective, eye just inside");
  }
}

// Every face's box holds every pixel whose ray uses an entry through it, and no face
// such a pixel enters is culled: checked on every pixel of random views, the face
// bounds against the per-pixel test itself.
TEST(Footprint, BoxesHoldEveryUsedEntry)
{
  const vfray::HostMesh mesh = vfray::defaultSceneMesh(4);
  const vfray::Layout layout = vfray::buildLayout(vfray::arraysOf(mesh));
  const vfray::MeshView m = layout.view();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::size_t used = 0, lost = 0, culled = 0, tested = 0, testedOff = 0;
  for (int view = 0; view < 40; ++view)
  {
    vfray::CameraDesc d;
    d.position = glm::dvec3(1.6 * u(rng), 1.6 * u(rng), 0.8 * u(rng));
    d.focalPoint = d.position + glm::dvec3(u(rng), u(rng), 0.5 * u(rng));
    d.viewUp = { 0.0, 0.0, 1.0 };
    d.viewAngle = 40.0 + 40.0 * u(rng);
    d.parallel = view % 4 == 3;
    d.parallelScale = 0.6 + 0.4 * u(rng);
    d.width = 40 + view % 3;
    d.height = 36 + view % 5;
    const vfray::Camera c = vfray::Camera::fromDesc(d);
    for (uint32_t k = 0; k < m.numExtFaces; ++k)
    {
      // The entries come from the layout's own extFaces, the culling and bounds from
      // the compact topology's boundary faces.
      const uint64_t ext = m.extFaces[k];
      const vfray::BoundaryFace& bf = m.topo.boundary[k];
      const bool visible = vfray::faceMayBeVisible(m, c, bf, true);
      const glm::ivec4 box = vfray::faceBounds(m, c, bf, true);
      if (vfray::faceMayBeVisible(m, c, bf, false))
      {
        const glm::ivec4 old = vfray::faceBounds(m, c, bf, false);
        testedOff += std::size_t(std::max(0, old.z - old.x) * std::max(0, old.w - old.y));
      }
      if (visible)
        tested += std::size_t(std::max(0, box.z - box.x) * std::max(0, box.w - box.y));
      for (int j = 0; j < c.height; ++j)
        for (int i = 0; i < c.width; ++i)
        {
          vfray::CrossFace face;
          float t, s;
          if (!vfray::boundaryEntry(m, vfray::rayFrame(c, i, j), ext, face, t, s) || (t < 0.0f && !c.parallel))
            continue;
          ++used;
          culled += visible ? 0 : 1;
          lost += i >= box.x && i < box.z && j >= box.y && j < box.w ? 0 : 1;
        }
    }
  }
  std::printf("used entries %zu, box pixels %zu culled / %zu not\n", used, tested, testedOff);
  EXPECT_GT(used, 10000u);
  EXPECT_EQ(culled, 0u);
  EXPECT_EQ(lost, 0u);
  EXPECT_LT(tested * 2, testedOff);
}

// Random views around and inside the default scene's mesh, perspective and parallel:
// the same image with and without.
TEST(Footprint, RandomCamerasKeepTheImage)
{
  const vfray::HostMesh mesh = vfray::defaultSceneMesh(5);
  const vfray::Layout layout = vfray::buildLayout(vfray::arraysOf(mesh));
  const vfray::TFTable tf(sceneTF(mesh));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::size_t on = 0, off = 0, inside = 0;
  for (int view = 0; view < 48; ++view)
  {
    vfray::CameraDesc d;
    if (view % 3 == 0)
    {
      // Orbit views from near to far.
      d = vfray::orbitCamera(mesh, 180.0 * u(rng), 80.0 * u(rng), 30.0, 40, 40);
      d.position = d.focalPoint + (0.6 + 0.5 * u(rng)) * (d.position - d.focalPoint);
    }
    else
    {
      d.position = glm::dvec3(1.4 * u(rng), 1.4 * u(rng), 0.7 * u(rng));
      d.focalPoint = d.position + glm::dvec3(u(rng), u(rng), 0.6 * u(rng));
      d.viewUp = { 0.0, 0.0, 1.0 };
      d.viewAngle = 45.0 + 35.0 * u(rng);
      d.width = 40;
      d.height = 32;
    }
    d.parallel = view % 4 == 1;
    d.parallelScale = 0.7 + 0.3 * u(rng);
    const std::string name = "random view " + std::to_string(view);
    const Work w = expectSameImage(layout, tf, d, name.c_str());
    on += w.on.boxPixels;
    off += w.off.boxPixels;
    inside += w.on.eyeInside ? 1 : 0;
  }
  std::printf("random views: box pixels %zu culled / %zu not, %zu with the eye inside\n", on, off, inside);
  EXPECT_GT(inside, 3u);
  EXPECT_LT(on * 2, off);
}
