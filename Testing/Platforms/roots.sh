# Debian roots for the platform commands (test_in_root.sh, test_package.sh), sourced:
# made once with debootstrap from the Debian mirror this machine's apt uses, kept under
# VFRAY_ROOTS (default /var/tmp/vfray-roots), and mounted for a chroot. As root.

roots=${VFRAY_ROOTS:-/var/tmp/vfray-roots}

vfray_need_root() { # NAME
  if [ "$(id -u)" -ne 0 ]; then
    echo "$1: debootstrap and chroot need root: run it as root (sudo make ...)" >&2
    exit 2
  fi
}

# The mirror of the host's own Debian archive, from its apt sources (deb822 or one-line).
vfray_mirror() {
  local uri
  uri=$(grep -hs '^URIs:' /etc/apt/sources.list.d/*.sources | awk '{print $2}' | grep -v security | head -1)
  [ -n "$uri" ] || uri=$(grep -hs '^deb ' /etc/apt/sources.list /etc/apt/sources.list.d/*.list |
    awk '{print $2}' | grep -v security | head -1)
  [ -n "$uri" ] || { echo "roots: no Debian mirror in /etc/apt's sources" >&2; exit 1; }
  echo "$uri"
}

# vfray_make_root RELEASE: $roots/RELEASE, a minimal root of that release, unless made.
vfray_make_root() {
  local release=$1 root=$roots/$1 script
  mkdir -p "$roots"
  [ -f "$root/.vfray-root" ] && return 0
  command -v debootstrap > /dev/null || DEBIAN_FRONTEND=noninteractive apt-get install -y -qq debootstrap
  # A debootstrap older than the release names no script for it: testing's is sid's.
  script=/usr/share/debootstrap/scripts/$release
  [ -e "$script" ] || script=/usr/share/debootstrap/scripts/sid
  rm -rf "$root"
  echo "roots: making the $release root in $root from $(vfray_mirror)"
  debootstrap --variant=minbase "$release" "$root" "$(vfray_mirror)" "$script" > "$roots/$release-debootstrap.log" 2>&1 ||
    { tail -20 "$roots/$release-debootstrap.log"; exit 1; }
  touch "$root/.vfray-root"
}

# What vfray_bind and vfray_mount_root mounted, unmounted in reverse by vfray_unmount.
vfray_mounted=()
vfray_unmount() {
  local i
  for ((i = ${#vfray_mounted[@]} - 1; i >= 0; i--)); do umount -l "${vfray_mounted[i]}" 2> /dev/null || true; done
  vfray_mounted=()
}
vfray_bind() { # SOURCE TARGET [ro]
  mkdir -p "$2"
  mountpoint -q "$2" || { mount --bind "$1" "$2" && vfray_mounted+=("$2"); }
  [ "${3:-}" != ro ] || mount -o remount,bind,ro "$2"
}

# vfray_mount_root ROOT: the kernel's file systems and the host's resolver in ROOT, and
# apt told to take an archive served from a snapshot, whose release files say they
# expired.
vfray_mount_root() {
  local root=$1
  mountpoint -q "$root/proc" || { mount -t proc proc "$root/proc" && vfray_mounted+=("$root/proc"); }
  vfray_bind /dev "$root/dev"
  vfray_bind /dev/pts "$root/dev/pts"
  vfray_bind /sys "$root/sys"
  mkdir -p "$root/dev/shm"
  mountpoint -q "$root/dev/shm" || { mount -t tmpfs shm "$root/dev/shm" && vfray_mounted+=("$root/dev/shm"); }
  cp /etc/resolv.conf "$root/etc/resolv.conf" 2> /dev/null || true
  echo 'Acquire::Check-Valid-Until "false";' > "$root/etc/apt/apt.conf.d/99vfray-snapshot"
}
