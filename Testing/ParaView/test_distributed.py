"""Blunt Fin as "VF-Ray Volume" on 1 and on 4 MPI ranks (mpiexec pvbatch --symmetric):
the 4 ranks must hold disjoint pieces that cover the grid, and the composited image
must equal the 1-rank image within RMSE 2e-3 (RGB, 8-bit).

Usage: python3 test_distributed.py OUTDIR BLUNTFIN_DIR [SIZE FRAMES]
Exits 125 (a ctest skip) where Blunt Fin is missing."""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vfray_pv_images  # noqa: E402

MAX_RMSE = 2e-3

out, folder = sys.argv[1], sys.argv[2]
size = int(sys.argv[3]) if len(sys.argv) > 3 else 512
frames = int(sys.argv[4]) if len(sys.argv) > 4 else 5
if not os.path.exists(os.path.join(folder, 'bluntfinxyz.bin')):
    print('Blunt Fin not found in %r: skipped' % folder)
    sys.exit(125)
script = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'render_distributed.py')
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT='1', OMPI_ALLOW_RUN_AS_ROOT_CONFIRM='1')
cores = os.cpu_count() or 1
runs = {}
for ranks in (1, 4):
    image = os.path.join(out, 'distributed%d.png' % ranks)
    # The cores shared out over the ranks (at least one thread each).
    threads = max(1, cores // ranks)
    cmd = ['mpiexec', '--oversubscribe', '-n', str(ranks), 'pvbatch', '--symmetric', script,
           image, folder, str(size), str(frames), str(threads)]
    print(' '.join(cmd), flush=True)
    run = subprocess.run(cmd, env=env, timeout=900, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True)
    print(run.stdout, flush=True)
    if run.returncode != 0:
        sys.exit('%s failed with exit code %d' % (cmd[0], run.returncode))
    with open(os.path.splitext(image)[0] + '.json') as f:
        runs[ranks] = json.load(f)
    runs[ranks]['image'] = image

rmse, dmax = vfray_pv_images.difference(runs[1]['image'], runs[4]['image'])
one, four = runs[1], runs[4]
# Each rank's piece by its volume (its boundary cells are split at its region's planes).
total = one['volume_per_rank'][0]
pieces = four['volume_per_rank']
spread = abs(sum(pieces) - total) <= 1e-6 * total and all(0 < p < total for p in pieces)
for r in (one, four):
    print('%d rank(s) x %d thread(s), %dx%d, backend %s: frame %.0f ms (median of %d), '
          'mapper per rank %s ms, tets per rank %s (and left out: %s)'
          % (r['ranks'], r['threads_per_rank'], size, size, r['backend'], r['frame_ms_median'],
             r['frames'], ', '.join('%.0f' % t for t in r['mapper_ms_per_rank']),
             r['tets_per_rank'], r['collapsed_per_rank']))
print('4 ranks vs 1: RMSE %.3g, max %.3g (limit RMSE %.0e); pieces of volume %s cover the '
      'grid\'s %.6g: %s' % (rmse, dmax, MAX_RMSE, ', '.join('%.6g' % p for p in pieces), total,
                            'yes' if spread else 'NO'))
sys.exit(0 if rmse <= MAX_RMSE and spread else 1)
