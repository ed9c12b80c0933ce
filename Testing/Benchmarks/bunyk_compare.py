#!/usr/bin/env python3
"""Side-by-side CPU benchmark: VTK's Bunyk ray caster against VF-Ray's OpenMP backend.

Blunt Fin (PLOT3D density, tetrahedralized: 40,960 points, 187,395 tets), rainbow
transfer function, camera ResetCamera + Azimuth(30) + Elevation(20), view angle 30,
a W x W image at full resolution (image sample distance 1).

    xvfb-run -a /usr/bin/python3 Testing/Benchmarks/bunyk_compare.py \\
        --bench BUILD/Testing/Benchmarks/vfray-bench \\
        --convert BUILD/Testing/Tools/vfray-convert \\
        --size 512 --threads 2 --frames 5 [--out DIR]

VTK side: vtkMultiBlockPLOT3DReader -> vtkDataSetTriangleFilter ->
vtkUnstructuredGridVolumeRayCastMapper (Bunyk et al.'s ray caster), offscreen window.
One warm-up render, then --frames renders, each after rotating the camera by a small
azimuth step (alternately +step and -step), so that every timed frame is a new view
and does the full work of a frame while the user rotates. The median is reported.

VF-Ray side: vfray-convert writes the same scene as a snapshot; vfray-bench renders it
with --backend openmp and prints 'ms/frame: <float>'.

With --out DIR: bunyk.png, bunyk.pfm (float RGB over black, rows bottom to top),
bunyk.npy (same, H x W x 3, row 0 at the bottom), vfray.pfm (what vfray-bench wrote),
bluntfin.vfs and results.json.

Exit status: 0 on success, 1 on any failure (with a message saying what failed).
"""

import argparse
import json
import math
import os
import platform
import re
import shutil
import statistics
import struct
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
DEFAULT_DATA = os.path.normpath(os.path.join(REPO, "..", "shared", "data", "bluntfin"))

AZIMUTH = 30.0
ELEVATION = 20.0
VIEW_ANGLE = 30.0
MAX_OPACITY = 0.6
UNIT_DISTANCE = 0.5


class Failure(Exception):
    pass


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--bench", help="path to vfray-bench")
    p.add_argument("--convert", help="path to vfray-convert")
    p.add_argument("--size", type=int, default=512, help="image is SIZE x SIZE (default 512)")
    p.add_argument("--threads", type=int, default=2, help="CPU threads for both (default 2)")
    p.add_argument("--frames", type=int, default=5, help="timed frames (default 5)")
    p.add_argument("--out", help="folder for images, the snapshot and results.json")
    p.add_argument("--xyz", default=os.path.join(DEFAULT_DATA, "bluntfinxyz.bin"),
                   help="PLOT3D grid file (default: shared/data/bluntfin/bluntfinxyz.bin)")
    p.add_argument("--q", default=os.path.join(DEFAULT_DATA, "bluntfinq.bin"),
                   help="PLOT3D solution file (default: shared/data/bluntfin/bluntfinq.bin)")
    p.add_argument("--step", type=float, default=0.5,
                   help="azimuth step in degrees between timed frames (default 0.5)")
    p.add_argument("--integrator", default="default",
                   choices=["default", "preintegration", "partial", "linear", "homogeneous"],
                   help="Bunyk ray integrator (default: VTK's choice, "
                        "vtkUnstructuredGridPreIntegration for point scalars; 'partial' "
                        "crashes inside VTK 9.2 on Blunt Fin at 256^2 and more)")
    p.add_argument("--no-vfray", action="store_true",
                   help="time Bunyk only (skip vfray-bench; vfray-convert still runs if given)")
    a = p.parse_args()
    if a.size <= 0 or a.threads <= 0 or a.frames <= 0:
        p.error("--size, --threads and --frames must be positive")
    if not a.no_vfray and (not a.bench or not a.convert):
        p.error("--bench and --convert are required (or pass --no-vfray)")
    return a


def require_file(path, what):
    if not path or not os.path.isfile(path):
        raise Failure(f"{what} not found: {path}")


