#!/usr/bin/env bash
# Runs every test that opens a window (those whose command is own_xvfb.sh, the flagged
# build SanitizedMapperBuild aside) RUNS times in a row with ctest -j4, and stops at the
# first run with a failed test or an X connection error in ctest's log. One line a run.
#   usage: Testing/display_runs.sh BUILD_DIR [RUNS]     (default 50)
set -u
build=$1
runs=${2:-50}
cd "$build" || exit 1
names=$(ctest -N -V 2> /dev/null | awk '/Test command:/ { cmd = $0 } /  Test +#/ { if (cmd ~ /own_xvfb/ && $3 != "SanitizedMapperBuild") print $3; cmd = "" }')
[ -n "$names" ] || { echo "display_runs.sh: no test that opens a window in $build"; exit 1; }
pattern="^($(echo "$names" | sed 's/\./\\./g' | paste -sd'|'))\$"
echo "$(echo "$names" | wc -l) tests, $runs runs"
for i in $(seq 1 "$runs"); do
  start=$(date +%s)
  ctest -R "$pattern" -j4 --output-on-failure > "display-run$i.log" 2>&1
  rc=$?
  x=$(grep -c -E "bad X server connection|Invalid MIT-MAGIC-COOKIE|cannot open display|Could not open display" Testing/Temporary/LastTest.log)
  echo "run $i: exit $rc, $(($(date +%s) - start)) s, X errors $x, $(grep -E 'tests passed|tests failed' "display-run$i.log")"
  [ "$rc" -eq 0 ] && [ "$x" -eq 0 ] || exit 1
done
