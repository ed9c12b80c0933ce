// A scene: mesh, transfer function and camera (with image size). Read and written as a
// binary snapshot so that meshes converted where VTK exists reach the GPU machine.
//
// Snapshot format, little-endian, version 1 (point scalars) or 2 (cell scalars):
//   char[8]  magic "VFRAYSNP"
//   uint32   version (1 or 2)
//   uint64   numPoints, numTets
//   float32  points[3 * numPoints]    x, y, z per point
//   float32  scalars[numPoints]       version 1: one per point (HostMesh::scalars);
//            scalars[numTets]         version 2: one per tet (HostMesh::cellScalars)
//   int64    tets[4 * numTets]         point ids
//   uint32   numColor;   float32 (s, r, g, b) * numColor
//   uint32   numOpacity; float32 (s, a) * numOpacity
//   float32  unitDistance
//   float64  position[3], focalPoint[3], viewUp[3], viewAngle, parallelScale
//   uint32   parallel (0 or 1), width, height
#pragma once

#include "vfray/camera.h"
#include "vfray/layout.h"
#include "vfray/transfer_function.h"

#include <istream>
#include <string>

namespace vfray
{

struct Scene
{
  HostMesh mesh;
  TransferFunction tf;
  CameraDesc camera;
};

/// Throw vfray::Error naming the file and what is wrong with it. A mesh with point
/// scalars is written as version 1 (which every reader of snapshots reads), one with cell
/// scalars as version 2; both are read. The reader refuses counts past kMaxPoints or
/// kMaxTets or past what the file's bytes hold, before it allocates for them; a file
/// whose size is not the one its counts give; a projection other than 0 or 1 and an
/// image size past INT_MAX.
/// What the mesh, transfer function and camera hold is checked where they are used
/// (buildLayout, TFTable, Camera::fromDesc).
void writeSnapshot(const std::string& path, const Scene& scene);
Scene readSnapshot(const std::string& path);
/// The same from a stream positioned at a snapshot's first byte, which ends where the
/// stream does (a seekable one: std::ifstream, std::istringstream for bytes in memory);
/// `name` stands for it in messages.
Scene readSnapshot(std::istream& in, const std::string& name);

/// Axis-aligned bounds (xmin, xmax, ymin, ymax, zmin, zmax) of a mesh's points.
void meshBounds(const HostMesh& mesh, double bounds[6]);

/// The camera of the acceptance scenes, as a VTK script sets it: reset to the bounds,
/// then the view angle set, then azimuth and elevation about the focal point.
CameraDesc orbitCamera(
  const HostMesh& mesh, double azimuthDeg, double elevationDeg, double viewAngle, int width, int height);
/// The same for a mesh of these bounds (xmin, xmax, ymin, ymax, zmin, zmax).
CameraDesc orbitCamera(
  const double bounds[6], double azimuthDeg, double elevationDeg, double viewAngle, int width, int height);

/// Blue (0.2, 0.2, 1) -> green (0.2, 1, 0.2) -> red (1, 0.2, 0.2) at min, mid, max of
/// [smin, smax]; opacity linear 0 -> maxOpacity.
TransferFunction rainbowTF(float smin, float smax, float maxOpacity, float unitDistance);

/// rainbowTF's colours with opacity zero outside the band [lo, hi], rising linearly over
/// its first and last quarters to `opacity` (a shell of one iso-range; the rest of the
/// volume transparent).
TransferFunction bandTF(float smin, float smax, float lo, float hi, float opacity, float unitDistance);

} // namespace vfray
