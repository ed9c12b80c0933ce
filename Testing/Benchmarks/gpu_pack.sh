#!/usr/bin/env bash
# Packs the VTK build for the GPU machine, which has CUDA but no VTK, no X server and no
# package registry, and takes at most 64 MiB a call: so in two parts, each carried by one
# call of the device tool (gpu_session.sh's steps gl and vtk unpack them; see
# README.md#the-vtk-build-on-the-gpu-machine).
#   part 1, .gpu-gl/gl.tar.xz:   Xvfb, xkbcomp and the keymaps, Mesa (llvmpipe) and the
#                                libraries they load
#   part 2, .gpu-vtk/vtk.tar.xz: build-gpupack/ (cmake --preset gpu-pack: sm_90 only, no
#                                plugin) without objects, the VTK libraries and the rest
#                                that it loads, Open MPI's launcher, Blunt Fin
# Neither holds the C library (the machine's is newer and must be used); the compiler's
# runtime (libstdc++, libgcc_s, libgomp) goes in base/, used only where the machine lacks
# it; nor the CUDA driver, which is the machine's.
#   usage: Testing/Benchmarks/gpu_pack.sh STEP...   (build pack check; pack-gl, pack-vtk: one part)
#   check: unpacks both parts into a bare root (the C library, libstdc++ and /bin/sh
#   only), resolves every library of every program there (ld.so --list) and runs Xvfb,
#   a mapper test, vfray-demo and vfray-mpi on 2 ranks in it.
set -eu
cd "$(dirname "$0")/../.."
B=build-gpupack
GL=.gpu-gl
VTK=.gpu-vtk
BARE=${BARE:-/tmp/vfray-bare}
MULTIARCH=/usr/lib/x86_64-linux-gnu

# Libraries never carried: the C library's, and the CUDA driver's.
system_lib() { [[ $1 =~ ^(ld-linux-x86-64|libc|libm|libmvec|libpthread|libdl|librt|libresolv|libutil|libanl)\.so || $1 =~ ^(libcuda|libnvidia-) ]]; }
base_lib() { [[ $1 =~ ^(libstdc\+\+|libgcc_s|libgomp)\.so ]]; }
is_elf() { [ -f "$1" ] && [ "$(head -c 4 "$1" | od -An -c | tr -d ' ')" = "177ELF" ]; }

