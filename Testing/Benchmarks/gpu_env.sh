#!/usr/bin/env bash
# The VTK build on a machine without VTK, X server or package registry (the GPU machine),
# from the two parts that gpu_pack.sh makes: part 1 (.gpu-gl/gl.tar.xz) the X server and
# Mesa, part 2 (.gpu-vtk/vtk.tar.xz) the VTK libraries, the build tree (build-gpupack/)
# and Blunt Fin. Sourced by gpu_session.sh (steps gl and vtk) and by gpu_pack.sh's check,
# which runs the same functions in a bare root.
#   vfray_unpack PART ROOT   unpacks part 1 or 2 under ROOT (/ on the GPU machine)
#   vfray_env ROOT           exports the environment that finds everything in the packs
#                            (and the carried Xvfb's keymaps for own_xvfb.sh)
#   vfray_xvfb ROOT          starts Xvfb on a free display and exports DISPLAY (and
#                            VFRAY_XVFB_PID, to stop it)
# The packs go to ROOT/opt/vfray/{gl,vtk} (never over the machine's own libraries), the
# build tree to build-gpupack/ in the checkout, which must be seen as /work/main, where it
# was configured (a link is made if it is elsewhere).

VFRAY_CHECKOUT=/work/main

vfray_unpack() {
  local part=$1 root=$2 here
  here=$(pwd -P)
  # The checkout as /work/main (the build tree's paths are absolute).
  if [ "$root" = / ] && [ "$(readlink -f $VFRAY_CHECKOUT 2>/dev/null)" != "$here" ]; then
    [ -e $VFRAY_CHECKOUT ] && { echo "gpu_env: $VFRAY_CHECKOUT exists and is not this checkout" >&2; return 1; }
    mkdir -p "${VFRAY_CHECKOUT%/*}" && ln -s "$here" $VFRAY_CHECKOUT
  fi
  mkdir -p "$root/opt/vfray"
  case $part in
    1)
      tar -C "$root/opt/vfray" -xJf .gpu-gl/gl.tar.xz || return 1
      # Xvfb runs its keymap compiler from the folder it was built with.
      [ -e "$root/usr/bin/xkbcomp" ] || { mkdir -p "$root/usr/bin" && cp "$root/opt/vfray/gl/bin/xkbcomp" "$root/usr/bin/"; }
      ;;
    2)
      tar -C "$root/opt/vfray" -xJf .gpu-vtk/vtk.tar.xz vtk || return 1
      tar -C "$root$VFRAY_CHECKOUT" -xJf .gpu-vtk/vtk.tar.xz build-gpupack || return 1
      # Blunt Fin where the build expects it (../shared/data/bluntfin beside the checkout).
      mkdir -p "$root/work/shared/data"
      [ -e "$root/work/shared/data/bluntfin" ] || ln -s /opt/vfray/vtk/bluntfin "$root/work/shared/data/bluntfin"
      ;;
    *) echo "gpu_env: no part $part" >&2; return 2 ;;
  esac
  # A library of base/ (the compiler's runtime) only where the machine has none of that name.
  local d f name
  for d in "$root/opt/vfray/gl" "$root/opt/vfray/vtk"; do
    [ -d "$d/base" ] || continue
    for f in "$d"/base/*; do
      name=${f##*/}
      if [ "$root" = / ]; then ldconfig -p | grep -q " $name " && continue
      else [ -e "$root/lib/x86_64-linux-gnu/$name" ] && continue; fi
      ln -sf "../base/$name" "$d/lib/$name"
    done
  done
}

vfray_env() {
  local root=$1 p=/opt/vfray
  [ "$root" = / ] || p=$root/opt/vfray
  export LD_LIBRARY_PATH=$p/vtk/lib:$p/gl/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
  export LIBGL_DRIVERS_PATH=$p/gl/dri
  # NVIDIA's driver libraries (GLX, EGL) where the machine mounts them.
  [ -d /usr/local/nvidia/lib64 ] && LD_LIBRARY_PATH=$LD_LIBRARY_PATH:/usr/local/nvidia/lib64
  export PATH=$p/gl/bin:$PATH
  # The X server that own_xvfb.sh starts for each test that opens a window: this one
  # (first on PATH), with its keymaps.
  export VFRAY_XVFB_ARGS="-xkbdir $p/gl/xkb"
  # Open MPI's launcher (vfray-mpi), moved from the prefix it was built for; its ranks
  # started on this node alone (no ssh).
  local pmix=$p/vtk/mpi/lib/x86_64-linux-gnu/pmix2
  export PATH=$p/vtk/mpi/bin:$PATH OPAL_PREFIX=$p/vtk/mpi PMIX_PREFIX=$pmix
  # PMIx takes its plugins' and help texts' folders from the prefix it was built with.
  export PMIX_PKGLIBDIR=$pmix/lib/pmix PMIX_PKGDATADIR=$pmix/share/pmix OMPI_MCA_plm=isolated
}

vfray_xvfb() {
  local root=$1 p=/opt/vfray n
  [ "$root" = / ] || p=$root/opt/vfray
  for n in $(seq 90 99); do
    [ -e "/tmp/.X11-unix/X$n" ] || [ -e "/tmp/.X$n-lock" ] || break
  done
  mkdir -p /tmp/.X11-unix
  "$p/gl/bin/Xvfb" ":$n" -screen 0 1280x1024x24 -noreset -nolisten tcp -xkbdir "$p/gl/xkb" \
    > "${OUT:-/tmp}/xvfb.log" 2>&1 &
  export VFRAY_XVFB_PID=$! # for the caller to stop: a shell's `wait` would wait on it
  export DISPLAY=:$n

  for _ in $(seq 50); do
    [ -e "/tmp/.X11-unix/X$n" ] && return 0
    sleep 0.1
  done
  echo "gpu_env: Xvfb did not start:" >&2
  cat "${OUT:-/tmp}/xvfb.log" >&2
  return 1
}
