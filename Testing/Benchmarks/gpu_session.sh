#!/usr/bin/env bash
# Builds the kernel library on a CUDA machine without VTK (-DVFRAY_CORE_ONLY=ON), then
# runs the GPU tests, compute-sanitizer, the benchmarks of RESULTS.md and a profile, in
# the order given. GLM comes from .glm/ and GoogleTest from .gtest/ where they are not
# installed; the Blunt Fin snapshots (vfray-convert writes them) from .data/; scipy from
# wheels in .whl/ where it is missing. Logs and a summary go to $OUT (at the end, all
# but the summary in $OUT/logs.tgz).
#   usage: Testing/Benchmarks/gpu_session.sh STEP...  (build test gputest faults bench key
#          large sanitize modes transparent cache savings uploads copyback profile ablation billion
#          records threads firstframe sanitizers; with the VTK build: vtktests vtkmpi)
# With the VTK build of gpu_pack.sh (README.md#the-vtk-build-on-the-gpu-machine), in two
# calls on one machine: `gl` (part 1 carried), then `vtk` (part 2 carried; `unpack`
# without its tests) and any of `vtkdemo vtkbench vtkwindow`, which run the programs of
# make demo and make bench and vfray-window from build-gpupack/ under the carried Xvfb.
set -u
OUT=${OUT:-$PWD/gpu-out}
mkdir -p "$OUT"
B=${VFRAY_BUILD:-$PWD/build-gpu} # the VTK build of gpu_pack.sh: VFRAY_BUILD=/work/main/build-gpupack
SRC=$PWD
D=$SRC/.data
BENCH=$B/Testing/Benchmarks/vfray-bench
SUMMARY=$OUT/summary.txt
say() { echo "$*" | tee -a "$SUMMARY"; }
phase() { say "== $1 ($(date +%T))"; }

