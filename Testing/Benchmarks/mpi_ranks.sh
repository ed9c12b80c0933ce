#!/usr/bin/env bash
# vfray-mpi on 1 rank, then on each count of RANKS against it: every pixel within the
# compositing's rounding, and the image as a whole within a step of it.
# The bound: each rank's image is 8-bit, and vtkCompositeRGBAPass blends them back to
# front in the 8-bit framebuffer. Along a ray each piece crossed adds its image's rounding,
# its blend's and its alpha's (half a step each, at most; the alpha's scales what lies
# behind), and the reference has its own: at most 1.5 steps a region crossed, and a ray
# may cross every region of the k-d tree, so 1.5 N steps for N ranks. Rounding leaves
# most pixels equal or a step off, so the RMSE is at most a step (1/255); a piece lost or
# blended out of order is off by many steps over whole regions.
# Exit status: vfray-mpi's (77 without the scene's data), 1 when a bound is passed.
#   usage: mpi_ranks.sh VFRAY_MPI MPIEXEC OUT_DIR "RANKS" ARGS...
set -u
prog=$1
mpiexec=$2
out=$3
ranks=$4
shift 4
mkdir -p "$out" || exit 1
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
"$mpiexec" --oversubscribe -n 1 "$prog" "$@" --image "$out/ranks1.png" || exit $?
for n in $ranks; do
  "$mpiexec" --oversubscribe -n "$n" "$prog" "$@" --image "$out/ranks$n.png" --compare "$out/ranks1.png" \
    --max-steps $((3 * n / 2)) --max-rmse 0.0039 || exit 1
done
