#!/usr/bin/env bash
# Builds the snapshot reader's fuzzer (CMakeLists.txt here, with clang++ or
# $VFRAY_FUZZ_CXX) in BINARY_DIR and runs it single-process for SECONDS (default 30)
# from a fixed seed, on a copy of the committed corpus and the regression inputs. Exits
# 77 (skipped) where the compiler cannot build a libFuzzer target with ASan, UBSan and
# OpenMP.
#   usage: fuzz_snapshot.sh SOURCE_DIR BINARY_DIR [SECONDS]
#          fuzz_snapshot.sh --remake-corpus SOURCE_DIR BINARY_DIR
# A finding leaves its input in BINARY_DIR/artifacts/ and fails the run (status 1).
set -u
remake=0
if [ "${1:-}" = --remake-corpus ]; then
  remake=1
  shift
fi
src=$1
bin=$2
seconds=${3:-30}
here=$src/Testing/Fuzz
cxx=${VFRAY_FUZZ_CXX:-clang++}
flags="-fsanitize=fuzzer,address,undefined -fopenmp"
probe='#include <omp.h>
extern "C" int LLVMFuzzerTestOneInput(const unsigned char*, unsigned long) { return omp_get_max_threads() - 1; }'
# shellcheck disable=SC2086
if ! command -v "$cxx" > /dev/null || ! echo "$probe" | "$cxx" -x c++ $flags -o /dev/null - 2> /dev/null; then
  echo "$cxx cannot build a libFuzzer target with OpenMP ($flags; Debian: clang, libclang-rt-14-dev, libomp-dev): skipped"
  exit 77
fi
mkdir -p "$bin"
cmake -S "$here" -B "$bin" -G Ninja -DCMAKE_CXX_COMPILER="$cxx" > "$bin/configure.log" 2>&1 ||
  { cat "$bin/configure.log"; exit 1; }
cmake --build "$bin" -j 2 --target fuzz_snapshot make_corpus > "$bin/build.log" 2>&1 ||
  { tail -40 "$bin/build.log"; exit 1; }
# Leaks are findings too; a sanitizer report ends the run.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
if [ $remake = 1 ]; then
  rm -f "$here"/corpus/*.vfs
  "$bin/make_corpus" "$here/corpus" || exit 1
  echo "wrote $(ls "$here"/corpus/*.vfs | wc -l) files to $here/corpus"
  exit 0
fi
# New inputs go to a copy: the committed corpus changes only when remade.
rm -rf "$bin/work" "$bin/artifacts"
mkdir -p "$bin/work" "$bin/artifacts"
seeds=("$here/corpus")
[ -d "$here/regressions" ] && seeds+=("$here/regressions")
# -error_exitcode: libFuzzer's default, 77, is ctest's skip code here. The limits make
# an allocation or a run past what a few KB of input justify a finding.
"$bin/fuzz_snapshot" -seed=1 -max_total_time="$seconds" -max_len=8192 -timeout=10 -rss_limit_mb=1024 \
  -malloc_limit_mb=64 -error_exitcode=1 -timeout_exitcode=1 -print_final_stats=1 \
  -artifact_prefix="$bin/artifacts/" "$bin/work" "${seeds[@]}" > "$bin/fuzz.log" 2>&1
status=$?
grep -E '^#[0-9]+.*(DONE|INITED)|^stat::(number_of_executed_units|peak_rss_mb|new_units_added)' "$bin/fuzz.log"
if [ $status -ne 0 ]; then
  grep -E -A30 'ERROR|runtime error|Assertion|terminate|deadly|out-of-memory|malloc\(' "$bin/fuzz.log" | head -60
  ls "$bin/artifacts"
fi
exit $status
