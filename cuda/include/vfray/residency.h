// What a device backend moves to the device for a frame, given what it holds: the
// decision alone, host-only, so it is tested without a device (the CUDA backend does
// what it says).
#pragma once

#include <cstddef>
#include <cstdint>

namespace vfray
{

/// The identities of what the device holds (0: nothing), and whether the Psi table is
/// there.
struct Resident
{
  uint64_t layout = 0;
  uint64_t scalars = 0;
  uint64_t tf = 0;
  bool psi = false;
};

/// What a frame renders: the identities and sizes of its layout, scalars and transfer
/// function, and what else it needs on the device.
struct FrameNeeds
{
  uint64_t layout = 0;
  uint64_t scalars = 0;
  uint64_t tf = 0;
  std::size_t layoutBytes = 0; ///< every layout array, scalars included (Layout::bytes())
  std::size_t scalarBytes = 0; ///< the scalars alone: 4 per point, or 4 per tet
  std::size_t tfBytes = 0;
  bool psi = false; ///< PsiTable mode
  std::size_t psiBytes = 0;
  bool farDepth = false; ///< opaque depth to stop rays at
  std::size_t farDepthBytes = 0;
  /// false: the naive way, everything released and uploaded again (for comparisons).
  bool reuse = true;
};

struct UploadPlan
{
  bool releaseAll = false; ///< before anything else (reuse off)
  bool layout = false;     ///< every layout array
  bool scalars = false;    ///< the scalars only (the layout is current)
  bool tf = false;
  bool psi = false;            ///< upload the table
  bool releasePsi = false;     ///< held and not used by this frame
  bool farDepth = false;       ///< upload this frame's depth
  bool releaseFar = false;     ///< no depth this frame: its buffer goes
  std::size_t meshBytes = 0;   ///< a layout upload
  std::size_t scalarBytes = 0; ///< a scalars-only upload
  std::size_t tfBytes = 0;
  std::size_t otherBytes = 0; ///< opaque depth and Psi table

  std::size_t totalBytes() const { return meshBytes + scalarBytes + tfBytes + otherBytes; }
};

/// A new layout id uploads the layout (its scalars with it); the same id with a new
/// scalars id, only the scalars; a new transfer function id, only its table. Opaque
/// depth changes every frame, so it goes up whenever there is some. Without reuse,
/// everything the frame needs.
inline UploadPlan planUploads(const Resident& held, const FrameNeeds& f)
{
  UploadPlan p;
  const Resident h = f.reuse ? held : Resident{};
  p.releaseAll = !f.reuse;
  p.layout = f.layout == 0 || f.layout != h.layout;
  p.scalars = !p.layout && f.scalars != h.scalars;
  p.tf = f.tf == 0 || f.tf != h.tf;
  p.psi = f.psi && !h.psi;
  p.releasePsi = !f.psi && h.psi;
  p.farDepth = f.farDepth;
  p.releaseFar = !f.farDepth;
  p.meshBytes = p.layout ? f.layoutBytes : 0;
  p.scalarBytes = p.scalars ? f.scalarBytes : 0;
  p.tfBytes = p.tf ? f.tfBytes : 0;
  p.otherBytes = (p.psi ? f.psiBytes : 0) + (p.farDepth ? f.farDepthBytes : 0);
  return p;
}

/// What becomes of a device buffer of `capacity` elements that must hold `need`.
enum class BufferFit
{
  Keep,     ///< large enough, and not wastefully so
  Allocate, ///< a new buffer of exactly `need`
  Release   ///< nothing to hold
};

/// A buffer is kept when it is large enough and holds less than twice what is asked:
/// a new mesh of about the same size reuses it, a much smaller one gives the memory
/// back, so the device never holds more than twice what the scene needs. Without reuse,
/// every non-empty buffer is allocated anew.
inline BufferFit fitBuffer(std::size_t capacity, std::size_t need, bool reuse = true)
{
  if (need == 0)
    return capacity ? BufferFit::Release : BufferFit::Keep;
  if (reuse && need <= capacity && capacity <= 2 * need)
    return BufferFit::Keep;
  return BufferFit::Allocate;
}

} // namespace vfray
