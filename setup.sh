#!/usr/bin/env bash
# Installs the Debian packages VF-Ray needs to build, run its demo and run its tests, on
# Debian 12 (bookworm: ParaView 5.11), 13 (trixie: ParaView 5.13) or testing (forky:
# ParaView 6.1). Idempotent: returns at once when everything is installed.
set -euo pipefail

. /etc/os-release
release=${VERSION_CODENAME:-unknown}

packages=(
  cmake ninja-build g++ make          # build
  clang-format                        # the format check of make test
  clang libclang-rt-dev libomp-dev    # the snapshot fuzzer (libFuzzer, Clang's OpenMP)
  libglm-dev libgtest-dev             # math, unit tests
  paraview-dev python3-paraview       # ParaView's SDK (its VTK), VTK Python
  paraview openmpi-bin                # paraview, pvbatch, pvserver, mpiexec (plugin tests)
  python3-scipy                       # Delaunay meshes for tests (Qhull)
  libopenmpi-dev                      # the SDK's CMake package requires MPI's
  python3-dev libfreetype-dev         # ... Python's and FreeType's
  libhdf5-dev libnetcdf-dev libboost-dev   # the plugin's GUI part: ParaView's Qt client, its VTK
  xvfb xauth                          # offscreen rendering for VTK tests
  python3-numpy python3-matplotlib    # benchmark scripts and plots
  python3-pip                         # PyVista for the vfray.pyvista test, from the package index
  dpkg-dev debootstrap                # make package (dpkg-shlibdeps), the platform roots
)
# What differs between the releases: the Qt of ParaView's client, VTK's OpenGL loader.
case "$release" in
  bookworm)
    packages+=(qtbase5-dev libqt5svg5-dev qttools5-dev libqt5opengl5-dev libglew-dev) ;;
  trixie)
    packages+=(qt6-base-dev qt6-base-dev-tools qt6-svg-dev qt6-tools-dev qt6-5compat-dev libglew-dev) ;;
  forky)
    packages+=(qt6-base-dev qt6-base-dev-tools qt6-svg-dev qt6-tools-dev qt6-5compat-dev libvtk9-dev libvtk9-qt-dev) ;;
  *)
    echo "setup: Debian 12 (bookworm), 13 (trixie) or testing (forky) expected, not '${PRETTY_NAME:-$release}'" >&2
    exit 1 ;;
esac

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
