#!/usr/bin/env bash
# Installs the Debian (bookworm) packages VF-Ray needs to build, run its demo and run its
# tests. Idempotent: returns at once when everything is installed.
set -euo pipefail

packages=(
  cmake ninja-build g++ make          # build
  clang-format                        # the format check of make test
  clang libclang-rt-14-dev libomp-dev # the snapshot fuzzer (libFuzzer, Clang's OpenMP)
  libglm-dev libgtest-dev             # math, unit tests
  paraview-dev python3-paraview       # ParaView 5.11 SDK (its VTK 9.2), VTK Python
  paraview openmpi-bin                # paraview, pvbatch, pvserver, mpiexec (plugin tests)
  python3-scipy                       # Delaunay meshes for tests (Qhull)
  libopenmpi-dev                      # the SDK's CMake package requires MPI's
  libglew-dev                         # the SDK's RenderingOpenGL2 module requires GLEW's
  qtbase5-dev libqt5svg5-dev qttools5-dev libqt5opengl5-dev   # the plugin's GUI part:
  libhdf5-dev libnetcdf-dev libboost-dev                      # ParaView's Qt client, its VTK
  xvfb xauth                          # offscreen rendering for VTK tests
  python3-numpy python3-matplotlib    # benchmark scripts and plots
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  sudo="sudo"
fi
echo "setup: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}"