def require_executable(path, what):
    require_file(path, what)
    if not os.access(path, os.X_OK):
        raise Failure(f"{what} is not executable: {path}")


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def write_pfm(path, width, height, rgb_rows_bottom_up):
    """rgb_rows_bottom_up: flat list/array of float R, G, B, row 0 at the bottom."""
    with open(path, "wb") as f:
        f.write(f"PF\n{width} {height}\n-1.0\n".encode("ascii"))
        f.write(struct.pack(f"<{3 * width * height}f", *rgb_rows_bottom_up))


def read_pfm(path):
    """Returns (width, height, channels, floats) with rows bottom to top."""
    with open(path, "rb") as f:
        data = f.read()
    parts = []
    pos = 0
    while len(parts) < 4:  # magic, width, height, scale, each ended by whitespace
        while data[pos:pos + 1].isspace():
            pos += 1
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        parts.append(data[pos:end].decode("ascii"))
        pos = end
    pos += 1  # the single whitespace after the scale
    magic, w, h, scale = parts[0], int(parts[1]), int(parts[2]), float(parts[3])
    channels = {"PF": 3, "Pf": 1}.get(magic)
    if channels is None:
        raise Failure(f"{path}: not a PFM file (magic {magic!r})")
    n = w * h * channels
    endian = "<" if scale < 0 else ">"
    if len(data) - pos < 4 * n:
        raise Failure(f"{path}: truncated PFM")
    return w, h, channels, struct.unpack_from(f"{endian}{n}f", data, pos)


def read_snapshot_camera(path):
    """The camera block at the end of a VF-Ray snapshot (format in vfray/scene.h)."""
    with open(path, "rb") as f:
        f.seek(-(11 * 8 + 3 * 4), os.SEEK_END)
        tail = f.read()
    d = struct.unpack("<11d3I", tail)
    return {"position": d[0:3], "focal_point": d[3:6], "view_up": d[6:9],
            "view_angle": d[9], "parallel_scale": d[10], "parallel": d[11],
            "width": d[12], "height": d[13]}


# ---------------------------------------------------------------------------------------
# VTK side


def limit_vtk_threads(threads):
    """Limits VTK's thread pools; returns a description of what was set."""
    from vtkmodules.vtkCommonCore import vtkMultiThreader, vtkSMPTools

    vtkMultiThreader.SetGlobalMaximumNumberOfThreads(threads)
    vtkMultiThreader.SetGlobalDefaultNumberOfThreads(threads)
    vtkSMPTools.Initialize(threads)
    return {
        "vtkMultiThreader global maximum": vtkMultiThreader.GetGlobalMaximumNumberOfThreads(),
        "vtkSMPTools backend": vtkSMPTools.GetBackend(),
        "vtkSMPTools threads": vtkSMPTools.GetEstimatedNumberOfThreads(),
    }


