// vfray-bench: renders a scene (a snapshot, or a generated mesh) on a backend, prints
// ms/frame (median after warm-up), bytes/tet (in all and per array), bytes/pixel, rays
// and tets per ray, and optionally the error against the independent reference
// renderer; writes the image. --uploads times what moves to the device instead.
#include "image_io.h"
#include "reference_renderer.h"

#include "vfray/backend.h"
#include "vfray/backend_cuda.h"
#include "vfray/backend_openmp.h"
#include "vfray/enum_table.h"
#include "vfray/error.h"
#include "vfray/generate.h"
#include "vfray/grid_layout.h"
#include "vfray/integration_mode.h"
#include "vfray/renderer.h"
#include "vfray/scene.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

namespace
{
// The names of the choices come from the library's tables (see usage()).
const char* kUsageHead = R"(usage: vfray-bench [options]
  --snapshot FILE       scene from a snapshot (vfray-convert writes them)
  --mesh FILE           the mesh of a snapshot, with a generated scene's camera and
                        transfer function
  --scene NAME          generated scene: default (non-convex C shell), grid (unit cube)
  --n N                 cells per axis of a generated scene (default 16)
  --refine K            split every tet into 8, K times
  --direct              build a generated scene's layout from its grid (gridLayout: what
                        the device holds is all the host holds, no face sort),
                        for meshes of billions of tets; --scene and --n pick the grid
                        (default: n x 4n x n cells, 24 n^3 tets); not with --snapshot,
                        --mesh, --refine, --eye-inside, --cell-scalars, --split-cells,
                        --reference, --uploads or --save-snapshot
  --size WxH            image size (default: the scene's, 512x512 for generated)
  --records WIDTH       the compact topology's records: auto (the layout's choice),
                        narrow (12 B, 16-bit differences) or wide (16 B, 24-bit), for
                        ablations; not with --direct
)";
const char* kUsageTail = R"(  --threads T           OpenMP threads (default: all)
  --frames N            timed frames (default 10)
  --warmup N            untimed frames first (default 2)
  --rotate DEG          azimuth step between frames (default 0.5; 0 keeps the camera)
  --zoom F              dolly the camera to 1/F of its distance from the focal point
                        (F > 1: closer, the mesh overfilling the screen)
  --eye-inside          move the camera (view direction kept) so that the eye is at the
                        centroid of the tet whose centroid is nearest the focal point, and
                        the focal point just ahead of it (--rotate turns about the eye)
  --early X             early-termination opacity (default 0.999)
  --tf NAME             rainbow (default: a generated scene's, or the snapshot's own) or
                        band: opacity 1 on 5% of the scalar range (47.5% to 52.5%), 0
                        elsewhere, with the rainbow's colours
  --no-skip-transparent integrate segments that meet only zero opacity too
  --no-specialise       run the unspecialised per-ray code (every feature tested at run
                        time) instead of the frame's specialisation
  --no-packets          OpenMP: trace one ray at a time, not in SIMD packets
  --no-cull-footprint   keep faces outside the view, and give a face reaching behind the
                        eye the whole screen (RenderOptions::cullFootprint off)
  --interleave SAVING   time every frame also with SAVING off (the two in alternating
                        order) and print both medians and the per-frame ratio; SAVING:
                        skip-transparent, specialise, cull-footprint, packets (the
                        OpenMP backend's rays in SIMD packets)
  --interleave-skip     --interleave skip-transparent
  --interleave-cull     --interleave cull-footprint
  --parallel            parallel projection (the view's height kept at the focal point)
  --depth               opaque geometry: a plane through the volume's centre, facing the
                        camera, over the left half of the image
  --cell-scalars        one scalar per tet (the mean of its vertices'), for point scalars
  --split-cells         those cell scalars as point scalars on vertices of each tet's
                        own (no shared faces: how cell data was drawn before the
                        layout took cell scalars)
  --reference           measure the error against the independent reference renderer
                        (cell scalars: against their split cells)
  --compare-openmp      measure the difference from the OpenMP backend's image
  --uploads             time frames that change only the camera, only the transfer
                        function, only the scalars (two arrays in turn, through
                        updateScalars) or the whole mesh (another of the same size),
                        each with device data reused and without (reuseDeviceData),
                        interleaved; one line per case: ms/frame (the whole call,
                        uploads included), bytes uploaded and allocations per frame
  --image FILE          write the first frame (.ppm or .pfm)
  --save-snapshot FILE  write the scene as a snapshot
  --list WHAT           print the names of WHAT (backend, schedule, integration,
                        format), one a line, and exit
)";

std::string usage()
{
  return std::string(kUsageHead) + "  --backend NAME        " + vfray::enumNames(vfray::kBackends) +
    " (default auto: CUDA where usable, else OpenMP)\n"
    "  --schedule NAME       CUDA stage 3: " +
    vfray::enumNames(vfray::kSchedules) +
    " (default pixel; face: the paper's)\n"
    "  --integration NAME    " +
    vfray::enumNames(vfray::kIntegrationModes) +
    " (default exact; see cuda/README.md)\n"
    "  --format NAME         the image each frame gives back: " +
    vfray::enumNames(vfray::kImageFormats) + " (default float; rgba8: rounded to 8 bits)\n" + kUsageTail;
}

/// --list: the table's lower-case names, one a line, for scripts that loop over them.
template <class E, std::size_t N>
void printNames(const vfray::EnumTable<E, N>& table)
{
  for (const vfray::EnumEntry<E>& row : table)
    std::printf("%s\n", row.name);
}

[[noreturn]] void list(const std::string& what)
{
  if (what == "backend")
    printNames(vfray::kBackends);
  else if (what == "schedule")
    printNames(vfray::kSchedules);
  else if (what == "integration")
    printNames(vfray::kIntegrationModes);
  else if (what == "format")
    printNames(vfray::kImageFormats);
  else
    throw vfray::Error("--list takes backend, schedule, integration or format, not '" + what + "'");
  std::exit(0);
}

struct Args
{
  std::string snapshot, mesh, scene = "default", image, saveSnapshot, tf, records = "auto";
  vfray::Backend backend = vfray::Backend::Auto;
  vfray::Schedule schedule = vfray::Schedule::Pixel;
  vfray::IntegrationMode integration = vfray::IntegrationMode::Exact;
  vfray::ImageFormat format = vfray::ImageFormat::Float;
  int n = 16, refine = 0, width = 0, height = 0, threads = 0, frames = 10, warmup = 2;
  double rotate = 0.5, early = 0.999, zoom = 1.0;
  std::string interleave; ///< a saving timed on and off, frame by frame
  bool reference = false, compareOpenMP = false, skipTransparent = true, specialise = true, parallel = false,
       depth = false, cellScalars = false, splitCells = false, cullFootprint = true, eyeInside = false, uploads = false,
       direct = false, packets = true;
};

/// opt with the saving `name` turned off.
vfray::RenderOptions without(vfray::RenderOptions opt, const std::string& name)
{
  if (name == "skip-transparent")
    opt.skipTransparent = false;
  else if (name == "specialise")
    opt.specialise = false;
  else if (name == "cull-footprint")
    opt.cullFootprint = false;
  else if (name == "packets")
    opt.packets = false;
  else
    throw vfray::Error("unknown saving '" + name + "' (skip-transparent, specialise, cull-footprint, packets)");
  return opt;
}

Args parse(int argc, char** argv)
{
  Args a;
  for (int i = 1; i < argc; ++i)
  {
    const std::string k = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc)
        throw vfray::Error("option " + k + " needs a value");
      return argv[++i];
    };
    if (k == "--snapshot")
      a.snapshot = value();
    else if (k == "--mesh")
      a.mesh = value();
    else if (k == "--schedule")
      a.schedule = vfray::parseSchedule(value());
    else if (k == "--integration")
      a.integration = vfray::parseIntegrationMode(value());
    else if (k == "--format")
      a.format = vfray::parseEnum(vfray::kImageFormats, value(), "image format");
    else if (k == "--compare-openmp")
      a.compareOpenMP = true;
    else if (k == "--scene")
      a.scene = value();
    else if (k == "--n")
      a.n = std::stoi(value());
    else if (k == "--refine")
      a.refine = std::stoi(value());
    else if (k == "--direct")
      a.direct = true;
    else if (k == "--records")
      a.records = value();
    else if (k == "--size")
    {
      const std::string v = value();
      if (std::sscanf(v.c_str(), "%dx%d", &a.width, &a.height) != 2)
        throw vfray::Error("--size takes WxH, got '" + v + "'");
    }
    else if (k == "--backend")
      a.backend = vfray::parseBackend(value());
    else if (k == "--threads")
      a.threads = std::stoi(value());
    else if (k == "--frames")
      a.frames = std::max(1, std::stoi(value()));
    else if (k == "--warmup")
      a.warmup = std::max(0, std::stoi(value()));
    else if (k == "--rotate")
      a.rotate = std::stod(value());
    else if (k == "--early")
      a.early = std::stod(value());
    else if (k == "--tf")
      a.tf = value();
    else if (k == "--no-skip-transparent")
      a.skipTransparent = false;
    else if (k == "--interleave-skip")
      a.interleave = "skip-transparent";
    else if (k == "--interleave-cull")
      a.interleave = "cull-footprint";
    else if (k == "--no-cull-footprint")
      a.cullFootprint = false;
    else if (k == "--zoom")
    {
      a.zoom = std::stod(value());
      if (!(a.zoom > 0.0))
        throw vfray::Error("--zoom takes a positive factor");
    }
    else if (k == "--eye-inside")
      a.eyeInside = true;
    else if (k == "--interleave")
      a.interleave = value();
    else if (k == "--no-specialise")
      a.specialise = false;
    else if (k == "--no-packets")
      a.packets = false;
    else if (k == "--parallel")
      a.parallel = true;
    else if (k == "--depth")
      a.depth = true;
    else if (k == "--cell-scalars")
      a.cellScalars = true;
    else if (k == "--split-cells")
      a.splitCells = true;
    else if (k == "--uploads")
      a.uploads = true;
    else if (k == "--reference")
      a.reference = true;
    else if (k == "--image")
      a.image = value();
    else if (k == "--save-snapshot")
      a.saveSnapshot = value();
    else if (k == "--list")
      list(value());
    else if (k == "--help" || k == "-h")
    {
      std::cout << usage();
      std::exit(0);
    }
    else
      throw vfray::Error("unknown option '" + k + "'\n" + usage());
  }
  return a;
}

