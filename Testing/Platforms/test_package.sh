#!/usr/bin/env bash
# `make test-package`: the Debian package that `make package` built (BUILD/vfray_*.deb)
# installed with apt into a clean root of this machine's release, checked as a user would
# use it with nothing set by hand, then removed, and checked to have left nothing.
#
#   usage: Testing/Platforms/test_package.sh BUILD   (as root)
#
# The checks (package_checks.sh, run in the root), each of which fails the run:
#   - apt resolves the package's dependencies from Debian alone and installs it;
#   - pvpython, with no LoadPlugin and no PV_PLUGIN_PATH, offers "VF-Ray Volume" and
#     draws the Wavelet scene as the mapper's baseline (Testing/ParaView/check_autoload.py);
#   - the GUI, without the Plugin Manager, switches the same scene to "VF-Ray Volume" and
#     matches the baseline (Testing/ParaView/gui_select_vfray.xml.in without its steps
#     that load the plugin);
#   - the system python3 imports vfray and draws the Wavelet scene as the baseline
#     (Testing/Mapper/test_regression.py);
#   - vfray-convert and vfray-bench are on PATH: a .vtu to a snapshot, drawn;
#   - after apt-get remove, none of the package's files, its line in ParaView's list of
#     plugin lists, nor its diversion is left, and pvpython no longer offers it.
#
# The clean root is $VFRAY_ROOTS/RELEASE (roots.sh), made once and never changed: each run
# installs into an overlay of it that is thrown away after, with the packages apt
# downloads kept in $VFRAY_ROOTS/RELEASE-apt-cache for the next run. The log is
# $VFRAY_ROOTS/RELEASE-package.log.
set -euo pipefail

build=${1:?usage: $0 BUILD}
src=$(cd "$(dirname "$0")/../.." && pwd)
# shellcheck source=Testing/Platforms/roots.sh
. "$src/Testing/Platforms/roots.sh"
vfray_need_root test_package
deb=$(ls "$build"/vfray_*.deb 2> /dev/null | head -1)
[ -n "$deb" ] || { echo "test_package: no $build/vfray_*.deb: make package first" >&2; exit 2; }
release=$(. /etc/os-release && echo "$VERSION_CODENAME")
vfray_make_root "$release"
log=$roots/$release-package.log
work=$roots/$release-package
cache=$roots/$release-apt-cache

# The overlay's folders, unless something is still mounted under them (the host's /dev
# among them): never removed through a mount.
remove_work() {
  if grep -q " $work/" /proc/mounts; then
    echo "test_package: $work still has mounts; not removed" >&2
  else
    rm -rf --one-file-system "$work"
  fi
}
cleanup() {
  vfray_unmount
  remove_work
}
trap cleanup EXIT
remove_work
mkdir -p "$work/upper" "$work/work" "$work/root" "$cache/partial"
mount -t overlay overlay -o "lowerdir=$roots/$release,upperdir=$work/upper,workdir=$work/work" "$work/root"
vfray_mounted+=("$work/root")
root=$work/root
vfray_mount_root "$root"
vfray_bind "$cache" "$root/var/cache/apt/archives"

# What the checks read: the package, the test scripts and the baselines they compare with.
check=$root/tmp/vfray-check
mkdir -p "$check/Testing/Mapper" "$check/out"
cp "$deb" "$check/"
cp -r "$src/Testing/ParaView" "$src/Testing/Data" "$check/Testing/"
cp "$src/Testing/Mapper/test_regression.py" "$check/Testing/Mapper/"
# The GUI test without its steps through Tools > Manage Plugins.
grep -v -E 'menuTools|PluginManagerDialog' "$src/Testing/ParaView/gui_select_vfray.xml.in" |
  sed -e "s|@VFRAY_GUI_SETUP@|/tmp/vfray-check/Testing/ParaView/gui_setup.py|" \
    -e "s|@VFRAY_BASELINE_DIR@|/tmp/vfray-check/Testing/Data/Baseline|" > "$check/gui.xml"

cp "$src/Testing/Platforms/package_checks.sh" "$check/"

set +e
chroot "$root" bash /tmp/vfray-check/package_checks.sh "$release" 2>&1 | tee "$log"
status=${PIPESTATUS[0]}
set -e
echo "test_package: log in $log"
exit "$status"
