// The OpenMP backend: the frame's stages on CPU threads (backend_openmp.cpp).
#pragma once

#include "vfray/face_cache.h"
#include "vfray/frame_pipeline.h"

#include <memory>

namespace vfray
{

class OpenMPRenderer : public FrameBackend
{
public:
  /// faceCacheSlots: the face schedule's computedFaces cache per thread, 0 (none), 1 or
  /// kFaceCacheSlots (any gives the same image); Error otherwise.
  explicit OpenMPRenderer(int faceCacheSlots = kFaceCacheSlots);
  ~OpenMPRenderer() override;
  OpenMPRenderer(OpenMPRenderer&&) noexcept;
  OpenMPRenderer& operator=(OpenMPRenderer&&) noexcept;

private:
  Backend kind() const override { return Backend::OpenMP; }
  void checkFrame(const Layout& layout, const Camera& camera) const override;
  void beginFrame(const Layout& layout, const TFTable& tf, const RenderOptions& options, FrameParams& F) override;
  std::size_t selectVisible(const FrameParams& F, bool cullFootprint) override;
  void boundFaces(const FrameParams& F, bool cullFootprint) override;
  EntryCounts countEntries(const FrameParams& F) override;
  void groupEntries(const FrameParams& F) override;
  void tracePixels(const FrameParams& F) override;
  void traceSegments(const FrameParams& F) override;
  void compositeSegments(const FrameParams& F) override;
  TraceCounts finishFrame(const RenderOptions& options, Image& image) override;
  FrameCosts frameCosts(const FrameParams& F) const override;
  void keptFloatImage(Image& image) override;

  struct Buffers;
  std::unique_ptr<Buffers> B;
};

} // namespace vfray