def build_bunyk_scene(args):
    from vtkmodules.vtkIOParallel import vtkMultiBlockPLOT3DReader
    from vtkmodules.vtkFiltersGeneral import vtkDataSetTriangleFilter
    from vtkmodules.vtkCommonCore import vtkCommand
    from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer,
                                             vtkRenderWindow, vtkVolume, vtkVolumeProperty)
    from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
    from vtkmodules.vtkRenderingVolume import (
        vtkUnstructuredGridVolumeRayCastMapper, vtkUnstructuredGridPreIntegration,
        vtkUnstructuredGridPartialPreIntegration, vtkUnstructuredGridLinearRayIntegrator,
        vtkUnstructuredGridHomogeneousRayIntegrator)
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (the render window, renderer)
    import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: F401  (the ray cast image display)

    errors = []

    def on_error(obj, event):
        errors.append(f"{obj.GetClassName()} reported an error")

    reader = vtkMultiBlockPLOT3DReader()
    reader.AddObserver(vtkCommand.ErrorEvent, on_error)
    reader.SetXYZFileName(args.xyz)
    reader.SetQFileName(args.q)
    reader.AutoDetectFormatOn()
    reader.SetScalarFunctionNumber(100)  # density
    reader.Update()
    block = reader.GetOutput().GetBlock(0) if reader.GetOutput().GetNumberOfBlocks() else None
    if errors or block is None:
        raise Failure(f"reading PLOT3D {args.xyz}, {args.q} failed")

    tetra = vtkDataSetTriangleFilter()
    tetra.SetInputData(block)
    tetra.TetrahedraOnlyOn()
    tetra.Update()
    grid = tetra.GetOutput()
    scalars = grid.GetPointData().GetScalars()
    if scalars is None or grid.GetNumberOfCells() == 0:
        raise Failure("the tetrahedralized Blunt Fin has no cells or no point scalars")
    smin, smax = scalars.GetRange()

    color = vtkColorTransferFunction()
    color.AddRGBPoint(smin, 0.2, 0.2, 1.0)
    color.AddRGBPoint(0.5 * (smin + smax), 0.2, 1.0, 0.2)
    color.AddRGBPoint(smax, 1.0, 0.2, 0.2)
    opacity = vtkPiecewiseFunction()
    opacity.AddPoint(smin, 0.0)
    opacity.AddPoint(smax, MAX_OPACITY)
    prop = vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetScalarOpacityUnitDistance(UNIT_DISTANCE)
    prop.SetInterpolationTypeToLinear()
    prop.ShadeOff()

    mapper = vtkUnstructuredGridVolumeRayCastMapper()  # after the thread limit is set
    mapper.SetInputData(grid)
    mapper.SetNumberOfThreads(args.threads)
    mapper.AutoAdjustSampleDistancesOff()
    mapper.SetImageSampleDistance(1.0)
    integrators = {
        "preintegration": vtkUnstructuredGridPreIntegration,
        "partial": vtkUnstructuredGridPartialPreIntegration,
        "linear": vtkUnstructuredGridLinearRayIntegrator,
        "homogeneous": vtkUnstructuredGridHomogeneousRayIntegrator,
    }
    if args.integrator != "default":
        mapper.SetRayIntegrator(integrators[args.integrator]())
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)

    renderer = vtkRenderer()
    renderer.SetBackground(0.0, 0.0, 0.0)
    renderer.AddVolume(volume)
    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(args.size, args.size)
    window.AddRenderer(renderer)

    camera = renderer.GetActiveCamera()
    camera.SetViewAngle(VIEW_ANGLE)
    renderer.ResetCamera()
    camera.SetViewAngle(VIEW_ANGLE)  # ResetCamera forces 30; set it again (same here)
    camera.Azimuth(AZIMUTH)
    camera.Elevation(ELEVATION)
    renderer.ResetCameraClippingRange()

    return {
        "reader": reader, "tetra": tetra, "grid": grid, "mapper": mapper, "volume": volume,
        "renderer": renderer, "window": window, "camera": camera,
        "range": (smin, smax), "scalar_name": scalars.GetName(),
        "points": grid.GetNumberOfPoints(), "tets": grid.GetNumberOfCells(),
        "keep": (color, opacity, prop),
    }


def camera_dict(camera, size):
    return {"position": camera.GetPosition(), "focal_point": camera.GetFocalPoint(),
            "view_up": camera.GetViewUp(), "view_angle": camera.GetViewAngle(),
            "parallel_scale": camera.GetParallelScale(), "width": size, "height": size}


def system_cpu_seconds():
    """(busy seconds of all CPUs, steal seconds) from /proc/stat, or None."""
    try:
        with open("/proc/stat") as f:
            fields = f.readline().split()
        ticks = [int(x) for x in fields[1:9]]
    except (OSError, ValueError, IndexError):
        return None
    hz = os.sysconf("SC_CLK_TCK")
    user, nice, system, idle, iowait, irq, softirq, steal = ticks
    return ((user + nice + system + irq + softirq) / hz, steal / hz)


