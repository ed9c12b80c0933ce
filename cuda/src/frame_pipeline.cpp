// The order of a frame's stages and its RenderStats, for every backend.
#include "vfray/frame_pipeline.h"

#include <chrono>

namespace vfray
{

void runFrame(FrameBackend& b, const Layout& layout, const TFTable& tf, const Camera& camera, const RenderOptions& opt,
  Image& image, RenderStats* stats)
{
  const auto start = std::chrono::steady_clock::now();
  b.checkFrame(layout, camera);
  FrameParams F = frameParams(layout, tf, camera, opt);
  try
  {
    b.beginFrame(layout, tf, opt, F);
    const std::size_t visibleFaces = b.selectVisible(F, opt.cullFootprint);
    b.boundFaces(F, opt.cullFootprint);
    const EntryCounts entries = b.countEntries(F);
    const std::size_t numPixels = std::size_t(camera.width) * std::size_t(camera.height);
    image.width = camera.width;
    image.height = camera.height;
    image.rgba.resize(numPixels);
    image.depth.resize(numPixels);
    if (opt.schedule == Schedule::Pixel)
    {
      b.groupEntries(F);
      b.tracePixels(F, image);
    }
    else
    {
      b.traceSegments(F);
      b.compositeSegments(F, image);
    }
    const TraceCounts traced = b.finishFrame(image);
    if (!stats)
      return;
    const FrameCosts costs = b.frameCosts(F);
    stats->visibleFaces = visibleFaces;
    stats->boxPixels = entries.boxPixels;
    stats->entries = entries.entries;
    stats->raysHit = traced.raysHit;
    stats->tetSteps = traced.tetSteps;
    stats->truncatedRays = traced.truncatedRays;
    stats->eyeInside = F.eyeTet >= 0;
    stats->backend = b.kind();
    stats->frameBytes = costs.frameBytes;
    stats->meshBytes = costs.meshBytes;
    stats->uploadedBytes = costs.uploadedBytes;
    stats->uploadedMeshBytes = costs.uploadedMeshBytes;
    stats->uploadedScalarBytes = costs.uploadedScalarBytes;
    stats->uploadedTFBytes = costs.uploadedTFBytes;
    stats->uploadedOtherBytes = costs.uploadedOtherBytes;
    stats->deviceAllocations = costs.deviceAllocations;
    stats->deviceMilliseconds = costs.deviceMilliseconds;
    stats->milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
  catch (const DeviceError&)
  {
    // Whatever failed (memory, say), the device keeps nothing half-made: the next frame
    // starts afresh, and a caller falling back to another backend gets the memory back.
    b.abandonFrame();
    throw;
  }
}

} // namespace vfray