# closure DEST EXCLUDE_DIR ELF...: the libraries the ELF files load, copied into DEST/lib
# (or DEST/base), skipping those of EXCLUDE_DIR (the other part) and of the build tree.
closure() {
  local dest=$1 exclude=$2 path name
  shift 2
  mkdir -p "$dest/lib" "$dest/base"
  ldd "$@" 2>/dev/null | awk '/=> \// {print $1, $3}' | sort -u | while read -r name path; do
    system_lib "$name" && continue
    case $path in "$PWD/$B"/*) continue ;; esac
    [ -n "$exclude" ] && [ -e "$exclude/lib/$name" ] && continue
    if base_lib "$name"; then cp -L "$path" "$dest/base/$name"; else cp -L "$path" "$dest/lib/$name"; fi
  done
  if ldd "$@" 2>/dev/null | grep -q "not found"; then
    echo "gpu_pack: unresolved libraries here:" >&2
    ldd "$@" | grep "not found" | sort -u >&2
    return 1
  fi
}

build_elves() { find "$B" -path "$B/CMakeFiles" -prune -o -path '*/CMakeFiles/*' -prune -o -path '*/python3*' -prune -o -type f -print | while read -r f; do is_elf "$f" && echo "$f"; done; }

pack_gl() {
  local s=/tmp/vfray-pack-gl
  rm -rf "$s" && mkdir -p "$s/gl/bin" "$s/gl/dri"
  cp /usr/bin/Xvfb /usr/bin/xkbcomp "$s/gl/bin/"
  cp "$MULTIARCH/dri/swrast_dri.so" "$s/gl/dri/"
  cp -r /usr/share/X11/xkb "$s/gl/xkb"
  # glvnd dispatches to the vendor the X server names (Mesa), loaded by name.
  closure "$s/gl" "" /usr/bin/Xvfb /usr/bin/xkbcomp "$MULTIARCH/dri/swrast_dri.so" "$MULTIARCH/libGLX_mesa.so.0"
  cp -L "$MULTIARCH/libGLX_mesa.so.0" "$s/gl/lib/"
  mkdir -p "$GL"
  tar -C "$s" -cf - gl | xz -9 -T0 > "$GL/gl.tar.xz"
  echo "part 1: $(du -b "$GL/gl.tar.xz" | cut -f1) bytes ($(du -sb "$s/gl" | cut -f1) unpacked)"
}

# pack_mpi DEST: Open MPI's launcher for vfray-mpi in DEST/mpi, laid out as under the
# prefix /usr it was built for (OPAL_PREFIX and PMIx's folder variables move it, in
# gpu_env.sh): orterun as mpiexec, Open MPI's and PMIx's plugins, which they load by name
# so that no closure finds them, and their help texts; the libraries those load in
# DEST/lib.
pack_mpi() {
  local m=$1/mpi o=lib/x86_64-linux-gnu
  mkdir -p "$m/bin" "$m/$o/openmpi/lib" "$m/$o/pmix2/lib" "$m/share"
  cp /usr/bin/orterun "$m/bin/mpiexec"
  cp /usr/bin/orted "$m/bin/"
  cp -r "$MULTIARCH/openmpi/lib/openmpi3" "$m/$o/openmpi/lib/"
  cp -r "$MULTIARCH/pmix2/lib/pmix" "$m/$o/pmix2/lib/"
  cp -r "$MULTIARCH/pmix2/share" "$m/$o/pmix2/"
  cp -r /usr/share/openmpi "$m/share/"
  closure "$1" /tmp/vfray-pack-gl/gl "$m"/bin/* "$m/$o"/openmpi/lib/openmpi3/*.so "$m/$o"/pmix2/lib/pmix/*.so
}

pack_vtk() {
  local s=/tmp/vfray-pack-vtk elves
  [ -d "$B" ] || { echo "gpu_pack: no $B (step build first)" >&2; return 1; }
  [ -d /tmp/vfray-pack-gl/gl ] || { echo "gpu_pack: part 1 first (it is left out of part 2)" >&2; return 1; }
  rm -rf "$s" && mkdir -p "$s/vtk"
  mapfile -t elves < <(build_elves)
  closure "$s/vtk" /tmp/vfray-pack-gl/gl "${elves[@]}"
  pack_mpi "$s/vtk"
  cp -r ../shared/data/bluntfin "$s/vtk/bluntfin"
  # The Delaunay cube's mesh, which needs SciPy and VTK's Python modules to make.
  /usr/bin/python3 Testing/Tools/delaunay_cube.py "$B/Testing/Tools/delaunay_cube.vtu" > /dev/null
  # The build tree without what only building needs; its programs stripped.
  tar -C . -cf - --exclude='*.o' --exclude='*.a' --exclude=.ninja_deps --exclude=.ninja_log \
    --exclude=build.ninja --exclude='*/CMakeFiles/*' --exclude="$B/CMakeFiles" --exclude='*.png' "$B" | tar -C "$s" -xf -
  (cd "$s" && for f in "${elves[@]}"; do strip --strip-unneeded "$f"; done)
  mkdir -p "$VTK"
  tar -C "$s" -cf - vtk "$B" | xz -9 -T0 > "$VTK/vtk.tar.xz"
  echo "part 2: $(du -b "$VTK/vtk.tar.xz" | cut -f1) bytes ($(du -sb "$s" | cut -f1) unpacked)"
  echo "the working tree beside them: $(git ls-files -z | du -cb --files0-from=- | tail -1 | cut -f1) bytes"
}

bare_root() {
  local f
  umount_bare
  rm -rf "$BARE" && mkdir -p "$BARE"/{bin,usr/bin,lib64,tmp,dev,proc,work/main} "$BARE$MULTIARCH"
  ln -s usr/lib "$BARE/lib"
  chmod 1777 "$BARE/tmp"
  cp /lib64/ld-linux-x86-64.so.2 "$BARE/lib64/"
  for f in libc.so.6 libm.so.6 libmvec.so.1 libpthread.so.0 libdl.so.2 librt.so.1 libresolv.so.2 libstdc++.so.6 libgcc_s.so.1; do
    cp -L "$MULTIARCH/$f" "$BARE$MULTIARCH/"
  done
  cp /bin/dash "$BARE/bin/sh"
  cp /usr/bin/env "$BARE/usr/bin/"
  git ls-files -z | xargs -0 cp --parents -t "$BARE/work/main"
  mount --bind /dev "$BARE/dev"
  mount -t proc proc "$BARE/proc"
}
umount_bare() {
  mountpoint -q "$BARE/dev" && umount "$BARE/dev"
  mountpoint -q "$BARE/proc" && umount "$BARE/proc"
  true
}

check() {
  # shellcheck source=Testing/Benchmarks/gpu_env.sh
  . Testing/Benchmarks/gpu_env.sh
  bare_root
  trap umount_bare EXIT
  # The checkout's copy of the parts, unpacked by the functions the GPU machine runs.
  cp -r "$GL" "$VTK" "$BARE/work/main/"
  (cd "$BARE/work/main" && vfray_unpack 1 "$BARE" && vfray_unpack 2 "$BARE")
  local env="LD_LIBRARY_PATH=/opt/vfray/vtk/lib:/opt/vfray/gl/lib LIBGL_DRIVERS_PATH=/opt/vfray/gl/dri"
  local missing=0 f
  while read -r f; do
    if chroot "$BARE" /usr/bin/env -i $env /lib64/ld-linux-x86-64.so.2 --list "$f" 2>&1 | grep -q "not found"; then
      echo "unresolved in the bare root: $f"
      chroot "$BARE" /usr/bin/env -i $env /lib64/ld-linux-x86-64.so.2 --list "$f" | grep "not found"
      missing=1
    fi
  done < <(cd "$BARE" && find opt/vfray work/main/$B -type f \( -name '*.so*' -o -perm -u+x \) | while read -r g; do is_elf "$g" && echo "/$g"; done)
  [ $missing = 0 ] && echo "every library of every program resolves in the bare root"
  # Xvfb, then programs that draw, with nothing of this machine's.
  chroot "$BARE" /usr/bin/env -i $env /opt/vfray/gl/bin/Xvfb :95 -screen 0 1280x1024x24 -noreset -nolisten tcp \
    -xkbdir /opt/vfray/gl/xkb > "$BARE/tmp/xvfb.log" 2>&1 &
  local xvfb=$!
  for _ in $(seq 50); do [ -e "$BARE/tmp/.X11-unix/X95" ] && break; sleep 0.1; done
  local rc=0
  local run="chroot $BARE /usr/bin/env -i $env DISPLAY=:95 VFRAY_BLUNTFIN_DIR=/opt/vfray/vtk/bluntfin"
  $run /work/main/$B/Testing/Mapper/TestVFRayMapperRegression Default -V /work/main/Testing/Data/Baseline/TestVFRayMapperDefault.png -T /tmp || rc=1
  $run /work/main/$B/Testing/Mapper/test_mapper_image --gtest_filter='*WaveletSquare*' || rc=1
  $run /work/main/$B/Testing/Benchmarks/vfray-demo --size 64 --frames 1 --vtk-frames 1 --out /tmp/demo || rc=1
  # The carried launcher, as gpu_env.sh sets it up (HOME: PMIx looks there first).
  local pmix=/opt/vfray/vtk/mpi/lib/x86_64-linux-gnu/pmix2
  $run HOME=/tmp OPAL_PREFIX=/opt/vfray/vtk/mpi PMIX_PREFIX=$pmix PMIX_PKGLIBDIR=$pmix/lib/pmix \
    PMIX_PKGDATADIR=$pmix/share/pmix OMPI_MCA_plm=isolated OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 HWLOC_COMPONENTS=-gl \
    /opt/vfray/vtk/mpi/bin/mpiexec --oversubscribe -n 2 /work/main/$B/Testing/Benchmarks/vfray-mpi --scene default \
    --size 64 --frames 1 --warmup 0 --threads 1 || rc=1
  kill $xvfb
  [ $missing = 0 ] && [ $rc = 0 ] && echo "bare root: all passed"
  return $((missing | rc))
}

for step in "$@"; do
  case $step in
    build) cmake --preset gpu-pack > "$B.configure.log" 2>&1 && cmake --build "$B" ;;
    pack) pack_gl && pack_vtk ;;
    pack-gl) pack_gl ;;
    pack-vtk) pack_vtk ;;
    check) check ;;
    *) echo "unknown step $step" >&2; exit 2 ;;
  esac
done
