"""A scene as "VF-Ray Volume" on 1 MPI rank and on several (mpiexec pvbatch --symmetric,
one frame each, render_distributed.py), each run against the 1-rank one:

- every rank's piece lies inside its region of ordered compositing, and the pieces'
  volumes add up to the grid's (the boundary cells split at the regions' planes);
- the ranks' float images blended in the regions' order equal the 1-rank float image
  (max 5e-4 a channel, an eighth of an 8-bit step);
- ParaView's image equals IceT's 8-bit blend of those images (vfray_pv_images.
  composite_8bit, in IceT's order and grouping, icet_order) within one 8-bit step at
  every pixel: nothing else changes it;
- against the 1-rank image, RMSE(RGB) <= 2e-3, and no channel more than 2/255 off at any
  pixel where at most two ranks' images overlap. Where three or more do, IceT's
  truncating 8-bit blend alone can take a pixel further: such pixels are counted and
  printed, and so is the largest difference of the same 8-bit images blended exactly.

Usage: python3 test_distributed_equal.py OUTDIR SCENE RANKS...
SCENE: the folder of Blunt Fin (512x512), cshell:N (512x512), wavelet (the Wavelet made
piece by piece on the ranks, vfray_pv.wavelet_volume, 200x200), crushed:FOLDER or
crushed.ARRAY:FOLDER (render_distributed.py). Exits 125 (a ctest skip) where Blunt Fin
is missing."""
import json
import os
import subprocess
import sys

import numpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vfray_pv_images as images  # noqa: E402

MAX_FLOAT = 5e-4
MAX_ICET_STEPS = 1
MAX_STEPS_TWO_RANKS = 2
MAX_RMSE = 2e-3
SIZES = {'wavelet': 200}  # the other scenes: 512


def size_of(scene):
    """The image's side for `scene`."""
    return SIZES.get(scene, 512)


def render(out, name, scene, ranks):
    """One run of render_distributed.py on `ranks` ranks: its JSON, PNG and float images."""
    script = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'render_distributed.py')
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT='1', OMPI_ALLOW_RUN_AS_ROOT_CONFIRM='1')
    image = os.path.join(out, '%s%d.png' % (name, ranks))
    threads = max(1, (os.cpu_count() or 1) // ranks)
    cmd = ['mpiexec', '--oversubscribe', '-n', str(ranks), 'pvbatch', '--symmetric', script,
           image, scene, str(size_of(scene)), '0', str(threads)]
    print(' '.join(cmd), flush=True)
    run = subprocess.run(cmd, env=env, timeout=900, stdout=subprocess.PIPE,
                         stderr=subprocess.STDOUT, text=True)
    print(run.stdout, flush=True)
    if run.returncode != 0:
        sys.exit('%s failed with exit code %d' % (cmd[0], run.returncode))
    with open(os.path.splitext(image)[0] + '.json') as f:
        report = json.load(f)
    report['image'] = image
    report['floats'] = [numpy.load('%s.rank%d.npy' % (os.path.splitext(image)[0], r)).astype(
        numpy.float64) for r in range(ranks)]
    return report


def check(one, many):
    """The checks of one run against the 1-rank run; prints them, True where all pass."""
    n = many['ranks']
    whole = one['piece_bounds_per_rank'][0]
    tolerance = 1e-6 * numpy.linalg.norm(numpy.subtract(whole[1::2], whole[0::2]))
    inside = all(
        all(b[2 * a] >= r[2 * a] - tolerance and b[2 * a + 1] <= r[2 * a + 1] + tolerance
            for a in range(3))
        for b, r in zip(many['piece_bounds_per_rank'], many['region_per_rank']))
    volume, volumes = one['volume_per_rank'][0], many['volume_per_rank']
    covered = abs(sum(volumes) - volume) <= 1e-6 * volume and all(v > 0 for v in volumes)

    order = images.region_order(many['region_per_rank'], many['camera_position'])
    float_max = float(abs(images.composite(many['floats'], order) - one['floats'][0]).max())

    png, png_one = images.read_png_bytes(many['image']), images.read_png_bytes(one['image'])
    icet_order = images.icet_order(many['region_per_rank'], many['camera_position'])
    icet = int(abs(images.composite_8bit(many['floats'], icet_order) - png).max())
    exact = int(abs(images.composite_8bit(many['floats'], order, truncate=False) -
                    png_one).max())
    rmse, _ = images.difference(one['image'], many['image'])
    steps = abs(png - png_one).max(axis=2)
    overlap = sum((f[:, :, 3] > 0).astype(int) for f in many['floats'])
    two_max = int(steps[overlap <= 2].max())
    counts = ', '.join('%d: %d' % (k, (steps == k).sum()) for k in range(1, steps.max() + 1))
    beyond = ', '.join('%d px where %d ranks overlap' % (((steps > 2) & (overlap == k)).sum(), k)
                       for k in range(3, n + 1) if ((steps > 2) & (overlap == k)).any())
    ok = (inside and covered and float_max <= MAX_FLOAT and icet <= MAX_ICET_STEPS and
          rmse <= MAX_RMSE and two_max <= MAX_STEPS_TWO_RANKS)

    print('%d ranks vs 1, %s, %dx%d:' % (n, many['scene'], many['size'], many['size']))
    print('  pieces inside their regions: %s; volumes %s add up to %.6g: %s'
          % ('yes' if inside else 'NO', ', '.join('%.6g' % v for v in volumes), volume,
             'yes' if covered else 'NO'))
    print('  float images blended in region order %s vs 1 rank: max %.3g (limit %.0e)'
          % (order, float_max, MAX_FLOAT))
    print('  image vs IceT\'s 8-bit blend of them: max %d steps (limit %d); the same 8-bit '
          'images blended exactly vs 1 rank: max %d steps' % (icet, MAX_ICET_STEPS, exact))
    print('  image vs 1 rank: RMSE %.3g (limit %.0e), max %.4f (%d steps; %d where at most '
          'two ranks overlap, limit %d)' % (rmse, MAX_RMSE, steps.max() / 255.0, steps.max(),
                                            two_max, MAX_STEPS_TWO_RANKS))
    print('  pixels off by k steps (of %d drawn): %s%s'
          % ((overlap > 0).sum(), counts or 'none', '; beyond 2: ' + beyond if beyond else ''))
    print('  tets per rank %s (and left out: %s); folded faces per rank %s'
          % (many['tets_per_rank'], many['collapsed_per_rank'], many['folded_faces_per_rank']))
    print('  %s' % ('ok' if ok else 'FAILED'), flush=True)
    return ok


def main():
    out, scene, counts = sys.argv[1], sys.argv[2], [int(n) for n in sys.argv[3:]]
    kind = 'wavelet' if scene == 'wavelet' else next(
        (k for k in ('cshell', 'crushed') if scene.startswith(k)), 'bluntfin')
    if kind == 'bluntfin' and not os.path.exists(os.path.join(scene, 'bluntfinxyz.bin')):
        print('Blunt Fin not found in %r: skipped' % scene)
        sys.exit(125)
    name = 'equal_%s_' % (scene.partition(':')[0] if kind == 'crushed' else kind)
    one = render(out, name, scene, 1)
    results = [check(one, render(out, name, scene, n)) for n in counts]
    sys.exit(0 if all(results) else 1)


main()