/// The centroid of the tet whose centroid is nearest p: a point inside the mesh near p.
glm::dvec3 tetCentroidNearest(const vfray::HostMesh& m, const glm::dvec3& p)
{
  glm::dvec3 best(p);
  double bestD = INFINITY;
  for (std::size_t t = 0; t < m.numTets(); ++t)
  {
    glm::dvec3 c(0.0);
    for (int v = 0; v < 4; ++v)
    {
      const std::size_t id = std::size_t(m.tets[4 * t + std::size_t(v)]);
      c += 0.25 * glm::dvec3(m.points[3 * id], m.points[3 * id + 1], m.points[3 * id + 2]);
    }
    const double d = glm::length(c - p);
    if (d < bestD)
    {
      bestD = d;
      best = c;
    }
  }
  return best;
}

double gridField(const glm::dvec3& p)
{
  return std::sin(6.0 * p.x) * std::cos(5.0 * p.y) + p.z;
}

/// The grid of a generated scene (--scene, --n), for structuredTets or gridLayout.
struct GeneratedGrid
{
  vfray::GridCells cells;
  vfray::GridMap map;
  vfray::ScalarField field;
};

GeneratedGrid generatedGrid(const Args& a)
{
  if (a.n < 1 || a.n > (1 << 20))
    throw vfray::Error("--n takes 1 to 1048576 cells, not " + std::to_string(a.n));
  if (a.scene == "default")
    return { { a.n, 4 * a.n, a.n }, vfray::cShell, vfray::defaultSceneField };
  if (a.scene == "grid")
    return { { a.n, a.n, a.n }, vfray::unitCube, gridField };
  throw vfray::Error("unknown scene '" + a.scene + "' (default, grid)");
}

