#!/usr/bin/env bash
# The kernel library and the given host test executables built again with fused
# multiply-adds allowed everywhere (-mfma -ffp-contract=fast, what -march=native gives
# with Clang's default contraction or GCC's fast mode), then run. The per-ray code must
# give the same images wherever it is inlined; a compiler fusing each site its own way
# breaks the tests that compare schedules and specialisations bit for bit.
#   usage: contracted_build.sh SOURCE_DIR BINARY_DIR CXX_COMPILER TEST...
# Exits 77 (skipped) where the compiler or the CPU has no FMA.
set -u
src=$1
bin=$2
cxx=$3
shift 3
targets="$*"
[ -n "$targets" ] || { echo "no test executables given"; exit 1; }
if ! grep -qw fma /proc/cpuinfo 2>/dev/null; then
  echo "this CPU has no FMA: skipped"
  exit 77
fi
if ! echo 'int main() { return 0; }' | "$cxx" -x c++ -mfma -ffp-contract=fast -o /dev/null - 2>/dev/null; then
  echo "$cxx does not take -mfma -ffp-contract=fast: skipped"
  exit 77
fi
flags="-mfma -ffp-contract=fast"
cmake -S "$src" -B "$bin" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" \
  -DVFRAY_CORE_ONLY=ON -DVFRAY_ENABLE_CUDA=OFF -DCMAKE_CXX_FLAGS="$flags" > "$bin.configure.log" 2>&1 ||
  { cat "$bin.configure.log"; exit 1; }
# shellcheck disable=SC2086
cmake --build "$bin" -j 2 --target $targets > "$bin.build.log" 2>&1 || { tail -40 "$bin.build.log"; exit 1; }
echo "built with CMAKE_CXX_FLAGS=$flags"
status=0
for t in $targets; do
  "$bin/Testing/Core/$t" --gtest_brief=1 > "$bin/$t.log" 2>&1
  rc=$?
  echo "$t: rc $rc, $(grep -E '^\[  (PASSED|FAILED) ' "$bin/$t.log" | tr '\n' ' ')"
  [ $rc -eq 0 ] || { grep -B2 -A8 'Failure' "$bin/$t.log" | head -40; status=1; }
done
exit $status