def time_bunyk(scene, frames, step):
    window, renderer, camera, mapper = (scene["window"], scene["renderer"], scene["camera"],
                                        scene["mapper"])
    saved = (camera.GetPosition(), camera.GetFocalPoint(), camera.GetViewUp())

    t0 = time.perf_counter()
    window.Render()  # warm-up: builds the Bunyk face structures and the integrator table
    warmup_ms = 1e3 * (time.perf_counter() - t0)
    if tuple(window.GetSize()) != (scene["size"], scene["size"]):
        raise Failure(f"render window is {window.GetSize()}, asked for {scene['size']}^2")

    wall, cpu, mapper_ms = [], [], []
    stat0, proc0, wall0 = system_cpu_seconds(), time.process_time(), time.perf_counter()
    for i in range(frames):
        # A new view each frame: +step, -step, +step, ... about the focal point.
        camera.Azimuth(step if i % 2 == 0 else -step)
        renderer.ResetCameraClippingRange()
        c0 = time.process_time()
        t0 = time.perf_counter()
        window.Render()
        wall.append(1e3 * (time.perf_counter() - t0))
        cpu.append(1e3 * (time.process_time() - c0))
        mapper_ms.append(1e3 * mapper.GetTimeToDraw())

    stat1, proc1, wall1 = system_cpu_seconds(), time.process_time(), time.perf_counter()
    others = steal = None
    if stat0 and stat1:
        # CPUs busy on other processes: all busy time less our own, over the wall time.
        others = max(0.0, (stat1[0] - stat0[0]) - (proc1 - proc0)) / (wall1 - wall0)
        steal = (stat1[1] - stat0[1]) / (wall1 - wall0)

    # Back to the exact benchmark camera for the image.
    camera.SetPosition(saved[0])
    camera.SetFocalPoint(saved[1])
    camera.SetViewUp(saved[2])
    renderer.ResetCameraClippingRange()
    window.Render()
    return {"warmup_ms": warmup_ms, "frame_ms": wall, "mapper_ms": mapper_ms,
            "cpu_ms": cpu, "cpu_median_ms": statistics.median(cpu),
            "others_cpu": others, "steal_cpu": steal,
            "median_ms": statistics.median(wall), "min_ms": min(wall),
            "mapper_median_ms": statistics.median(mapper_ms)}


def grab_image(window):
    from vtkmodules.vtkRenderingCore import vtkWindowToImageFilter

    grab = vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.SetInputBufferTypeToRGB()
    grab.ReadFrontBufferOff()
    grab.ShouldRerenderOff()
    grab.Update()
    image = grab.GetOutput()
    out = image.NewInstance()
    out.DeepCopy(image)
    return out


def save_bunyk_image(image, out_dir):
    from vtkmodules.vtkIOImage import vtkPNGWriter

    png = os.path.join(out_dir, "bunyk.png")
    w = vtkPNGWriter()
    w.SetFileName(png)
    w.SetInputData(image)
    w.Write()

    dims = image.GetDimensions()
    width, height = dims[0], dims[1]
    arr = image.GetPointData().GetScalars()
    if arr.GetNumberOfComponents() != 3:
        raise Failure(f"grabbed image has {arr.GetNumberOfComponents()} components, not 3")
    # vtkImageData rows run bottom to top, as PFM's do.
    flat = [arr.GetValue(i) / 255.0 for i in range(arr.GetNumberOfValues())]
    pfm = os.path.join(out_dir, "bunyk.pfm")
    write_pfm(pfm, width, height, flat)
    files = [png, pfm]
    try:
        import numpy as np

        npy = os.path.join(out_dir, "bunyk.npy")
        np.save(npy, np.asarray(flat, dtype=np.float32).reshape(height, width, 3))
        files.append(npy)
    except ImportError:
        pass
    return files, (width, height, flat)


def compare_images(bunyk, vfray_pfm):
    """Per-channel differences, VF-Ray minus Bunyk (RGB over black, both in [0, 1])."""
    bw, bh, bflat = bunyk
    w, h, c, vf = read_pfm(vfray_pfm)
    if (w, h) != (bw, bh):
        return {"note": f"sizes differ: VF-Ray {w}x{h}, Bunyk {bw}x{bh}"}
    if c == 1:
        return {"note": "VF-Ray image has one channel; not compared"}
    diffs = [abs(a - b) for a, b in zip(vf, bflat)]
    rms = math.sqrt(sum(d * d for d in diffs) / len(diffs))
    return {"max_abs": max(diffs), "rms": rms,
            "pixels_over_2_255": sum(1 for k in range(0, len(diffs), 3)
                                     if max(diffs[k:k + 3]) > 2.0 / 255.0) / (w * h)}


# ---------------------------------------------------------------------------------------
# VF-Ray side


def run_checked(cmd, what, env=None):
    try:
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              universal_newlines=True, env=env)
    except OSError as e:
        raise Failure(f"{what}: cannot run {cmd[0]}: {e}")
    if proc.returncode != 0:
        raise Failure(f"{what} failed (exit {proc.returncode}): {' '.join(cmd)}\n"
                      f"{proc.stdout}{proc.stderr}")
    return proc


