// Writes the fuzzer's seed corpus (fuzz_snapshot.sh --remake-corpus): snapshots of tiny
// meshes written by writeSnapshot, each field of two of them cut short, and corruptions
// of one field at a time, so that the fuzzer starts past the magic and the counts and
// from every branch of the reader. Deterministic: the same files on every run.
//   usage: make_corpus DIR
#include "vfray/error.h"
#include "vfray/generate.h"
#include "vfray/layout.h"
#include "vfray/scene.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

namespace
{
std::string Dir;

/// The bytes writeSnapshot writes for s.
std::string snapshotBytes(const vfray::Scene& s)
{
  const std::string path = Dir + "/.make_corpus.tmp";
  vfray::writeSnapshot(path, s);
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::remove(path.c_str());
  return bytes;
}

void save(const std::string& name, const std::string& bytes)
{
  std::ofstream(Dir + "/" + name + ".vfs", std::ios::binary) << bytes;
}

template <typename T>
void poke(std::string& bytes, std::size_t offset, T v)
{
  std::memcpy(&bytes[offset], &v, sizeof(T));
}

vfray::Scene scene(vfray::HostMesh mesh, bool cells, bool parallel)
{
  vfray::Scene s;
  s.mesh = std::move(mesh);
  if (cells)
  {
    s.mesh.scalars.clear();
    s.mesh.cellScalars.clear();
    for (std::size_t t = 0; t < s.mesh.numTets(); ++t)
      s.mesh.cellScalars.push_back(0.5f * float(t % 5));
  }
  s.tf = vfray::rainbowTF(0.0f, 2.0f, 0.8f, 0.5f);
  s.camera = vfray::orbitCamera(s.mesh, 30.0, 20.0, 30.0, 16, 12);
  s.camera.parallel = parallel;
  return s;
}

/// Where each part of a snapshot starts (the format in vfray/scene.h).
struct Offsets
{
  std::size_t points, scalars, tets, tf, camera, end;
};
Offsets offsetsOf(const vfray::Scene& s)
{
  const std::size_t np = s.mesh.numPoints(), nt = s.mesh.numTets();
  Offsets o;
  o.points = 28;
  o.scalars = o.points + 12 * np;
  o.tets = o.scalars + 4 * (s.mesh.cellScalars.empty() ? np : nt);
  o.tf = o.tets + 32 * nt;
  o.camera = o.tf + 4 + 16 * s.tf.color.size() + 4 + 8 * s.tf.opacity.size() + 4;
  o.end = o.camera + 11 * 8 + 3 * 4;
  return o;
}
} // namespace

