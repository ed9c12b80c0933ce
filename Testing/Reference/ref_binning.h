// Candidate lists: each tet is binned into the screen tiles that its projected bounding
// box (plus a margin) overlaps, so a pixel's ray only needs testing against its tile's
// tets. Perspective: a tet reaching the eye plane is binned by its part in front of a
// plane just ahead of the eye, and everywhere when it lies near the eye itself.
#pragma once

#include "ref_camera.h"
#include "ref_tet.h"

#include "vfray/layout.h"

#include <cstdint>
#include <vector>

namespace vfref
{

/// A tet and the pixel range (inclusive, with margin) its projection may cover.
struct Candidate
{
  uint32_t tet; ///< TetSet index
  uint16_t i0, i1, j0, j1;

  bool covers(int i, int j) const { return i >= i0 && i <= i1 && j >= j0 && j <= j1; }
};

struct TileBins
{
  int tileSize = 8;
  int tilesX = 0, tilesY = 0;
  std::vector<std::size_t> offsets;  ///< tilesX * tilesY + 1, into items
  std::vector<Candidate> items;      ///< ascending tet index per tile
  std::vector<Candidate> everywhere; ///< candidates for every pixel (whole-image range)

  int tileOf(int i, int j) const { return (j / tileSize) * tilesX + i / tileSize; }
};

/// Throws std::invalid_argument for images wider or taller than 65535 pixels.
TileBins binTets(const TetSet& tets, const vfray::HostMesh& mesh, const RayCamera& cam, int tileSize = 8);

} // namespace vfref