def convert(args, snapshot):
    cmd = [args.convert, "--plot3d", args.xyz, args.q, "-o", snapshot,
           "--size", f"{args.size}x{args.size}", "--azimuth", str(AZIMUTH),
           "--elevation", str(ELEVATION), "--view-angle", str(VIEW_ANGLE),
           "--opacity", str(MAX_OPACITY), "--unit-distance", str(UNIT_DISTANCE)]
    proc = run_checked(cmd, "vfray-convert")
    return (proc.stdout + proc.stderr).strip()


def run_vfray_bench(args, snapshot, image):
    cmd = [args.bench, "--snapshot", snapshot, "--backend", "openmp",
           "--threads", str(args.threads), "--frames", str(args.frames), "--warmup", "1"]
    if image:
        cmd += ["--image", image]
    env = dict(os.environ, OMP_NUM_THREADS=str(args.threads))
    proc = run_checked(cmd, "vfray-bench", env=env)
    m = re.search(r"ms/frame:\s*([-+0-9.eE]+)", proc.stdout)
    if not m:
        raise Failure(f"vfray-bench printed no 'ms/frame: <float>' line:\n{proc.stdout}")
    return float(m.group(1)), proc.stdout.strip()


def camera_mismatch(a, b):
    """Largest relative difference between two camera dicts (points against distance)."""
    dist = math.dist(b["position"], b["focal_point"])
    d = max(math.dist(a["position"], b["position"]) / dist,
            math.dist(a["focal_point"], b["focal_point"]) / dist,
            math.dist(a["view_up"], b["view_up"]),
            abs(a["view_angle"] - b["view_angle"]) / b["view_angle"])
    return d


# ---------------------------------------------------------------------------------------