# The large Delaunay mesh takes Qhull a while: made in the background from the start.
delaunay() {
  if ! python3 -c "import scipy" 2>/dev/null; then
    python3 -m pip install -q --no-index --no-deps --no-compile --no-cache-dir --target /tmp/site .whl/*.whl
    export PYTHONPATH=/tmp/site
  fi
  python3 Testing/Benchmarks/delaunay_points.py /tmp/delaunay6m.vfs --points 920000 > "$OUT/delaunay.log" 2>&1
}

# bench NAME ARGS...: one vfray-bench run, its key lines in the summary.
bench() {
  local name=$1
  shift
  "$BENCH" --backend cuda --frames 60 --warmup 5 "$@" > "$OUT/bench-$name.log" 2>&1
  local rc=$?
  say "-- $name (rc $rc): $*"
  grep -E "^(mesh|layout build|records|image|features|bytes|ms/frame|skip|with/without|rays|tet steps|time to first|difference|error|CUDA not|uploads)" "$OUT/bench-$name.log" | tee -a "$SUMMARY"
}

# The carried VTK build's environment and an X server, once per call (after the step vtk
# of this call or of the one before on the same machine).
vtk_ready() {
  [ -n "${VFRAY_VTK_READY:-}" ] && return 0
  # shellcheck source=Testing/Benchmarks/gpu_env.sh
  . Testing/Benchmarks/gpu_env.sh
  [ -d /opt/vfray/vtk ] && [ -x /opt/vfray/gl/bin/Xvfb ] ||
    { say "the packs are not on this machine: the steps gl, then vtk, first"; exit 1; }
  vfray_env / && vfray_xvfb / || exit 1
  say "Xvfb on $DISPLAY"
  VFRAY_VTK_READY=1
}

# Part 2 of the VTK build, over an earlier one on this machine (part 1 must be there).
unpack_vtk() {
  . Testing/Benchmarks/gpu_env.sh
  [ -x /opt/vfray/gl/bin/Xvfb ] || { say "part 1 is not on this machine: the step gl first, in the call before on the same machine"; exit 1; }
  vfray_unpack 2 / || exit 1
  vtk_ready
}

# vtk_ctest LOG PATTERN: the VTK build's tests that PATTERN matches (ctest -R) under the
# carried Xvfb, into $OUT/LOG.log, their outcome in the summary.
vtk_ctest() {
  vtk_ready
  (cd /work/main/build-gpupack && ctest -R "$2" --output-on-failure --timeout 300 > "$OUT/$1.log" 2>&1)
  grep -E "tests passed|\(Failed\)|Not Run|Timeout|\(Skipped\)" "$OUT/$1.log" | tee -a "$SUMMARY"
}

for step in "$@"; do
  case $step in
    build)
      phase build
      delaunay &
      nvidia-smi --query-gpu=name,driver_version,memory.total,clocks.sm,clocks.max.sm --format=csv | tee -a "$SUMMARY"
      nvcc --version | tail -1 | tee -a "$SUMMARY"
      cmake -S . -B "$B" -G Ninja -DVFRAY_CORE_ONLY=ON -DCMAKE_CUDA_ARCHITECTURES=90 > "$OUT/configure.log" 2>&1 ||
        { tail -30 "$OUT/configure.log"; exit 1; }
      ninja -C "$B" > "$OUT/build.log" 2>&1 || { grep -E "error|FAILED" -A5 "$OUT/build.log" | head -60; exit 1; }
      grep -c warning "$OUT/build.log" | sed 's/^/build warnings: /' | tee -a "$SUMMARY"
      ;;
    test)
      phase test
      (cd "$B" && VFRAY_BLUNTFIN_SNAPSHOT=$D/bf256.vfs VFRAY_DELAUNAY_SNAPSHOT=$D/delaunay_cube.vfs \
        ctest -j8 --output-on-failure > "$OUT/ctest.log" 2>&1)
      grep -E "tests passed|\(Failed\)|Not Run|Timeout" "$OUT/ctest.log" | tee -a "$SUMMARY"
      say "skipped: $(grep -c '(Skipped)' "$OUT/ctest.log")"
      ;;
    sanitize)
      phase sanitize
      for tool in memcheck racecheck; do
        for sched in pixel face; do
          for scene in "--snapshot $D/bf512.vfs" "--scene default --size 256x256"; do
            # shellcheck disable=SC2086
            compute-sanitizer --tool $tool --error-exitcode 9 "$BENCH" --backend cuda --schedule $sched $scene \
              --frames 2 --warmup 0 > "$OUT/san.log" 2>&1
            say "$tool $sched [$scene]: rc $? $(grep -E 'ERROR SUMMARY|RACECHECK SUMMARY' "$OUT/san.log" | tail -1)"
          done
        done
      done
      ;;
    sanitizers)
      # Every test of the gpu label under each of compute-sanitizer's tools (memcheck,
      # racecheck, synccheck, initcheck; TOOLS overrides the list), several at a time;
      # SANITIZE_REGEX picks tests, SANITIZE_BUDGET (s) starts no run after that long.
      phase sanitizers
      (cd "$B" && VFRAY_BLUNTFIN_SNAPSHOT=$D/bf256.vfs VFRAY_DELAUNAY_SNAPSHOT=$D/delaunay_cube.vfs \
        python3 "$SRC/Testing/Benchmarks/sanitize_tests.py" . "$OUT/sanitizers" --jobs "${SANITIZE_JOBS:-12}" \
        --tools "${TOOLS:-memcheck,racecheck,synccheck,initcheck}" ${SANITIZE_BUDGET:+--budget "$SANITIZE_BUDGET"} \
        ${SANITIZE_REGEX:+--regex "$SANITIZE_REGEX"}) > "$OUT/sanitizers.log" 2>&1 < /dev/null
      say "sanitizers: rc $?"
      tee -a "$SUMMARY" < "$OUT/sanitizers.log"
      ;;
    faults)
      # Device faults (test_device_faults, which runs alone), and the fuzz cases under
      # compute-sanitizer on each schedule.
      phase faults
      # With the VTK build, the mapper's device-fault test too (under the carried Xvfb).
      faults="^DeviceFaults"
      if [ -x "$B/Testing/Mapper/test_mapper_device_faults" ]; then
        vtk_ready
        faults="$faults|test_mapper_device_faults"
      fi
      (cd "$B" && ctest -R "$faults" --output-on-failure > "$OUT/ctest-faults.log" 2>&1)
      grep -E "tests passed|\(Failed\)|Not Run|Timeout" "$OUT/ctest-faults.log" | tee -a "$SUMMARY"
      for sched in pixel face; do
        VFRAY_TEST_BACKEND=cuda VFRAY_TEST_SCHEDULE=$sched VFRAY_FUZZ_CASES=${FUZZ_CASES:-300} compute-sanitizer \
          --tool memcheck --error-exitcode 9 "$B/Testing/Core/test_fuzz" > "$OUT/san-fuzz-$sched.log" 2>&1
        say "memcheck fuzz $sched: rc $? $(grep -E 'cases from seed|ERROR SUMMARY' "$OUT/san-fuzz-$sched.log" | cut -c1-90 | tr '\n' ' ')"
      done
      ;;
    bench)
      phase bench
      for s in pixel face; do
        bench bf512-$s --snapshot "$D/bf512.vfs" --schedule $s --compare-openmp
        bench bf1024-$s --snapshot "$D/bf512.vfs" --size 1024x1024 --schedule $s --compare-openmp
        bench default1024-$s --scene default --size 1024x1024 --schedule $s --compare-openmp
      done
      bench bf512-pixel-reference --snapshot "$D/bf512.vfs" --frames 5 --reference
      ;;
    ablation)
      # The layout against another build's (VFRAY_OLD_BENCH: its vfray-bench, e.g. the
      # commit before the compact topology, built with VFRAY_CORE_ONLY), in turns,
      # ROUNDS rounds each (3): ms/frame and what each holds on the device.
      phase ablation
      OLD=${VFRAY_OLD_BENCH:?"VFRAY_OLD_BENCH: the vfray-bench of the other build"}
      for round in $(seq "${ROUNDS:-3}"); do
        for scene in "bf512 --snapshot $D/bf512.vfs" "bf1024 --snapshot $D/bf512.vfs --size 1024x1024" \
          "bfx64 --snapshot $D/bf512.vfs --refine 2 --size 1024x1024"; do
          name=${scene%% *}
          # shellcheck disable=SC2086
          BENCH=$OLD bench $name-old-$round ${scene#* }
          # shellcheck disable=SC2086
          bench $name-new-$round ${scene#* }
        done
      done
      ;;
    firstframe)
      # Time to first frame of about 1e8 tets through buildLayout (Blunt Fin x512), this
      # build against another's (VFRAY_OLD_BENCH), in turns, ROUNDS rounds (2).
      phase firstframe
      OLD=${VFRAY_OLD_BENCH:?"VFRAY_OLD_BENCH: the vfray-bench of the other build"}
      for round in $(seq "${ROUNDS:-2}"); do
        BENCH=$OLD bench bfx512-old-$round --snapshot "$D/bf512.vfs" --refine 3 --size 1024x1024 --frames 3 --warmup 1
        bench bfx512-new-$round --snapshot "$D/bf512.vfs" --refine 3 --size 1024x1024 --frames 3 --warmup 1
      done
      ;;
    vtktests)
      # The VTK build's tests that VTK_TESTS matches (a ctest -R), under the carried Xvfb.
      phase vtktests
      vtk_ctest ctest-vtktests "${VTK_TESTS:?VTK_TESTS: a ctest -R pattern}"
      ;;
    billion)
      # Time to first frame for about 1e8 tets, built from a mesh (Blunt Fin x512, 96M)
      # and as a grid layout (n 161: 1.0e8); then billions of tets: the default scene's
      # grid made by gridLayout (--direct: what the device holds is all the host holds),
      # 1.0e9 tets (n 347: 24 n^3) and the largest the card holds (n from its free memory
      # at about 448 B per n^3, at most 562: 2^32 - 1 tets), at 1024^2 with Exact
      # integration. The host needs about as much memory as the card.
      phase billion
      bench bfx512-first --snapshot "$D/bf512.vfs" --refine 3 --size 1024x1024 --frames 5 --warmup 1
      bench grid100m-first --scene default --direct --n 161 --size 1024x1024 --frames 5 --warmup 1
      free=$(nvidia-smi --query-gpu=memory.free --format=csv,noheader,nounits | head -1) # MiB
      big=$(python3 -c "print(min(562, int(($free * 1048576 * 0.93 / 448) ** (1 / 3))))")
      for n in ${BILLION_N:-347 $big}; do
        bench billion-n$n --scene default --direct --n "$n" --size 1024x1024 --frames 20 --warmup 3
      done
      ;;
    threads)
      # The OpenMP backend on 1 to 16 host threads, rays in packets against one at a time
      # in turns (--interleave packets), Blunt Fin and the default scene at 512^2, from a
      # build without CUDA (build-cpu/, made here when missing).
      phase threads
      grep -m1 "model name" /proc/cpuinfo | tee -a "$SUMMARY"
      say "cores: $(nproc); packets: $(grep -qw avx2 /proc/cpuinfo && echo 'AVX2, 8 lanes' || echo '4 lanes')"
      CPU_BENCH=$PWD/build-cpu/Testing/Benchmarks/vfray-bench
      if [ ! -x "$CPU_BENCH" ]; then
        cmake -S . -B build-cpu -G Ninja -DVFRAY_CORE_ONLY=ON -DVFRAY_ENABLE_CUDA=OFF > "$OUT/configure-cpu.log" 2>&1 &&
          ninja -C build-cpu vfray-bench > "$OUT/build-cpu.log" 2>&1 || { tail -30 "$OUT/build-cpu.log"; exit 1; }
      fi
      for scene in "bf512 --snapshot $D/bf512.vfs" "default --scene default"; do
        for t in ${THREADS:-1 2 4 8 16}; do
          # shellcheck disable=SC2086
          "$CPU_BENCH" ${scene#* } --backend openmp --threads "$t" --frames 9 --warmup 1 --interleave packets \
            > "$OUT/threads-${scene%% *}-$t.log" 2>&1
          say "-- ${scene%% *}, $t threads (rc $?)"
          grep -E "^(ms/frame|with/without|rays)" "$OUT/threads-${scene%% *}-$t.log" | tee -a "$SUMMARY"
        done
      done
      ;;
    records)
      # Narrow (12 B) against wide (16 B) records in one build, in turns, ROUNDS rounds
      # (3): Blunt Fin at 512^2 and 1024^2 (narrow, no escapes, as the layout chooses) and
      # Blunt Fin x64 at 1024^2 (wide as chosen; narrow escapes 4.8% of its references).
      phase records
      for round in $(seq "${ROUNDS:-3}"); do
        for scene in "bf512 --snapshot $D/bf512.vfs" "bf1024 --snapshot $D/bf512.vfs --size 1024x1024" \
          "bfx64 --snapshot $D/bf512.vfs --refine 2 --size 1024x1024"; do
          for width in narrow wide; do
            # shellcheck disable=SC2086
            bench ${scene%% *}-$width-$round ${scene#* } --records $width
          done
        done
      done
      ;;
    gputest)
      phase gputest
      (cd "$B" && VFRAY_BLUNTFIN_SNAPSHOT=$D/bf256.vfs VFRAY_DELAUNAY_SNAPSHOT=$D/delaunay_cube.vfs \
        ctest -j8 -L gpu --output-on-failure > "$OUT/ctest-gpu.log" 2>&1)
      grep -E "tests passed|\(Failed\)|Not Run|Timeout" "$OUT/ctest-gpu.log" | tee -a "$SUMMARY"
      ;;
    key)
      phase key
      bench bf512-pixel --snapshot "$D/bf512.vfs" --compare-openmp
      bench bf1024-pixel --snapshot "$D/bf512.vfs" --size 1024x1024 --compare-openmp
      bench bfx64-pixel --snapshot "$D/bf512.vfs" --refine 2 --size 1024x1024
      wait
      [ -f /tmp/delaunay6m.vfs ] && bench delaunay6m-pixel --mesh /tmp/delaunay6m.vfs --size 1024x1024
      ;;
    modes)
      # Each integration mode, early termination on (the default 0.999) and off, side by side.
      phase modes
      for m in $("$BENCH" --list integration); do
        bench bf512-$m --snapshot "$D/bf512.vfs" --integration $m --compare-openmp
        bench bf1024-$m --snapshot "$D/bf512.vfs" --size 1024x1024 --integration $m
        bench bf1024-$m-noet --snapshot "$D/bf512.vfs" --size 1024x1024 --integration $m --early 1
        bench default1024-$m --scene default --size 1024x1024 --integration $m --compare-openmp
        bench bfx64-$m --snapshot "$D/bf512.vfs" --refine 2 --size 1024x1024 --integration $m
      done
      ;;
    transparent)
      # Transparent ranges: the 5% band and the rainbow, each frame with and without the
      # skip (--interleave-skip).
      phase transparent
      for tf in band rainbow; do
        bench bf1024-$tf-skip --snapshot "$D/bf512.vfs" --size 1024x1024 --tf $tf --interleave-skip
        bench default1024-$tf-skip --scene default --size 1024x1024 --tf $tf --interleave-skip
      done
      ;;
    cache)
      phase cache
      for size in 512x512 1024x1024; do
        bench bf$size-face-cache --snapshot "$D/bf512.vfs" --size $size --schedule face
        VFRAY_CUDA_FACE_CACHE=0 bench bf$size-face-nocache --snapshot "$D/bf512.vfs" --size $size --schedule face
        bench bf$size-pixel --snapshot "$D/bf512.vfs" --size $size
      done
      ;;
    large)
      phase large
      for s in pixel face; do
        bench bfx8-$s --snapshot "$D/bf512.vfs" --refine 1 --size 1024x1024 --schedule $s
        bench bfx64-$s --snapshot "$D/bf512.vfs" --refine 2 --size 1024x1024 --schedule $s
      done
      wait
      cat "$OUT/delaunay.log" | tee -a "$SUMMARY"
      if [ -f /tmp/delaunay6m.vfs ]; then
        for s in pixel face; do
          bench delaunay6m-$s --mesh /tmp/delaunay6m.vfs --size 1024x1024 --schedule $s
        done
      fi
      ;;
    savings)
      # Each saving of issue 7 with and without it, side by side (savings.sh), and the table.
      phase savings
      BENCH=$BENCH SNAP=$D/bf512.vfs SIZE=1024x1024 Testing/Benchmarks/savings.sh cuda "$OUT/savings" | tee -a "$SUMMARY"
      python3 Testing/Benchmarks/savings_report.py "$OUT/savings" > "$OUT/savings.md" 2>&1
      cat "$OUT/savings.md" >> "$SUMMARY"
      ;;
    uploads)
      # What moves to the device per frame, reused against the naive way (reuseDeviceData
      # off), for camera, transfer-function, scalar and whole-mesh changes.
      phase uploads
      bench bf512-uploads --snapshot "$D/bf512.vfs" --uploads --frames 20 --warmup 3
      bench bf1024-uploads --snapshot "$D/bf512.vfs" --size 1024x1024 --uploads --frames 20 --warmup 3
      wait
      [ -f /tmp/delaunay6m.vfs ] &&
        bench delaunay6m-uploads --mesh /tmp/delaunay6m.vfs --size 1024x1024 --uploads --frames 20 --warmup 3
      ;;
    profile)
      phase profile
      ncu --kernel-name regex:tracePixelsKernel --launch-skip 3 --launch-count 1 \
        --section SpeedOfLight --section Occupancy --section LaunchStats --section MemoryWorkloadAnalysis \
        --section WarpStateStats --section SchedulerStats \
        "$BENCH" --backend cuda --snapshot "$D/bf512.vfs" --size 1024x1024 --frames 2 --warmup 2 > "$OUT/ncu-bf1024.txt" 2>&1
      say "ncu bf1024: rc $?"
      ncu --kernel-name regex:tracePixelsKernel --launch-skip 1 --launch-count 1 \
        --section SpeedOfLight --section Occupancy --section MemoryWorkloadAnalysis --section WarpStateStats \
        "$BENCH" --backend cuda --snapshot "$D/bf512.vfs" --refine 2 --size 1024x1024 --frames 1 --warmup 1 \
        > "$OUT/ncu-bfx64.txt" 2>&1
      say "ncu bfx64: rc $?"
      ;;
    copyback)
      # The frame with its image brought to the host, float against 8-bit, in turns.
      phase copyback
      for size in 512x512 1024x1024; do
        for round in 1 2; do
          for fmt in float rgba8; do
            bench bf$size-$fmt-$round --snapshot "$D/bf512.vfs" --size $size --format $fmt
          done
        done
      done
      ;;
    gl)
      phase gl
      nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv | tee -a "$SUMMARY"
      # shellcheck source=Testing/Benchmarks/gpu_env.sh
      . Testing/Benchmarks/gpu_env.sh
      vfray_unpack 1 / || exit 1
      say "part 1 unpacked: $(du -sh /opt/vfray/gl | cut -f1) in /opt/vfray/gl"
      ;;
    vtk)
      phase vtk
      unpack_vtk
      VB=/work/main/build-gpupack
      # The VTK-labelled tests (Auto now resolves to CUDA; the cuda.* variants ask for it)
      # and the kernel library's, not the Python ones: Debian's Python and VTK's Python
      # modules do not travel; the Delaunay cube's mesh, which they make, is in part 2.
      # The fuzz tests take over 200 s each at -j8 (three ran into a 200 s limit on an H200).
      (cd $VB && timeout "${VTK_CTEST_LIMIT:-540}" ctest -j8 -L "vtk|gpu|core" -LE python -FS delaunay_vtu -E "HostBuild|MapperBuild|FormatCheck" \
        --output-on-failure --timeout 480 \
        > "$OUT/ctest-vtk.log" 2>&1)
      grep -E "tests passed|\(Failed\)|Not Run|Timeout|\*\*\*" "$OUT/ctest-vtk.log" | tee -a "$SUMMARY"
      say "skipped: $(grep -c '(Skipped)' "$OUT/ctest-vtk.log")"
      grep -hE "^drawn by:" -r $VB/Testing/Temporary/LastTest.log 2>/dev/null | sort | uniq -c | tee -a "$SUMMARY"
      # The whole log (each test's output, passed or not) and the CUDA-against-OpenMP
      # differences that test_mapper_backends prints.
      cp $VB/Testing/Temporary/LastTest.log "$OUT/ctest-vtk-all.log" 2>/dev/null
      grep -hE "CUDA vs OpenMP RMSE" $VB/Testing/Temporary/LastTest.log 2>/dev/null | tee -a "$SUMMARY"
      ;;
    unpack)
      # Part 2 alone, over an earlier one on this machine, without the tests (a rebuilt
      # pack for vtkdemo, vtkbench or vtkwindow).
      phase unpack
      unpack_vtk
      ;;
    vtkdemo)
      phase vtkdemo
      vtk_ready
      # VTK's mappers on the card's OpenGL (NVIDIA's GLX); VTK_GLX=mesa for llvmpipe.
      __GLX_VENDOR_LIBRARY_NAME=${VTK_GLX:-nvidia} /work/main/build-gpupack/Testing/Benchmarks/vfray-demo --size 512 --out "$OUT/vfray-demo" > "$OUT/demo.log" 2>&1
      say "vfray-demo rc $?"
      tee -a "$SUMMARY" < "$OUT/demo.log"
      ;;
    vtkbench)
      phase vtkbench
      vtk_ready
      mkdir -p "$OUT/report"
      __GLX_VENDOR_LIBRARY_NAME=${VTK_GLX:-nvidia} /work/main/build-gpupack/Testing/Benchmarks/vfray-mappers --size 256 --bluntfin /work/shared/data/bluntfin \
        --out "$OUT/report" > "$OUT/mappers.log" 2>&1
      say "vfray-mappers rc $?"
      env -u LD_LIBRARY_PATH python3 Testing/Benchmarks/bench_report.py "$OUT/report" > "$OUT/report.log" 2>&1
      say "bench_report rc $?"
      ;;
    vtkwindow)
      phase vtkwindow
      vtk_ready
      # The 8-bit image kept on the GPU (CudaOpenGLInterop) needs OpenGL on the card:
      # its tests under NVIDIA's GLX (under Mesa's, in the step vtk, they skip).
      __GLX_VENDOR_LIBRARY_NAME=nvidia vtk_ctest ctest-interop "eight_bit|CudaBackend[.]"
      grep -hE "shared with OpenGL|not shared with OpenGL|drawn by:" /work/main/build-gpupack/Testing/Temporary/LastTest.log |
        sort | uniq -c | tee -a "$SUMMARY"
      cp /work/main/build-gpupack/Testing/Temporary/LastTest.log "$OUT/ctest-interop-all.log" 2>/dev/null
      for vendor in mesa nvidia; do
        __GLX_VENDOR_LIBRARY_NAME=$vendor /work/main/build-gpupack/Testing/Benchmarks/vfray-window \
          --bluntfin /work/shared/data/bluntfin --frames 50 --warmup 5 > "$OUT/window-$vendor.log" 2>&1
        say "vfray-window ($vendor GLX) rc $?"
        tee -a "$SUMMARY" < "$OUT/window-$vendor.log"
      done
      ;;
    vtkmpi)
      # vfray-mpi on 1 rank and on 2 and 4 (as many as the devices allow), each rank on
      # its own device (DeviceIndex Auto: the local rank), Blunt Fin refined x64 and x512
      # (MPI_REFINE "2 3"), at 2048x2048 (MPI_SIZE), each image against 1 rank's.
      # MPI_SHARE=1 lets ranks share the devices (a check of the step on one GPU).
      phase vtkmpi
      vtk_ready
      gpus=$(nvidia-smi -L)
      say "$gpus"
      devices=$(grep -c "^GPU" <<< "$gpus")
      export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 HWLOC_COMPONENTS=-gl
      for refine in ${MPI_REFINE:-2 3}; do
        for n in ${MPI_RANKS:-1 2 4}; do
          [ "$n" -le "$devices" ] || [ -n "${MPI_SHARE:-}" ] || { say "-- $n ranks: $devices device(s), skipped"; continue; }
          log=$OUT/mpi-refine$refine-ranks$n
          against=()
          [ "$n" -gt 1 ] && against=(--compare "$OUT/mpi-refine$refine-ranks1.png")
          mpiexec --oversubscribe -n "$n" /work/main/build-gpupack/Testing/Benchmarks/vfray-mpi \
            --bluntfin /work/shared/data/bluntfin --refine "$refine" --size "${MPI_SIZE:-2048}" --frames 20 --warmup 3 \
            --backend cuda --threads $(($(nproc) / n)) --image "$log.png" "${against[@]}" > "$log.log" 2>&1
          say "-- $n rank(s), refine $refine: rc $?"
          grep -E "^(vfray-mpi|rank|tets in all|against)" "$log.log" | tee -a "$SUMMARY"
        done
      done
      ;;
    *)
      echo "unknown step $step"
      exit 2
      ;;
  esac
done
# The X server runs until stopped; then the background work (the Delaunay mesh) is
# waited for.
[ -n "${VFRAY_XVFB_PID:-}" ] && kill "$VFRAY_XVFB_PID" 2>/dev/null
wait
phase done
# The device tool brings back only a few files a call: all but the summary in one archive.
(cd "$OUT" && find . -mindepth 1 -maxdepth 1 ! -name summary.txt ! -name logs.tgz -print0 |
  tar --null -czf logs.tgz --remove-files -T -)
