#!/usr/bin/env bash
# Builds a clean copy of this checkout in a Debian root of another release and runs its
# ctest there under Xvfb, then `make demo` on that build: `make test-debian13` (trixie:
# ParaView 5.13, VTK 9.3) and `make test-forky` (forky: ParaView 6.1, VTK 9.6).
#
#   usage: Testing/Platforms/test_in_root.sh RELEASE   (trixie or forky; as root)
#
# The root is made once with debootstrap, from the Debian mirror this machine's apt
# uses, under VFRAY_ROOTS (default /var/tmp/vfray-roots), and kept for the next run
# (roots.sh).
# In it setup.sh installs the release's packages, as on the host. The build has no
# CUDA (the roots have no nvcc: the host's build compiles the CUDA code); the tests
# labelled `host` (sanitized and contracted builds, the fuzzer, the format check) run on
# the host alone. The log, which names ParaView's and VTK's versions, is
# VFRAY_ROOTS/RELEASE-test.log; the exit status is ctest's, or make demo's where that
# failed.
set -euo pipefail

release=${1:?usage: $0 trixie|forky}
case "$release" in
  trixie | forky) ;;
  *) echo "test_in_root: trixie or forky, not '$release'" >&2; exit 2 ;;
esac
src=$(cd "$(dirname "$0")/../.." && pwd)
# shellcheck source=Testing/Platforms/roots.sh
. "$src/Testing/Platforms/roots.sh"
vfray_need_root test_in_root
root=$roots/$release
log=$roots/$release-test.log
vfray_make_root "$release"
trap vfray_unmount EXIT
vfray_mount_root "$root"

# A clean copy of the checkout (what git tracks, and new files it does not ignore), with
# the real data beside it where the host has it (read-only).
rm -rf "$root/src/vfray"
mkdir -p "$root/src/vfray"
(cd "$src" && git ls-files -co --exclude-standard -z | tar --null -cf - -T -) | tar -xf - -C "$root/src/vfray"
[ ! -d "$src/../shared/data" ] || vfray_bind "$(cd "$src/../shared" && pwd)" "$root/src/shared" ro

set +e
{
  echo "test_in_root: $release, checkout $(git -C "$src" rev-parse --short HEAD), $(date -u '+%F %T') UTC"
  chroot "$root" bash -c "cd /src/vfray && ./setup.sh > /var/log/vfray-setup.log 2>&1" ||
    { tail -30 "$root/var/log/vfray-setup.log"; exit 1; }
  grep "^setup:" "$root/var/log/vfray-setup.log" || true
} 2>&1 | tee "$log"
status=${PIPESTATUS[0]}
if [ "$status" -eq 0 ]; then
  # The host's certificates (read-only, after setup.sh, whose packages may write there),
  # so that pip in the root reaches the package index through what the host trusts.
  vfray_bind /etc/ssl/certs "$root/etc/ssl/certs" ro
  chroot "$root" bash -c '
    set -e
    cd /src/vfray
    echo "versions: ParaView $(dpkg-query -W -f="\${Version}" paraview), VTK $(python3 -c \
      "from vtkmodules.vtkCommonCore import vtkVersion; print(vtkVersion.GetVTKVersion())"), \
      $(cmake --version | head -1), $(g++ --version | head -1)"
    start=$(date +%s)
    cmake --preset no-cuda > configure.log 2>&1 || { cat configure.log; exit 1; }
    grep "VF-Ray" configure.log
    cmake --build build-nocuda -j "$(nproc)" > build.log 2>&1 ||
      { grep -E "error|FAILED" -A5 build.log | head -80; exit 1; }
    echo "build: $(( $(date +%s) - start )) s, $(grep -c "warning:" build.log) compiler warnings"
    grep -A3 "warning:" build.log | head -40
    cd build-nocuda
    tests=0
    ctest --output-on-failure -j "$(nproc)" -LE host || tests=$?
    cd ..
    # The README'"'"'s first command, on the build just tested.
    make demo PRESET=no-cuda BUILD=build-nocuda
    exit $tests' 2>&1 | tee -a "$log"
  status=${PIPESTATUS[0]}
fi
set -e
echo "test_in_root: log in $log"
exit "$status"