def main():
    args = parse_args()
    require_file(args.xyz, "Blunt Fin grid file (--xyz)")
    require_file(args.q, "Blunt Fin solution file (--q)")
    if args.convert:
        require_executable(args.convert, "vfray-convert (--convert)")
    if not args.no_vfray:
        require_executable(args.bench, "vfray-bench (--bench)")
    if args.out:
        os.makedirs(args.out, exist_ok=True)
    if sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
        raise Failure("no X display (DISPLAY is unset): run under 'xvfb-run -a'")

    # Mesa's llvmpipe (under xvfb) starts its own threads; keep it to the same count.
    # Only effective before the GL library loads, that is, before the first window.
    os.environ.setdefault("LP_NUM_THREADS", str(args.threads))

    thread_info = limit_vtk_threads(args.threads)
    scene = build_bunyk_scene(args)
    scene["size"] = args.size
    thread_info["Bunyk mapper threads"] = scene["mapper"].GetNumberOfThreads()
    thread_info["LP_NUM_THREADS"] = os.environ.get("LP_NUM_THREADS")
    vtk_camera = camera_dict(scene["camera"], args.size)

    bunyk = time_bunyk(scene, args.frames, args.step)
    integrator = args.integrator
    if integrator == "default":
        integrator = "default (vtkUnstructuredGridPreIntegration)"

    files = []
    bunyk_pixels = None
    if args.out:
        image = grab_image(scene["window"])
        saved, bunyk_pixels = save_bunyk_image(image, args.out)
        files += saved

    work = args.out or tempfile.mkdtemp(prefix="bunyk_compare_")
    snapshot = os.path.join(work, "bluntfin.vfs")
    convert_line = None
    camera_diff = None
    if args.convert:
        convert_line = convert(args, snapshot)
        camera_diff = camera_mismatch(read_snapshot_camera(snapshot), vtk_camera)
        if args.out:
            files.append(snapshot)

    vfray_ms, bench_out, image_diff = None, None, None
    if not args.no_vfray:
        vfray_image = os.path.join(args.out, "vfray.pfm") if args.out else None
        vfray_ms, bench_out = run_vfray_bench(args, snapshot, vfray_image)
        if vfray_image and os.path.isfile(vfray_image):
            files.append(vfray_image)
            try:
                image_diff = compare_images(bunyk_pixels, vfray_image)
            except Failure as e:
                image_diff = {"note": str(e)}
    if not args.out:
        shutil.rmtree(work, ignore_errors=True)

    from vtkmodules.vtkCommonCore import vtkVersion

    # Report.
    cpus = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    print(f"Blunt Fin: {scene['points']} points, {scene['tets']} tets, "
          f"'{scene['scalar_name']}' range [{scene['range'][0]:.9g}, {scene['range'][1]:.9g}]")
    print(f"image {args.size}x{args.size}, {args.threads} threads, {args.frames} frames "
          f"(+-{args.step} deg azimuth between frames), CPU: {cpu_model()} "
          f"({cpus} CPUs available), VTK {vtkVersion.GetVTKVersion()}")
    print("camera: position ({:.9g}, {:.9g}, {:.9g}) focal point ({:.9g}, {:.9g}, {:.9g}) "
          "view up ({:.9g}, {:.9g}, {:.9g}) view angle {:.9g}".format(
              *vtk_camera["position"], *vtk_camera["focal_point"], *vtk_camera["view_up"],
              vtk_camera["view_angle"]))
    if camera_diff is not None:
        verdict = "matches" if camera_diff <= 1e-6 else "DIFFERS FROM"
        print(f"snapshot camera {verdict} the Bunyk scene's (max rel diff {camera_diff:.3g})")
    print("threads: " + ", ".join(f"{k} = {v}" for k, v in thread_info.items()))
    print(f"Bunyk integrator: {integrator}; warm-up frame {bunyk['warmup_ms']:.1f} ms; "
          f"frames (ms): {', '.join(f'{t:.1f}' for t in bunyk['frame_ms'])}; "
          f"mapper TimeToDraw median {bunyk['mapper_median_ms']:.1f} ms; "
          f"process CPU time median {bunyk['cpu_median_ms']:.1f} ms/frame")
    if bunyk["others_cpu"] is not None:
        print(f"while the Bunyk frames ran, other processes used {bunyk['others_cpu']:.2f} "
              f"CPUs on average (hypervisor steal {bunyk['steal_cpu']:.2f} CPUs)" +
              ("; the timings are contended" if bunyk["others_cpu"] + bunyk["steal_cpu"] > 0.25
               else ""))
    print()
    print(f"{'mapper':<52} {'ms/frame':>10} {'Bunyk/this':>11}")
    print(f"{'VTK Bunyk (vtkUnstructuredGridVolumeRayCastMapper)':<52} "
          f"{bunyk['median_ms']:>10.1f} {1.0:>11.2f}")
    if vfray_ms is not None:
        ratio = bunyk["median_ms"] / vfray_ms if vfray_ms > 0 else float("inf")
        print(f"{'VF-Ray (vfray-bench --backend openmp)':<52} {vfray_ms:>10.1f} {ratio:>11.2f}")
    else:
        print(f"{'VF-Ray (vfray-bench --backend openmp)':<52} {'skipped':>10} {'-':>11}")
    if image_diff:
        print("image difference VF-Ray - Bunyk: " +
              ", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k}: {v}"
                        for k, v in image_diff.items()))
    if files:
        print("wrote: " + ", ".join(files))

    if args.out:
        results = {
            "dataset": "bluntfin", "points": scene["points"], "tets": scene["tets"],
            "scalar_range": scene["range"], "size": args.size, "threads": args.threads,
            "frames": args.frames, "azimuth_step_deg": args.step, "cpu": cpu_model(),
            "cpus_available": cpus, "vtk_version": vtkVersion.GetVTKVersion(),
            "camera": vtk_camera, "snapshot_camera_rel_diff": camera_diff,
            "thread_limits": thread_info, "bunyk_integrator": integrator,
            "bunyk": bunyk, "vfray_ms_per_frame": vfray_ms,
            "ratio_bunyk_over_vfray": (bunyk["median_ms"] / vfray_ms) if vfray_ms else None,
            "image_difference": image_diff, "vfray_convert": convert_line,
            "vfray_bench": bench_out,
        }
        with open(os.path.join(args.out, "results.json"), "w") as f:
            json.dump(results, f, indent=2)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except Failure as e:
        print(f"bunyk_compare: error: {e}", file=sys.stderr)
        sys.exit(1)
