#!/usr/bin/env bash
# Each saving of a frame (issue 7) timed with and without it, side by side in one run
# of vfray-bench per case (--interleave: the two in alternating order, frame by frame),
# and the device or host bytes per tet of each scene. One log per case in OUT;
# savings_report.py turns them into a table.
#   usage: Testing/Benchmarks/savings.sh BACKEND OUT
#   environment: BENCH (vfray-bench), SNAP (Blunt Fin snapshot), SIZE (WxH),
#                FRAMES, WARMUP
set -u
BACKEND=$1
OUT=$2
BENCH=${BENCH:-build/Testing/Benchmarks/vfray-bench}
SNAP=${SNAP:-.data/bf512.vfs}
SIZE=${SIZE:-1024x1024}
FRAMES=${FRAMES:-60}
WARMUP=${WARMUP:-5}
mkdir -p "$OUT"

run() {
  local name=$1
  shift
  {
    echo "case: $name"
    echo "command: vfray-bench --backend $BACKEND --frames $FRAMES --warmup $WARMUP $*"
    "$BENCH" --backend "$BACKEND" --frames "$FRAMES" --warmup "$WARMUP" "$@" 2>&1
    echo "rc: $?"
  } > "$OUT/$name.log"
  grep -E "^(rc|with/without)" "$OUT/$name.log" | tr '\n' ' ' | sed "s/^/$name: /"
  echo
}

bf() { run "$@" --snapshot "$SNAP" --size "$SIZE"; }

# Specialised per-ray code against the unspecialised, for each feature set.
bf spec-perspective --interleave specialise
bf spec-parallel --interleave specialise --parallel
bf spec-depth --interleave specialise --depth
bf spec-no-early-termination --interleave specialise --early 1
bf spec-cell-scalars --interleave specialise --cell-scalars
# The other integration modes (spec-perspective is exact), each as vfray-bench names it.
for mode in $("$BENCH" --list integration); do
  [ "$mode" = exact ] || bf "spec-$mode" --interleave specialise --integration "$mode"
done
# What each feature costs: the specialised frame with it against the one without
# (spec-perspective), from the lines above; and cell scalars against split cells.
bf cells-split --split-cells
# Transparent ranges: an opaque band on 5% of the scalar range.
bf skip-band --interleave skip-transparent --tf band
# The screen footprint: faces off the view culled, faces reaching behind the eye bounded
# by the pixels that can see them (the eye close to the mesh, and inside it).
bf cull-orbit --interleave cull-footprint
bf cull-zoom8 --interleave cull-footprint --zoom 8
bf cull-eye-inside --interleave cull-footprint --eye-inside
run cull-default-eye-inside --scene default --size "$SIZE" --interleave cull-footprint --eye-inside
# Uploads: camera-only, transfer-function-only, scalar-switching and new-mesh frames
# with the device data reused and not (zero bytes on OpenMP, which uploads nothing).
bf uploads --uploads
# Bytes per tet of scenes that hold different arrays: no zero-volume tet (no bitset).
run memory-default-scene --scene default --n 32 --size "$SIZE"
run memory-default-scene-psitable --scene default --n 32 --size "$SIZE" --integration psitable
