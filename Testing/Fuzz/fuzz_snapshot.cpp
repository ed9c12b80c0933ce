// libFuzzer target: the input's bytes read as a snapshot (readSnapshot from memory),
// then what a renderer builds from what was read: the layout of its mesh, the table of
// its transfer function and its camera. Each either succeeds or throws vfray::Error
// with a message; anything else (a sanitizer report, another exception, an allocation
// past -malloc_limit_mb, a hang) is a finding. Run by fuzz_snapshot.sh.
#include "vfray/camera.h"
#include "vfray/error.h"
#include "vfray/layout.h"
#include "vfray/scene.h"
#include "vfray/transfer_function.h"

#include <omp.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

namespace
{
// The reader bounds the counts by the input's size (-max_len); this keeps a layout
// small even where a run is given longer inputs, so every execution stays fast.
constexpr std::size_t kMaxFuzzTets = 4096;
constexpr std::size_t kMaxFuzzPoints = 4096;

/// A refusal must say what is wrong: an empty message is a finding too.
void checkMessage(const vfray::Error& e)
{
  if (std::string(e.what()).empty())
  {
    std::fprintf(stderr, "vfray::Error with an empty message\n");
    std::abort();
  }
}

template <typename F>
void refusedOrDone(F&& f)
{
  try
  {
    f();
  }
  catch (const vfray::Error& e)
  {
    checkMessage(e);
  }
}
} // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***)
{
  // One thread: the machine's cores are the fuzzer's processes', and a thread pool per
  // layout would cost more than the layout.
  omp_set_num_threads(1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size)
{
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  vfray::Scene s;
  try
  {
    s = vfray::readSnapshot(in, "input");
  }
  catch (const vfray::Error& e)
  {
    checkMessage(e);
    return 0;
  }
  if (s.mesh.numTets() <= kMaxFuzzTets && s.mesh.numPoints() <= kMaxFuzzPoints)
    refusedOrDone([&] { vfray::buildLayout(vfray::arraysOf(s.mesh)); });
  refusedOrDone([&] { vfray::TFTable table(s.tf); });
  refusedOrDone([&] { vfray::Camera::fromDesc(s.camera); });
  return 0;
}
