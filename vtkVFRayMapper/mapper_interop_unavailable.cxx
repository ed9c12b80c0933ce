// A build without CUDA: the 8-bit image always comes to the host.
#include "mapper_interop.h"

namespace vtkvfray
{

struct DeviceImageBuffer::Impl
{
  std::string Reason = "this build has no CUDA";
};

DeviceImageBuffer::DeviceImageBuffer()
  : P(std::make_unique<Impl>())
{
}

DeviceImageBuffer::~DeviceImageBuffer() = default;

std::uint8_t* DeviceImageBuffer::map(vtkOpenGLRenderWindow*, int, int, int)
{
  return nullptr;
}

void DeviceImageBuffer::unmap() noexcept {}

unsigned int DeviceImageBuffer::handle() const
{
  return 0;
}

const std::string& DeviceImageBuffer::reason() const
{
  return P->Reason;
}

void DeviceImageBuffer::releaseGraphicsResources(vtkWindow*) {}

} // namespace vtkvfray