/// A generated scene's transfer function and camera, for its scalar range and bounds.
void generatedView(const Args& a, float lo, float hi, const double bounds[6], vfray::Scene& s)
{
  s.tf = vfray::rainbowTF(lo, hi, 0.6f, a.scene == "default" && a.mesh.empty() ? 0.2f : 0.5f);
  s.camera = vfray::orbitCamera(bounds, 30.0, 20.0, 30.0, 512, 512);
}

/// --tf over the scalar range [lo, hi].
void chooseTF(const Args& a, float lo, float hi, vfray::Scene& s, std::string& description)
{
  if (a.tf.empty())
    return;
  const float w = hi - lo;
  const float unit = s.tf.unitDistance;
  if (a.tf == "rainbow")
    s.tf = vfray::rainbowTF(lo, hi, 0.6f, unit);
  else if (a.tf == "band")
    s.tf = vfray::bandTF(lo, hi, lo + 0.475f * w, lo + 0.525f * w, 1.0f, unit);
  else
    throw vfray::Error("unknown transfer function '" + a.tf + "' (rainbow, band)");
  description += ", tf " + a.tf;
}

/// --size and --zoom.
void sizeAndZoom(const Args& a, vfray::Scene& s, std::string& description)
{
  if (a.width > 0)
  {
    s.camera.width = a.width;
    s.camera.height = a.height;
  }
  if (a.zoom != 1.0)
  {
    s.camera.position = s.camera.focalPoint + (s.camera.position - s.camera.focalPoint) / a.zoom;
    description += ", zoom " + std::to_string(a.zoom).substr(0, 4);
  }
}

/// --parallel.
void parallelProjection(const Args& a, vfray::Scene& s, std::string& description)
{
  if (!a.parallel)
    return;
  s.camera.parallel = true;
  s.camera.parallelScale =
    glm::length(s.camera.focalPoint - s.camera.position) * std::tan(glm::radians(0.5 * s.camera.viewAngle));
  description += ", parallel";
}

