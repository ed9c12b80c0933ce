#!/usr/bin/env bash
# The kernel library and the given host test executables built again with other
# compiler flags, then run:
#   contracted: fused multiply-adds allowed everywhere (-mfma -ffp-contract=fast, what
#     -march=native gives with Clang's default contraction or GCC's fast mode). The
#     per-ray code must give the same images wherever it is inlined; a compiler fusing
#     each site its own way breaks the tests that compare schedules and
#     specialisations bit for bit. Exits 77 (skipped) where the compiler or the CPU has
#     no FMA.
#   sanitized: AddressSanitizer and UndefinedBehaviorSanitizer, every report an error
#     (-fno-sanitize-recover). Exits 77 where the compiler has neither.
#   sanitized-mapper: the same for vtkVFRayMapper and the given tests of Testing/Mapper
#     (VTK itself as installed), which need a display. Leaks are not looked for: VTK's
#     and Mesa's singletons outlive main.
# CONFIG is what BINARY_DIR configures: `core` (the kernel library alone) or `mapper`
# (vtkVFRayMapper too), so that sanitized and sanitized-mapper can share one build and
# compile the kernel library once. The tests run from Testing/Core, or Testing/Mapper
# for sanitized-mapper.
#   usage: flagged_build.sh contracted|sanitized|sanitized-mapper SOURCE_DIR BINARY_DIR CXX_COMPILER core|mapper TEST...
set -u
mode=$1
src=$2
bin=$3
cxx=$4
what=$5
shift 5
targets="$*"
[ -n "$targets" ] || { echo "no test executables given"; exit 1; }
case $mode in
  contracted)
    flags="-mfma -ffp-contract=fast"
    if ! grep -qw fma /proc/cpuinfo 2>/dev/null; then
      echo "this CPU has no FMA: skipped"
      exit 77
    fi
    ;;
  sanitized | sanitized-mapper)
    flags="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g1"
    # Leaks are looked for too (in the kernel library's tests); a report is a failure.
    leaks=$([ "$mode" = sanitized ] && echo 1 || echo 0)
    export ASAN_OPTIONS="detect_leaks=$leaks:abort_on_error=0:exitcode=23"
    export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
    ;;
  *)
    echo "unknown mode '$mode' (contracted or sanitized)"
    exit 1
    ;;
esac
# shellcheck disable=SC2086
if ! echo 'int main() { return 0; }' | "$cxx" -x c++ $flags -o /dev/null - 2>/dev/null; then
  echo "$cxx does not take $flags: skipped"
  exit 77
fi
linker=$([ "$mode" != contracted ] && echo "$flags")
tests=Testing/Core
[ "$mode" = sanitized-mapper ] && tests=Testing/Mapper
case $what in
  core) config=(-DVFRAY_CORE_ONLY=ON) ;;
  mapper) config=(-DVFRAY_CORE_ONLY=OFF -DVFRAY_ENABLE_PARAVIEW=OFF) ;;
  *)
    echo "unknown configuration '$what' (core or mapper)"
    exit 1
    ;;
esac
cmake -S "$src" -B "$bin" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER="$cxx" \
  "${config[@]}" -DVFRAY_ENABLE_CUDA=OFF -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$linker" \
  -DCMAKE_SHARED_LINKER_FLAGS="$linker" -DCMAKE_MODULE_LINKER_FLAGS="$linker" > "$bin.configure.log" 2>&1 ||
  { cat "$bin.configure.log"; exit 1; }
# shellcheck disable=SC2086
cmake --build "$bin" -j 2 --target $targets > "$bin.build.log" 2>&1 || { tail -40 "$bin.build.log"; exit 1; }
echo "built with CMAKE_CXX_FLAGS=$flags"
status=0
for t in $targets; do
  "$bin/$tests/$t" --gtest_brief=1 > "$bin/$t.log" 2>&1
  rc=$?
  echo "$t: rc $rc, $(grep -E '^\[  (PASSED|FAILED) ' "$bin/$t.log" | tr '\n' ' ')"
  [ $rc -eq 0 ] || { grep -E -B2 -A12 'Failure|ERROR: |runtime error' "$bin/$t.log" | head -60; status=1; }
done
exit $status
