#!/usr/bin/env bash
# Runs a command on an X server of its own: an Xvfb that picks a free display itself
# (-displayfd), with a cookie of its own, -noreset and no TCP, stopped when the command
# ends. Every test that opens a window runs through it (vfray_add_x_test in
# Testing/CMakeLists.txt): no two tests share a server, and none depends on the server
# that ctest was started under.
#   usage: own_xvfb.sh COMMAND [ARGS...]     exit status: the command's
# Environment: VFRAY_XVFB, the server (default: Xvfb on PATH); VFRAY_XVFB_ARGS, more
# arguments for it (gpu_env.sh gives the carried server its keymaps). Without an Xvfb
# the command runs on the display it inherited, if any.
#
# Why: an X server resets when its last client disconnects unless it runs with -noreset,
# and a connection that arrives during the reset is closed before the server answers, so
# XOpenDisplay returns NULL and VTK stops with "bad X server connection". On a server
# shared by tests that start and stop at any time (xvfb-run without -noreset), or in one
# program that opens a display again after closing it (ParaView checks OpenGL in a
# window of its own first), such a moment comes now and then (Testing/README.md).
set -u

xvfb=${VFRAY_XVFB:-$(command -v Xvfb || true)}
if [ -z "$xvfb" ]; then
  if [ -n "${DISPLAY:-}" ]; then
    echo "own_xvfb.sh: no Xvfb; on the inherited display $DISPLAY" >&2
    exec "$@"
  fi
  echo "own_xvfb.sh: no Xvfb and no DISPLAY" >&2
  exit 1
fi

dir=$(mktemp -d "${TMPDIR:-/tmp}/vfray-xvfb.XXXXXX") || exit 1
pid=
# shellcheck disable=SC2317  # (the traps call it)
stop() {
  if [ -n "$pid" ]; then
    kill "$pid" 2> /dev/null
    wait "$pid" 2> /dev/null
  fi
  rm -rf "$dir"
}
trap stop EXIT
trap 'exit 143' TERM
trap 'exit 130' INT

# One MIT-MAGIC-COOKIE-1 entry for any address and any display number (family 0xffff,
# empty address and number), so the file is complete before the server picks its number.
auth=$dir/Xauthority
{
  printf '\377\377\000\000\000\000\000\022MIT-MAGIC-COOKIE-1\000\020'
  head -c 16 /dev/urandom
} > "$auth" || exit 1

# The server writes its display number to the pipe once it accepts connections.
mkfifo "$dir/displayfd" || exit 1
# shellcheck disable=SC2086
"$xvfb" -displayfd 3 -screen 0 1280x1024x24 -noreset -nolisten tcp -auth "$auth" \
  ${VFRAY_XVFB_ARGS:-} 3> "$dir/displayfd" > "$dir/log" 2>&1 < /dev/null &
pid=$!
number=
read -r -t 60 number < "$dir/displayfd"
case $number in
  '' | *[!0-9]*)
    echo "own_xvfb.sh: $xvfb did not start:" >&2
    cat "$dir/log" >&2
    exit 1
    ;;
esac

# MPI's hwloc (in ParaView's programs) looks for GPUs on the displays :0 to :9, which
# here are other tests' servers; they refuse it ("Invalid MIT-MAGIC-COOKIE-1 key", a
# dozen lines a program). Without its GL component it opens no display.
export HWLOC_COMPONENTS=${HWLOC_COMPONENTS:--gl}
DISPLAY=:$number XAUTHORITY=$auth "$@"
rc=$?
exit $rc