/// --direct: the layout straight from the generated scene's grid, and the scene's view
/// of it (the scene holds no mesh).
vfray::Layout directLayout(const Args& a, vfray::Scene& s, std::string& description)
{
  if (!a.snapshot.empty() || !a.mesh.empty() || a.refine || a.eyeInside || a.cellScalars || a.splitCells ||
    a.reference || a.uploads || !a.saveSnapshot.empty())
    throw vfray::Error("--direct makes a generated scene's layout from its grid: not with --snapshot, --mesh, "
                       "--refine, --eye-inside, --cell-scalars, --split-cells, --reference, --uploads or "
                       "--save-snapshot");
  const GeneratedGrid g = generatedGrid(a);
  vfray::Layout layout = vfray::gridLayout(g.cells, g.map, g.field);
  const vfray::LayoutStats& st = layout.stats;
  const double b[6] = { st.boundsMin.x, st.boundsMax.x, st.boundsMin.y, st.boundsMax.y, st.boundsMin.z,
    st.boundsMax.z };
  generatedView(a, st.scalarMin, st.scalarMax, b, s);
  description = "generated " + a.scene + " n=" + std::to_string(a.n) + ", direct grid layout";
  chooseTF(a, st.scalarMin, st.scalarMax, s, description);
  sizeAndZoom(a, s, description);
  parallelProjection(a, s, description);
  return layout;
}

vfray::Scene makeScene(const Args& a, std::string& description)
{
  vfray::Scene s;
  if (!a.snapshot.empty())
  {
    s = vfray::readSnapshot(a.snapshot);
    description = "snapshot " + a.snapshot;
  }
  else
  {
    if (!a.mesh.empty())
      s.mesh = vfray::readSnapshot(a.mesh).mesh;
    else
    {
      const GeneratedGrid g = generatedGrid(a);
      s.mesh = vfray::structuredTets(g.cells.nx, g.cells.ny, g.cells.nz, vfray::HexSplit::Six, g.map, g.field);
    }
    description = a.mesh.empty() ? "generated " + a.scene + " n=" + std::to_string(a.n) : "mesh of " + a.mesh;
    const std::vector<float>& values = s.mesh.cellScalars.empty() ? s.mesh.scalars : s.mesh.cellScalars;
    const auto range = std::minmax_element(values.begin(), values.end());
    double b[6];
    vfray::meshBounds(s.mesh, b);
    generatedView(a, *range.first, *range.second, b, s);
  }
  // A snapshot may hold cell scalars (vfray-convert writes them as version 2).
  const bool snapshotCells = !s.mesh.cellScalars.empty();
  if (snapshotCells && (a.cellScalars || a.splitCells))
    throw vfray::Error("--cell-scalars and --split-cells take point scalars; the snapshot has cell scalars already");
  if (snapshotCells && a.refine)
    throw vfray::Error("--refine takes point scalars; the snapshot has cell scalars");
  if (!a.tf.empty())
  {
    const std::vector<float>& values = snapshotCells ? s.mesh.cellScalars : s.mesh.scalars;
    const auto range = std::minmax_element(values.begin(), values.end());
    chooseTF(a, *range.first, *range.second, s, description);
  }
  for (int r = 0; r < a.refine; ++r)
    s.mesh = vfray::refine8(s.mesh);
  if (a.refine)
    description += ", refined x8^" + std::to_string(a.refine);
  sizeAndZoom(a, s, description);
  if (a.eyeInside)
  {
    // The focal point just ahead of the eye, so that --rotate turns the view about the
    // eye's neighbourhood rather than swinging the eye out of the mesh.
    const glm::dvec3 eye = tetCentroidNearest(s.mesh, s.camera.focalPoint);
    double b[6];
    vfray::meshBounds(s.mesh, b);
    const double reach = 1e-3 * glm::length(glm::dvec3(b[1] - b[0], b[3] - b[2], b[5] - b[4]));
    s.camera.focalPoint = eye + reach * glm::normalize(s.camera.focalPoint - s.camera.position);
    s.camera.position = eye;
    char where[96];
    std::snprintf(where, sizeof where, ", eye inside at (%.3g, %.3g, %.3g)", eye.x, eye.y, eye.z);
    description += where;
  }
  parallelProjection(a, s, description);
  if (a.cellScalars || a.splitCells)
  {
    std::vector<float> cells(s.mesh.numTets());
    for (std::size_t t = 0; t < s.mesh.numTets(); ++t)
    {
      float sum = 0.0f;
      for (int k = 0; k < 4; ++k)
        sum += s.mesh.scalars[std::size_t(s.mesh.tets[4 * t + k])];
      cells[t] = 0.25f * sum;
    }
    if (a.splitCells)
    {
      s.mesh = vfray::splitCells(s.mesh, cells);
      description += ", cell scalars on split cells";
    }
    else
    {
      s.mesh.cellScalars = std::move(cells);
      s.mesh.scalars.clear();
      description += ", cell scalars";
    }
  }
  return s;
}

