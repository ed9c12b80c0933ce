// What the device-fault tests inject: another process holding the device's memory
// (device_memory_hog, its path VFRAY_DEVICE_HOG) and a kernel launch that fails mid-frame
// (the CUDA backend's VFRAY_CUDA_INJECT_FAULT). For test_device_faults and the mapper's
// test_mapper_device_faults.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace vfray_test
{

/// device_memory_hog in a process of its own, holding all but `keepMiB` of the free
/// device memory until release().
class MemoryHog
{
public:
  explicit MemoryHog(std::size_t keepMiB)
  {
    int in[2], out[2];
    if (pipe(in) != 0 || pipe(out) != 0)
      return;
    Pid = fork();
    if (Pid == 0)
    {
      dup2(in[0], 0);
      dup2(out[1], 1);
      close(in[1]);
      close(out[0]);
      const std::string keep = std::to_string(keepMiB);
      execl(VFRAY_DEVICE_HOG, VFRAY_DEVICE_HOG, keep.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    close(in[0]);
    close(out[1]);
    Stdin = in[1];
    FILE* said = fdopen(out[0], "r");
    char line[64] = {};
    if (said && std::fgets(line, sizeof line, said))
      Said = line;
    if (said)
      std::fclose(said);
  }
  ~MemoryHog() { release(); }
  MemoryHog(const MemoryHog&) = delete;
  MemoryHog& operator=(const MemoryHog&) = delete;

  /// What it said: "held N MiB" once it holds the memory.
  const std::string& said() const { return Said; }
  /// Ends it and waits for it: its memory is free again.
  void release()
  {
    if (Stdin >= 0)
      close(Stdin);
    Stdin = -1;
    if (Pid > 0)
      waitpid(Pid, nullptr, 0);
    Pid = -1;
  }

private:
  pid_t Pid = -1;
  int Stdin = -1;
  std::string Said;
};

/// The fault injection of the CUDA backend's trace stage, on for a scope.
struct InjectedFault
{
  InjectedFault() { setenv("VFRAY_CUDA_INJECT_FAULT", "trace", 1); }
  ~InjectedFault() { unsetenv("VFRAY_CUDA_INJECT_FAULT"); }
  InjectedFault(const InjectedFault&) = delete;
  InjectedFault& operator=(const InjectedFault&) = delete;
};
} // namespace vfray_test