int main(int argc, char** argv)
{
  if (argc != 2)
  {
    std::fprintf(stderr, "usage: make_corpus DIR\n");
    return 2;
  }
  Dir = argv[1];
  try
  {
    const auto field = [](const glm::dvec3& p) { return p.x + 2.0 * p.y * p.z; };
    vfray::HostMesh oneTet;
    oneTet.points = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    oneTet.scalars = { 0, 1, 2, 1 };
    oneTet.tets = { 0, 1, 2, 3 };
    // A flat tet beside the first and an inverted one: zero volume and reorientation.
    vfray::HostMesh odd = oneTet;
    odd.points.insert(odd.points.end(), { 1, 1, 0, 1, 1, 1 });
    odd.scalars.insert(odd.scalars.end(), { 0.5f, 1.5f });
    odd.tets.insert(odd.tets.end(), { 1, 2, 4, 0, 1, 3, 5, 2 });
    const vfray::HostMesh grid = vfray::structuredTets(2, 2, 1, vfray::HexSplit::Five, vfray::unitCube, field);
    const vfray::HostMesh folded = vfray::structuredTets(2, 2, 2, vfray::HexSplit::Six, vfray::foldedCube, field);

    const vfray::Scene points = scene(oneTet, false, false);
    const vfray::Scene cells = scene(grid, true, true);
    save("valid_one_tet_points", snapshotBytes(points));
    save("valid_one_tet_cells", snapshotBytes(scene(oneTet, true, false)));
    save("valid_flat_and_inverted", snapshotBytes(scene(odd, false, true)));
    save("valid_grid_points", snapshotBytes(scene(grid, false, false)));
    save("valid_grid_cells", snapshotBytes(cells));
    save("valid_folded_cube", snapshotBytes(scene(folded, false, false)));

    // Each part of a file cut short: at its start, one byte in, and one byte before the
    // end of the file.
    for (const vfray::Scene* s : { &points, &cells })
    {
      const std::string bytes = snapshotBytes(*s);
      const Offsets o = offsetsOf(*s);
      const std::string kind = s == &points ? "points" : "cells";
      const std::pair<const char*, std::size_t> cuts[] = { { "magic", 4 }, { "version", 10 }, { "counts", 20 },
        { "points", o.points + 1 }, { "scalars", o.scalars + 1 }, { "tets", o.tets + 1 }, { "tf", o.tf + 1 },
        { "camera", o.camera + 1 }, { "last_byte", o.end - 1 } };
      for (const auto& [name, at] : cuts)
        save("truncated_" + kind + "_in_" + name, bytes.substr(0, at));
    }

    // One field corrupted at a time, in the one-tet file with point scalars.
    const std::string base = snapshotBytes(points);
    const Offsets o = offsetsOf(points);
    auto corrupt = [&](const std::string& name, auto&& change) {
      std::string bytes = base;
      change(bytes);
      save("corrupt_" + name, bytes);
    };
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    corrupt("magic", [](std::string& b) { b[3] = 'X'; });
    corrupt("version_0", [](std::string& b) { poke<uint32_t>(b, 8, 0); });
    corrupt("version_3", [](std::string& b) { poke<uint32_t>(b, 8, 3); });
    corrupt("version_2_of_point_scalars", [](std::string& b) { poke<uint32_t>(b, 8, 2); });
    corrupt("points_huge", [](std::string& b) { poke<uint64_t>(b, 12, uint64_t(1) << 40); });
    corrupt("points_past_limit", [](std::string& b) { poke<uint64_t>(b, 12, uint64_t(1) << 31); });
    corrupt("points_zero", [](std::string& b) { poke<uint64_t>(b, 12, 0); });
    corrupt("tets_huge", [](std::string& b) { poke<uint64_t>(b, 20, ~uint64_t(0)); });
    corrupt("tets_past_limit", [](std::string& b) { poke<uint64_t>(b, 20, uint64_t(1) << 32); });
    corrupt("tets_zero", [](std::string& b) { poke<uint64_t>(b, 20, 0); });
    corrupt("point_nan", [&](std::string& b) { poke<float>(b, o.points + 4, nan); });
    corrupt("point_inf", [&](std::string& b) { poke<float>(b, o.points + 8, -inf); });
    corrupt("point_far", [&](std::string& b) { poke<float>(b, o.points, 3e38f); });
    corrupt("scalar_nan", [&](std::string& b) { poke<float>(b, o.scalars, nan); });
    corrupt("id_negative", [&](std::string& b) { poke<int64_t>(b, o.tets, -1); });
    corrupt("id_past_points", [&](std::string& b) { poke<int64_t>(b, o.tets + 8, 4); });
    corrupt("id_past_int32", [&](std::string& b) { poke<int64_t>(b, o.tets + 16, int64_t(1) << 32); });
    corrupt("id_repeated", [&](std::string& b) { poke<int64_t>(b, o.tets + 24, 0); });
    corrupt("colour_count_huge", [&](std::string& b) { poke<uint32_t>(b, o.tf, ~uint32_t(0)); });
    corrupt("colour_count_zero", [&](std::string& b) { poke<uint32_t>(b, o.tf, 0); });
    corrupt("colour_nan", [&](std::string& b) { poke<float>(b, o.tf + 8, nan); });
    corrupt("unit_distance_zero", [&](std::string& b) { poke<float>(b, o.camera - 4, 0.0f); });
    corrupt("camera_position_nan", [&](std::string& b) { poke<double>(b, o.camera, double(nan)); });
    corrupt("camera_parallel_2", [&](std::string& b) { poke<uint32_t>(b, o.end - 12, 2); });
    corrupt("camera_width_huge", [&](std::string& b) { poke<uint32_t>(b, o.end - 8, ~uint32_t(0)); });
    corrupt("camera_height_zero", [&](std::string& b) { poke<uint32_t>(b, o.end - 4, 0); });
    corrupt("trailing_bytes", [](std::string& b) { b += "extra"; });
  }
  catch (const vfray::Error& e)
  {
    std::fprintf(stderr, "make_corpus: %s\n", e.what());
    return 1;
  }
  return 0;
}