/// Per pixel, the distance to a plane through the volume's centre facing the camera,
/// on the left half of the image; infinity elsewhere.
std::vector<float> centrePlaneDepth(const vfray::Layout& layout, const vfray::Camera& cam)
{
  const glm::vec3 centre = 0.5f * (layout.stats.boundsMin + layout.stats.boundsMax);
  std::vector<float> far(std::size_t(cam.width) * std::size_t(cam.height), INFINITY);
  for (int j = 0; j < cam.height; ++j)
    for (int i = 0; i < cam.width / 2; ++i)
    {
      const vfray::Ray r = cam.ray(i, j);
      far[std::size_t(j) * std::size_t(cam.width) + std::size_t(i)] =
        glm::dot(centre - r.origin, cam.forward) / glm::dot(r.dir, cam.forward);
    }
  return far;
}

double median(std::vector<double> v)
{
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// The arrays a backend holds for the mesh: the device's own account on CUDA, the host
/// layout's (read in place) on OpenMP.
std::vector<vfray::HeldArray> meshArrays(
  const vfray::Renderer& r, const vfray::RenderStats& stats, const vfray::Layout& L, const vfray::TFTable& tf, bool psi)
{
  if (stats.backend == vfray::Backend::CUDA)
    return r.heldArrays();
  const vfray::CompactTopology& C = L.compact;
  std::vector<vfray::HeldArray> all = { { "vertList", L.vertList.size() * sizeof(glm::vec4) },
    { "tet records", C.words.size() * sizeof(uint32_t) },
    { "escape table", (C.escapeSlots.size() + C.escapeTets.size()) * sizeof(uint64_t) },
    { "boundary faces", C.boundary.size() * sizeof(vfray::BoundaryFace) },
    { "cell scalars", L.cellScalars.size() * sizeof(float) },
    { "transfer function", tf.storage().size() * sizeof(vfray::TFNode) },
    { "Psi table", psi ? vfray::psiTable().size() * sizeof(float) : 0 } };
  all.erase(std::remove_if(all.begin(), all.end(), [](const vfray::HeldArray& a) { return a.bytes == 0; }), all.end());
  return all;
}

/// --uploads: per case, frames that change one thing, with device data reused and not
/// (two renderers, so that neither disturbs what the other holds), in alternating order.
void timeUploads(const Args& a, const vfray::Scene& scene, const vfray::RenderOptions& base, vfray::Backend backend)
{
  vfray::Layout layout = vfray::buildLayout(vfray::arraysOf(scene.mesh));
  const vfray::Layout twin = vfray::buildLayout(vfray::arraysOf(scene.mesh)); // same size, its own id
  const vfray::TFTable tf(scene.tf);
  vfray::TransferFunction other = scene.tf;
  other.unitDistance *= 2.0f;
  const vfray::TFTable tf2(other);
  // The scalars and a transformed copy (the range reversed), as two arrays of one mesh.
  const std::vector<float> first = layout.stats.cellScalars ? scene.mesh.cellScalars : scene.mesh.scalars;
  std::vector<float> second(first);
  for (float& v : second)
    v = layout.stats.scalarMin + layout.stats.scalarMax - v;

  {
    // What runs the cases, and the scene's bytes per tet where it runs.
    vfray::Renderer probe(backend);
    vfray::Image image;
    vfray::RenderStats stats;
    probe.render(layout, tf, vfray::Camera::fromDesc(scene.camera), base, image, &stats);
    std::printf("uploads: backend %s, image %dx%d, bytes/tet %.2f (%zu mesh bytes held)\n",
      vfray::backendName(stats.backend), scene.camera.width, scene.camera.height,
      double(stats.meshBytes) / double(layout.stats.numTets), stats.meshBytes);
  }
  const vfray::Camera cams[2] = { vfray::Camera::fromDesc(scene.camera),
    vfray::Camera::fromDesc(vfray::azimuth(scene.camera, a.rotate != 0.0 ? a.rotate : 0.5)) };
  for (const char* name : { "camera", "tf", "scalars", "mesh" })
  {
    const std::string c = name;
    vfray::Renderer reuse(backend), naive(backend);
    vfray::RenderOptions on = base, off = base;
    on.reuseDeviceData = true;
    off.reuseDeviceData = false;
    struct Tally
    {
      std::vector<double> ms, deviceMs;
      std::size_t bytes = 0, mesh = 0, scalars = 0, tfBytes = 0, otherBytes = 0, allocations = 0;
    } tally[2];
    vfray::Image image;
    vfray::RenderStats stats;
    for (int f = 0; f < a.warmup + a.frames; ++f)
    {
      const int k = f % 2;
      if (c == "scalars")
        vfray::updateScalars(layout, k ? second.data() : first.data(), first.size());
      const vfray::Layout& L = c == "mesh" && k ? twin : layout;
      const vfray::TFTable& T = c == "tf" && k ? tf2 : tf;
      const vfray::Camera& cam = cams[c == "camera" ? k : 0];
      for (int i = 0; i < 2; ++i)
      {
        const bool useReuse = (i == 0) == ((f / 2) % 2 == 0); // which goes first alternates
        (useReuse ? reuse : naive).render(L, T, cam, useReuse ? on : off, image, &stats);
        Tally& t = tally[useReuse ? 0 : 1];
        if (f < a.warmup)
          continue;
        t.ms.push_back(stats.milliseconds);
        t.deviceMs.push_back(stats.deviceMilliseconds);
        t.bytes += stats.uploadedBytes;
        t.mesh += stats.uploadedMeshBytes;
        t.scalars += stats.uploadedScalarBytes;
        t.tfBytes += stats.uploadedTFBytes;
        t.otherBytes += stats.uploadedOtherBytes;
        t.allocations += stats.deviceAllocations;
      }
    }
    if (c == "scalars")
      vfray::updateScalars(layout, first.data(), first.size()); // the mesh case compares like with like
    const double n = double(a.frames);
    for (int i = 0; i < 2; ++i)
    {
      const Tally& t = tally[i];
      std::printf("uploads %-7s reuse %-3s: %.3f ms/frame (median of %d after %d warm-up; min %.3f; device %.3f), "
                  "%.0f bytes/frame uploaded (mesh %.0f, scalars %.0f, tf %.0f, other %.0f), %.1f allocations/frame\n",
        name, i ? "off" : "on", median(t.ms), a.frames, a.warmup, *std::min_element(t.ms.begin(), t.ms.end()),
        median(t.deviceMs), double(t.bytes) / n, double(t.mesh) / n, double(t.scalars) / n, double(t.tfBytes) / n,
        double(t.otherBytes) / n, double(t.allocations) / n);
    }
  }
}
} // namespace

