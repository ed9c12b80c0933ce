// The 8-bit image kept on the GPU from the ray caster to the display: an OpenGL pixel
// buffer that CUDA maps, which the CUDA backend writes an 8-bit frame's image into
// (RenderOptions::deviceRgba8) and the display then makes its texture from, so the image
// never goes to the host and back. It needs the OpenGL context to run on the CUDA device
// the mapper renders with (NVIDIA's OpenGL on that card); elsewhere (Mesa, another GPU,
// no device, a build without CUDA) it says why not, and the image comes to the host as
// before. Not part of the public API.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

class vtkOpenGLRenderWindow;
class vtkWindow;

namespace vtkvfray
{

class DeviceImageBuffer
{
public:
  DeviceImageBuffer();
  ~DeviceImageBuffer();
  DeviceImageBuffer(const DeviceImageBuffer&) = delete;
  DeviceImageBuffer& operator=(const DeviceImageBuffer&) = delete;

  /// Maps a pixel buffer of `win`'s context (current) for CUDA device `device`, made or
  /// remade for w x h RGBA8 pixels, and returns its device address; null where it cannot
  /// (reason() says why), and then for that context and device until they change.
  std::uint8_t* map(vtkOpenGLRenderWindow* win, int device, int w, int h);
  /// Gives the buffer back to OpenGL: CUDA's writes are then visible to it. Nothing
  /// where it is not mapped.
  void unmap() noexcept;
  /// The OpenGL buffer (0 where none), to upload a texture from once unmapped.
  unsigned int handle() const;
  /// Why the last map() gave null (empty after one that succeeded).
  const std::string& reason() const;

  /// Frees the buffer and CUDA's registration of it (the context current).
  void releaseGraphicsResources(vtkWindow* win);

private:
  struct Impl;
  std::unique_ptr<Impl> P;
};

} // namespace vtkvfray
