// The order of a frame's stages and its RenderStats, for every backend.
#include "vfray/frame_pipeline.h"

#include <chrono>
#include <new>
#include <string>

namespace vfray
{

void runFrame(FrameBackend& b, const Layout& layout, const TFTable& tf, const Camera& camera, const RenderOptions& opt,
  Image& image, RenderStats* stats)
{
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  b.FloatKept = false;
  b.checkFrame(layout, camera);
  FrameParams F = frameParams(layout, tf, camera, opt);
  try
  {
    b.beginFrame(layout, tf, opt, F);
    const std::size_t visibleFaces = b.selectVisible(F, opt.cullFootprint);
    b.boundFaces(F, opt.cullFootprint);
    const EntryCounts entries = b.countEntries(F);
    if (opt.schedule == Schedule::Pixel)
    {
      b.groupEntries(F);
      b.tracePixels(F);
    }
    else
    {
      b.traceSegments(F);
      b.compositeSegments(F);
    }
    b.awaitTrace();
    const auto copyStart = Clock::now();
    image.width = camera.width;
    image.height = camera.height;
    image.rgba8 = nullptr;
    image.rgba8OnDevice = false;
    const TraceCounts traced = b.finishFrame(opt, image);
    const auto end = Clock::now();
    if (opt.image == ImageFormat::Rgba8)
    {
      b.FloatKept = true;
      b.KeptWidth = camera.width;
      b.KeptHeight = camera.height;
    }
    if (!stats)
      return;
    const FrameCosts costs = b.frameCosts(F);
    stats->visibleFaces = visibleFaces;
    stats->boxPixels = entries.boxPixels;
    stats->entries = entries.entries;
    stats->raysHit = traced.raysHit;
    stats->tetSteps = traced.tetSteps;
    stats->truncatedRays = traced.truncatedRays;
    stats->eyeInside = F.eyeTet != kNoTet;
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
    stats->copyBackMilliseconds = std::chrono::duration<double, std::milli>(end - copyStart).count();
    stats->milliseconds = std::chrono::duration<double, std::milli>(end - start).count();
  }
  catch (const DeviceError&)
  {
    // Whatever failed (memory, say), the device keeps nothing half-made: the next frame
    // starts afresh, and a caller falling back to another backend gets the memory back.
    b.abandonFrame();
    throw;
  }
  catch (const std::bad_alloc&)
  {
    b.abandonFrame();
    throw HostMemoryError("frame: out of host memory for a " + std::to_string(camera.width) + " x " +
      std::to_string(camera.height) +
      " image (the image, its depth and the rays' entries): free memory, or "
      "render a smaller image");
  }
}

void FrameBackend::floatImage(Image& image)
{
  if (!FloatKept)
    throw Error("no float image kept: the last frame was not an 8-bit (Rgba8) frame, or it failed");
  const std::size_t numPixels = std::size_t(KeptWidth) * std::size_t(KeptHeight);
  image.width = KeptWidth;
  image.height = KeptHeight;
  image.rgba8 = nullptr;
  image.rgba8OnDevice = false;
  image.rgba.resize(numPixels);
  image.depth.resize(numPixels);
  keptFloatImage(image);
}

} // namespace vfray