int main(int argc, char** argv)
{
  try
  {
    const Args a = parse(argc, argv);
    const vfray::Backend backend = a.backend;
    std::string description;
    vfray::Scene scene;
    if (!a.direct)
      scene = makeScene(a, description);
    if (!a.saveSnapshot.empty())
      vfray::writeSnapshot(a.saveSnapshot, scene);

    const auto t0 = std::chrono::steady_clock::now();
    vfray::Layout built =
      a.direct ? directLayout(a, scene, description) : vfray::buildLayout(vfray::arraysOf(scene.mesh));
    if (a.records != "auto")
    {
      if (a.records != "narrow" && a.records != "wide")
        throw vfray::Error("--records takes auto, narrow or wide, not '" + a.records + "'");
      if (a.direct)
        throw vfray::Error("--records takes a layout built from a mesh: not with --direct");
      built.compact = vfray::buildCompactTopology(
        built, vfray::kMaxDelta, a.records == "narrow" ? vfray::RecordWidth::Narrow : vfray::RecordWidth::Wide);
    }
    const vfray::Layout& layout = built;
    const double buildMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const vfray::TFTable tf(scene.tf);
    const auto& st = layout.stats;
    std::printf("scene: %s\n", description.c_str());
    std::printf("mesh: %zu points, %zu tets, %zu faces, %zu boundary faces, %zu zero-volume, %zu reoriented\n",
      st.numPoints, st.numTets, st.numFaces, st.numBoundaryFaces, st.numZeroVolume, st.numReoriented);
    std::printf("layout build: %.1f ms\n", buildMs);
    std::printf("records: %s, %zu neighbours escaped\n",
      layout.compact.narrow ? "narrow (12 B, 16-bit differences)" : "wide (16 B, 24-bit differences)",
      layout.compact.escapeSlots.size());

    vfray::RenderOptions opt;
    opt.numThreads = a.threads > 0 ? a.threads : omp_get_max_threads();
    opt.earlyTermination = float(a.early);
    opt.schedule = a.schedule;
    opt.integration = a.integration;
    opt.skipTransparent = a.skipTransparent;
    opt.specialise = a.specialise;
    opt.packets = a.packets;
    opt.cullFootprint = a.cullFootprint;
    opt.image = a.format;
    const bool eightBit = a.format == vfray::ImageFormat::Rgba8;
    if (eightBit && !a.interleave.empty())
      throw vfray::Error("--interleave compares float images: not with --format rgba8");
    // The plane is fixed in the scene (the camera turns by at most a degree between frames).
    const std::vector<float> far =
      a.depth ? centrePlaneDepth(layout, vfray::Camera::fromDesc(scene.camera)) : std::vector<float>{};
    if (a.depth)
      opt.farDepth = far.data();
    const bool interleave = !a.interleave.empty();
    if (a.uploads)
    {
      timeUploads(a, scene, opt, backend);
      return 0;
    }
    vfray::Renderer renderer(backend);
    vfray::Image image, first, firstOff;
    vfray::RenderStats stats, firstStats;
    std::vector<double> times, hostTimes, copyTimes, timesOff, ratios;
    std::size_t steps = 0;
    double toFirstFrameMs = 0.0;
    const vfray::RenderOptions optOff = interleave ? without(opt, a.interleave) : opt;
    vfray::Image imageOff;
    vfray::RenderStats statsOff, firstStatsOff;
    auto frameMs = [](const vfray::RenderStats& s) {
      return s.backend == vfray::Backend::CUDA ? s.deviceMilliseconds : s.milliseconds;
    };
    for (int f = 0; f < a.warmup + a.frames; ++f)
    {
      // Rotating the camera a little between frames makes each frame do a full frame's
      // work; frame 0 (and the image) is the scene's own camera.
      const vfray::CameraDesc desc = vfray::azimuth(scene.camera, a.rotate * (f % 2));
      const vfray::Camera cam = vfray::Camera::fromDesc(desc);
      // The frame without the skip goes first every other pair of frames, so that
      // neither order nor camera favours one of them.
      const bool offFirst = interleave && (f / 2) % 2 == 1;
      if (offFirst)
        renderer.render(layout, tf, cam, optOff, imageOff, &statsOff);
      renderer.render(layout, tf, cam, opt, image, &stats);
      if (interleave && !offFirst)
        renderer.render(layout, tf, cam, optOff, imageOff, &statsOff);
      if (f == 0)
      {
        toFirstFrameMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        // An 8-bit frame's float image, which the error and the image written are of.
        if (eightBit)
          renderer.floatImage(first);
        else
          first = image;
        firstStats = stats;
        firstOff = imageOff;
        firstStatsOff = statsOff;
        if (!renderer.fallbackReason().empty())
          std::printf("CUDA not used: %s\n", renderer.fallbackReason().c_str());
      }
      if (f >= a.warmup)
      {
        // Device frames are timed with CUDA events (stages 1 to 3); the host time adds
        // the image's copy back.
        times.push_back(frameMs(stats));
        if (interleave)
        {
          timesOff.push_back(frameMs(statsOff));
          ratios.push_back(frameMs(stats) / frameMs(statsOff));
        }
        hostTimes.push_back(stats.milliseconds);
        copyTimes.push_back(stats.copyBackMilliseconds);
        steps += stats.tetSteps;
      }
    }
    const bool onDevice = firstStats.backend == vfray::Backend::CUDA;
    if (onDevice)
    {
      std::string name;
      vfray::cudaUsable(opt.cudaDevice, nullptr, &name);
      std::printf("image: %dx%d, backend: cuda (%s), schedule %s, integration %s%s\n", scene.camera.width,
        scene.camera.height, name.c_str(), vfray::scheduleName(opt.schedule),
        vfray::integrationModeName(opt.integration), opt.skipTransparent ? "" : ", transparent segments integrated");
    }
    else
      std::printf("image: %dx%d, backend: openmp (%d threads), integration %s%s\n", scene.camera.width,
        scene.camera.height, opt.numThreads, vfray::integrationModeName(opt.integration),
        opt.skipTransparent ? "" : ", transparent segments integrated");
    std::printf("features: %s, %s, %s, %s scalars; code %s\n", scene.camera.parallel ? "parallel" : "perspective",
      a.depth ? "opaque depth" : "no depth", opt.earlyTermination < 1.0f ? "early termination" : "no early termination",
      layout.stats.cellScalars ? "cell"
        : a.splitCells         ? "split-cell"
                               : "point",
      opt.specialise ? "specialised" : "unspecialised");
    const double pixels = double(scene.camera.width) * scene.camera.height;
    std::printf("bytes/tet: %.2f (%s %zu bytes)\n", double(firstStats.meshBytes) / double(st.numTets),
      onDevice ? "device mesh and transfer function" : "layout and transfer function", firstStats.meshBytes);
    for (const vfray::HeldArray& arr :
      meshArrays(renderer, firstStats, layout, tf, opt.integration == vfray::IntegrationMode::PsiTable))
      std::printf("bytes/tet of %s: %.2f (%zu bytes)\n", arr.name, double(arr.bytes) / double(st.numTets), arr.bytes);
    std::printf("bytes/pixel: %.2f (%s %zu bytes)\n", double(firstStats.frameBytes) / pixels,
      onDevice ? "device frame buffers" : "frame buffers", firstStats.frameBytes);
    const double ms = median(times);
    std::printf("ms/frame: %.3f (median of %d after %d warm-up; min %.3f, max %.3f%s)\n", ms, a.frames, a.warmup,
      *std::min_element(times.begin(), times.end()), *std::max_element(times.begin(), times.end()),
      onDevice ? "; CUDA events" : "");
    if (interleave)
    {
      std::printf("ms/frame without %s: %.3f (median, the same frames; min %.3f, max %.3f)\n", a.interleave.c_str(),
        median(timesOff), *std::min_element(timesOff.begin(), timesOff.end()),
        *std::max_element(timesOff.begin(), timesOff.end()));
      std::printf("with/without %s time per frame: %.3f (median; min %.3f, max %.3f)\n", a.interleave.c_str(),
        median(ratios), *std::min_element(ratios.begin(), ratios.end()),
        *std::max_element(ratios.begin(), ratios.end()));
    }
    if (onDevice)
      std::printf("ms/frame with the image copied to the host: %.3f (median)\n", median(hostTimes));
    std::printf("ms/frame of it, the %s image brought to the host once traced: %.3f (median)\n",
      eightBit ? "8-bit" : "float", median(copyTimes));
    std::printf("rays: %zu hit, %zu entries, %.1f mean tets/ray, %zu truncated, visible faces %zu%s\n",
      firstStats.raysHit, firstStats.entries,
      firstStats.raysHit ? double(firstStats.tetSteps) / double(firstStats.raysHit) : 0.0, firstStats.truncatedRays,
      firstStats.visibleFaces, firstStats.eyeInside ? ", eye inside" : "");
    std::printf("visible faces: %zu%s\n", firstStats.visibleFaces, opt.cullFootprint ? "" : " (footprint not culled)");
    std::printf("box pixels: %zu (stage 3a's entry tests, %.2f per pixel)\n", firstStats.boxPixels,
      double(firstStats.boxPixels) / pixels);
    if (interleave)
    {
      std::printf("visible faces without %s: %zu\n", a.interleave.c_str(), firstStatsOff.visibleFaces);
      std::printf("box pixels without %s: %zu (%.2f per pixel)\n", a.interleave.c_str(), firstStatsOff.boxPixels,
        double(firstStatsOff.boxPixels) / pixels);
      const bool same =
        std::memcmp(first.rgba.data(), firstOff.rgba.data(), first.rgba.size() * sizeof(glm::vec4)) == 0 &&
        std::memcmp(first.depth.data(), firstOff.depth.data(), first.depth.size() * sizeof(float)) == 0;
      double worst = 0.0;
      for (std::size_t p = 0; p < first.rgba.size(); ++p)
        for (int k = 0; k < 4; ++k)
          worst = std::max(worst, std::abs(double(first.rgba[p][k]) - double(firstOff.rgba[p][k])));
      std::printf("first frame with and without %s: %s (max RGBA difference %.3g)\n", a.interleave.c_str(),
        same ? "identical, RGBA and depth" : "different", worst);
    }
    std::printf("tet steps/s: %.3g\n", double(steps) / (double(a.frames) * ms * 1e-3));
    // From the host's arrays (with --direct, from nothing) to the first image on the host:
    // the layout build, the uploads and the first frame.
    std::printf(
      "time to first frame: %.1f ms (layout build %.1f ms, then uploads and the frame)\n", toFirstFrameMs, buildMs);

    if (a.compareOpenMP)
    {
      vfray::Image cpu;
      vfray::RenderOptions floats = opt;
      floats.image = vfray::ImageFormat::Float;
      vfray::OpenMPRenderer().render(layout, tf, vfray::Camera::fromDesc(scene.camera), floats, cpu);
      double sum = 0.0, worst = 0.0;
      for (std::size_t p = 0; p < cpu.rgba.size(); ++p)
        for (int k = 0; k < 4; ++k)
        {
          const double d = double(first.rgba[p][k]) - double(cpu.rgba[p][k]);
          sum += d * d;
          worst = std::max(worst, std::abs(d));
        }
      std::printf(
        "difference from openmp: RMSE(RGBA) %.3g, max %.3g\n", std::sqrt(sum / (4.0 * double(cpu.rgba.size()))), worst);
    }

    if (!a.image.empty())
    {
      vfray::writeImage(a.image, first);
      std::printf("image written: %s\n", a.image.c_str());
    }
    if (a.reference)
    {
      const auto r0 = std::chrono::steady_clock::now();
      // The reference takes point scalars: cell scalars as point scalars on each tet's own
      // vertices, which draw the cells at exactly their values.
      vfray::Scene pointScene;
      if (!scene.mesh.cellScalars.empty())
      {
        pointScene = scene;
        pointScene.mesh = vfray::splitCells(scene.mesh, scene.mesh.cellScalars);
      }
      const vfref::Image ref = vfref::render(scene.mesh.cellScalars.empty() ? scene : pointScene);
      const double refS = std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
      std::vector<float> ours(4 * first.rgba.size());
      std::memcpy(ours.data(), first.rgba.data(), ours.size() * sizeof(float));
      const vfref::ImageError e = vfref::compare(ref.rgba, ours);
      std::printf("error vs reference: RMSE(RGB) %.3g, max(RGB) %.3g, RMSE(RGBA) %.3g (reference %.1f s)\n", e.rmseRGB,
        e.maxRGB, e.rmseRGBA, refS);
    }
    return 0;
  }
  catch (const std::exception& e)
  {
    std::fprintf(stderr, "vfray-bench: %s\n", e.what());
    return 1;
  }
}
