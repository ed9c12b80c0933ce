#include "mapper_interop.h"

#include "vtk_compat.h"

#include <vtkOpenGLRenderWindow.h>

// After VTK's OpenGL loader (vtk_compat.h), whose header stands in for OpenGL's.
#include <cuda_gl_interop.h>
#include <cuda_runtime_api.h>

#include <algorithm>

namespace vtkvfray
{

struct DeviceImageBuffer::Impl
{
  vtkOpenGLRenderWindow* Context = nullptr; ///< the context (and device) last asked about
  int Device = -1;
  bool Refused = false; ///< that context and device cannot share a buffer
  std::string Reason;
  GLuint Buffer = 0;
  std::size_t Bytes = 0;
  cudaGraphicsResource_t Resource = nullptr;
  bool Mapped = false;

  /// Not for this context and device: why, kept until they change.
  std::uint8_t* refuse(const std::string& why, cudaError_t e)
  {
    if (e != cudaSuccess)
    {
      cudaGetLastError(); // not left for the next CUDA call to report
      Reason = why + " (" + cudaGetErrorString(e) + ")";
    }
    else
      Reason = why;
    Refused = true;
    unregister();
    return nullptr;
  }

  void unmap() noexcept
  {
    if (Mapped && cudaGraphicsUnmapResources(1, &Resource, nullptr) != cudaSuccess)
      cudaGetLastError();
    Mapped = false;
  }

  void unregister() noexcept
  {
    unmap();
    if (Resource && cudaGraphicsUnregisterResource(Resource) != cudaSuccess)
      cudaGetLastError();
    Resource = nullptr;
  }

  /// The OpenGL side; the context current.
  void deleteBuffer()
  {
    unregister();
    if (Buffer)
      glDeleteBuffers(1, &Buffer);
    Buffer = 0;
    Bytes = 0;
  }
};

DeviceImageBuffer::DeviceImageBuffer()
  : P(std::make_unique<Impl>())
{
}

DeviceImageBuffer::~DeviceImageBuffer()
{
  // The OpenGL buffer goes with its context (releaseGraphicsResources); CUDA's hold on
  // it goes now.
  P->unregister();
}

std::uint8_t* DeviceImageBuffer::map(vtkOpenGLRenderWindow* win, int device, int w, int h)
{
  Impl& d = *P;
  d.unmap();
  if (win != d.Context || device != d.Device)
  {
    // Another context: the buffer and the answer were the last one's. Its buffer is
    // not this context's to delete (it goes with its own, which may be gone).
    d.unregister();
    d.Buffer = 0;
    d.Bytes = 0;
    d.Context = win;
    d.Device = device;
    d.Refused = false;
    d.Reason.clear();

    // The CUDA devices the current context runs on: none for Mesa or another vendor.
    unsigned int count = 0;
    int devices[8] = {};
    const cudaError_t e = cudaGLGetDevices(&count, devices, 8, cudaGLDeviceListAll);
    if (e != cudaSuccess)
      return d.refuse("the OpenGL context does not run on a CUDA device", e);
    if (std::find(devices, devices + std::min(count, 8u), device) == devices + std::min(count, 8u))
      return d.refuse(
        "the OpenGL context runs on another device than CUDA device " + std::to_string(device), cudaSuccess);
  }
  if (d.Refused)
    return nullptr;

  cudaError_t e = cudaSetDevice(device);
  if (e != cudaSuccess)
    return d.refuse("CUDA device " + std::to_string(device) + " cannot be used", e);
  const std::size_t bytes = 4 * std::size_t(w) * std::size_t(h);
  if (bytes != d.Bytes)
  {
    // New storage needs a new registration.
    d.unregister();
    if (!d.Buffer)
      glGenBuffers(1, &d.Buffer);
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, d.Buffer);
    glBufferData(GL_PIXEL_UNPACK_BUFFER, GLsizeiptr(bytes), nullptr, GL_STREAM_DRAW);
    glBindBuffer(GL_PIXEL_UNPACK_BUFFER, 0);
    if (glGetError() != GL_NO_ERROR)
    {
      d.Bytes = 0;
      return d.refuse("OpenGL could not make a pixel buffer of " + std::to_string(bytes) + " bytes", cudaSuccess);
    }
    d.Bytes = bytes;
    e = cudaGraphicsGLRegisterBuffer(&d.Resource, d.Buffer, cudaGraphicsRegisterFlagsWriteDiscard);
    if (e != cudaSuccess)
    {
      d.Resource = nullptr;
      return d.refuse("CUDA could not register the OpenGL pixel buffer", e);
    }
  }
  e = cudaGraphicsMapResources(1, &d.Resource, nullptr);
  if (e != cudaSuccess)
    return d.refuse("CUDA could not map the OpenGL pixel buffer", e);
  d.Mapped = true;
  void* p = nullptr;
  std::size_t mapped = 0;
  e = cudaGraphicsResourceGetMappedPointer(&p, &mapped, d.Resource);
  if (e != cudaSuccess || mapped < bytes)
    return d.refuse("the mapped OpenGL pixel buffer has no address of " + std::to_string(bytes) + " bytes", e);
  d.Reason.clear();
  return static_cast<std::uint8_t*>(p);
}

void DeviceImageBuffer::unmap() noexcept
{
  P->unmap();
}

unsigned int DeviceImageBuffer::handle() const
{
  return P->Buffer;
}

const std::string& DeviceImageBuffer::reason() const
{
  return P->Reason;
}

void DeviceImageBuffer::releaseGraphicsResources(vtkWindow* win)
{
  if (!P->Context || win != static_cast<vtkWindow*>(P->Context))
    return;
  P->deleteBuffer();
  P->Context = nullptr;
  P->Device = -1;
  P->Refused = false;
}

} // namespace vtkvfray
