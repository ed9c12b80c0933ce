#!/usr/bin/env python3
"""The benchmark report of vfray-mappers: a markdown table, an error-versus-time plot and
the acceptance checks, from the files vfray-mappers writes.

    bench_report.py DIR

reads DIR/mappers.csv, DIR/slab.csv and DIR/conditions.txt and writes DIR/report.md and
DIR/error_vs_time.png. Exit status 1 when an image held a NaN or an infinity.
"""

import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")  # no display: the plot goes to a file
import matplotlib.pyplot as plt  # noqa: E402

DEFAULT_ET = 0.999  # vtkVFRayMapper's default EarlyTerminationThreshold
FLOOR = 1e-12  # errors below it are drawn at it (log axis)


def read_rows(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k in ("isd", "et", "ms_median", "ms_min", "ms_max", "ms_first", "ms_setup",
                  "rmse_rgba", "max_rgba", "rmse_rgb", "max_rgb"):
            r[k] = float(r[k])
        for k in ("samples", "width", "height", "frames", "nonfinite"):
            r[k] = int(r[k])
    return rows


def label(r):
    if r["mapper"] == "vtkVFRayMapper":
        return f"VF-Ray {r['backend']} {r['mode']} ISD {r['isd']:g} ET {r['et']:g}"
    if r["samples"]:
        return f"Resample To Image {r['samples']}^3"
    return r["mapper"]


def family(r):
    if r["mapper"] == "vtkVFRayMapper":
        return f"VF-Ray {r['backend']} {r['mode']}"
    if r["samples"]:
        return "Resample To Image"
    return r["mapper"]


def pareto(rows):
    """The rows no other row beats in both time and error."""
    front = []
    for r in rows:
        beaten = any(o is not r and o["ms_median"] <= r["ms_median"] and o["rmse_rgba"] <= r["rmse_rgba"]
                     and (o["ms_median"] < r["ms_median"] or o["rmse_rgba"] < r["rmse_rgba"]) for o in rows)
        if not beaten:
            front.append(r)
    return sorted(front, key=lambda r: r["ms_median"])


def default_row(rows, measured="window"):
    ours = [r for r in rows if r["mapper"] == "vtkVFRayMapper" and r["backend"] == "OpenMP"
            and r["isd"] == 1.0 and abs(r["et"] - DEFAULT_ET) < 1e-9 and r["measured"] == measured]
    exact = [r for r in ours if r["mode"].lower().startswith("exact")]
    return (exact or ours or [None])[0]


def checks(scene, rows, rays):
    """The acceptance lines of one scene (window rows)."""
    d = default_row(rows)
    own = default_row(rays, "rays")
    if d is None:
        return [f"| {scene} | no default row | | | | | | |"]
    vtk = [r for r in rows if r["mapper"] != "vtkVFRayMapper"]
    worst = min(vtk, key=lambda r: r["rmse_rgba"]) if vtk else None
    err_ok = worst is None or d["rmse_rgba"] < worst["rmse_rgba"]
    slow = [r for r in vtk if r["mapper"].startswith("Bunyk") or "ZSweep" in r["mapper"]]
    fastest_slow = min(slow, key=lambda r: r["ms_median"]) if slow else None
    time_ok = fastest_slow is None or d["ms_median"] < fastest_slow["ms_median"]
    own_rmse = f"{own['rmse_rgba']:.2e}" if own else ""
    return [f"| {scene} | {d['rmse_rgba']:.2e} | {own_rmse} | {worst['rmse_rgba']:.2e} ({label(worst)}) | "
            f"{'yes' if err_ok else '**no**'} | {d['ms_median']:.1f} | "
            f"{fastest_slow['ms_median']:.1f} ({label(fastest_slow)}) | {'yes' if time_ok else '**no**'} |"]


def table(rows, front):
    out = ["| mapper | ms/frame | 1st frame (ms) | set-up (ms) | RMSE (RGBA) | max (RGBA) | Pareto |",
           "|---|---:|---:|---:|---:|---:|:---:|"]
    for r in sorted(rows, key=lambda r: r["ms_median"]):
        setup = f"{r['ms_setup']:.0f}" if r["ms_setup"] else ""
        out.append(f"| {label(r)} | {r['ms_median']:.1f} | {r['ms_first']:.0f} | {setup} | "
                   f"{r['rmse_rgba']:.2e} | {r['max_rgba']:.2e} | {'*' if r in front else ''} |")
    return out


def plot(scenes, by_scene, rays, path):
    n = len(scenes)
    cols = min(3, n)
    nrows = (n + cols - 1) // cols
    fig, axes = plt.subplots(nrows, cols, figsize=(5.2 * cols, 4.4 * nrows), squeeze=False)
    markers = "os^vD<>phX*"
    fams = sorted({family(r) for s in scenes for r in by_scene[s]})
    style = {f: (markers[i % len(markers)], f"C{i % 10}") for i, f in enumerate(fams)}
    for ax, s in zip(axes.flat, scenes):
        rows = by_scene[s]
        for f in fams:
            pts = [r for r in rows if family(r) == f]
            if pts:
                m, c = style[f]
                ax.scatter([r["ms_median"] for r in pts], [max(r["rmse_rgba"], FLOOR) for r in pts],
                           marker=m, color=c, s=28, label=f, alpha=0.85)
        own = rays.get(s, [])
        if own:
            ax.scatter([r["ms_median"] for r in own], [max(r["rmse_rgba"], FLOOR) for r in own], marker="x",
                       color="0.55", s=18, lw=0.8, label="VF-Ray's own image at its rays (not on the front)")
        front = pareto(rows)
        ax.step([r["ms_median"] for r in front], [max(r["rmse_rgba"], FLOOR) for r in front],
                where="post", color="k", lw=1, ls="--")
        ax.scatter([r["ms_median"] for r in front], [max(r["rmse_rgba"], FLOOR) for r in front],
                   facecolors="none", edgecolors="k", s=90, lw=1)
        d = default_row(rows)
        if d:
            ax.annotate("default", (d["ms_median"], max(d["rmse_rgba"], FLOOR)), xytext=(6, -12),
                        textcoords="offset points", fontsize=8)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(s)
        ax.set_xlabel("ms/frame (median)")
        ax.set_ylabel("RMSE of premultiplied RGBA")
        ax.grid(True, which="both", lw=0.3)
    for ax in list(axes.flat)[n:]:
        ax.axis("off")
    handles, labels = [], []
    for ax in axes.flat:
        for h, l in zip(*ax.get_legend_handles_labels()):
            if l not in labels:
                handles.append(h)
                labels.append(l)
    fig.legend(handles, labels, loc="lower center", ncol=min(4, len(labels)), fontsize=8)
    fig.suptitle("Error against run time (window, float read-back); circled and dashed: Pareto front")
    fig.tight_layout(rect=(0, 0.04 + 0.025 * math.ceil(len(labels) / 4), 1, 0.96))
    fig.savefig(path, dpi=110)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    d = sys.argv[1]
    rows = read_rows(os.path.join(d, "mappers.csv"))
    with open(os.path.join(d, "slab.csv"), newline="") as f:
        slab = list(csv.DictReader(f))
    with open(os.path.join(d, "conditions.txt")) as f:
        conditions = [line.rstrip("\n") for line in f if line.strip()]
    scenes = list(dict.fromkeys(r["scene"] for r in rows))
    window = {s: [r for r in rows if r["scene"] == s and r["measured"] == "window"] for s in scenes}
    rays = {s: [r for r in rows if r["scene"] == s and r["measured"] == "rays"] for s in scenes}
    nonfinite = sum(r["nonfinite"] for r in rows)

    plot(scenes, window, rays, os.path.join(d, "error_vs_time.png"))

    md = ["# Error against run time: vtkVFRayMapper and VTK's unstructured-grid mappers", "",
          "Measured by `make bench` (`vfray-mappers`, then `bench_report.py`) on this machine:", ""]
    md += [f"- {c}" for c in conditions]
    md += ["", "Each row renders the scene's view in the same window (same camera, transfer function "
           "and unit distance); the error is that of the window, read back as float premultiplied "
           "RGBA, against the float64 reference renderer (analytic for the cube) at the window's "
           "pixel centres. *Pareto*: no other row of the scene is both faster and more accurate. "
           "ISD: ImageSampleDistance; ET: early-termination threshold (1 = off, 0.999 the default). "
           "At ISD 2 the window shows a quarter of the rays, magnified, and that is what its error "
           "measures. Data: [mappers.csv](mappers.csv); plot: [error_vs_time.png](error_vs_time.png).",
           "", "![error against run time](error_vs_time.png)", ""]

    md += ["## Acceptance", "",
           "Our default (Exact, OpenMP, ISD 1, ET 0.999) against VTK's mappers, window against window:", "",
           "| scene | default RMSE (window) | its own image at its rays | best VTK RMSE (window) | lower | "
           "default ms/frame | fastest of Bunyk and Z sweep (ms/frame) | faster |",
           "|---|---:|---:|---|:---:|---:|---|:---:|"]
    for s in scenes:
        md += checks(s, window[s], rays[s])
    md += ["", f"NaN or infinite values over all images: {nonfinite}.", ""]

    md += ["## Float read-back check (constant slab)", "",
           "A slab of thickness 1 with constant colour (0.9, 0.5, 0.2) and attenuation 0.5, seen face "
           "on in parallel projection: premultiplied RGBA = C (1 - e^-0.5), alpha 1 - e^-0.5. Mean over "
           "the pixels inside its footprint (away from its edges), the largest deviation there, and the "
           "largest value outside (background: black, alpha 0).", "",
           "| mapper | R | G | B | A | max dev. inside | max outside |", "|---|---:|---:|---:|---:|---:|---:|"]
    for r in slab:
        md.append(f"| {r['mapper']} | {float(r['R']):.6f} | {float(r['G']):.6f} | {float(r['B']):.6f} | "
                  f"{float(r['A']):.6f} | {float(r['max_dev_inside']):.2e} | {float(r['max_outside']):.2e} |")
    if slab:
        e = slab[0]
        md.append(f"| *closed form* | {float(e['expected_R']):.6f} | {float(e['expected_G']):.6f} | "
                  f"{float(e['expected_B']):.6f} | {float(e['expected_A']):.6f} | | |")
    md.append("")

    for s in scenes:
        front = pareto(window[s])
        md += [f"## {s}", ""] + table(window[s], front) + [""]
        if rays[s]:
            md += [f"vtkVFRayMapper's own image (`GetLastImage`) against the reference at its rays, "
                   f"{s}:", "", "| backend | mode | ISD | ET | rays | RMSE (RGBA) | max (RGBA) |",
                   "|---|---|---:|---:|---|---:|---:|"]
            for r in rays[s]:
                md.append(f"| {r['backend']} | {r['mode']} | {r['isd']:g} | {r['et']:g} | "
                          f"{r['width']}x{r['height']} | {r['rmse_rgba']:.2e} | {r['max_rgba']:.2e} |")
            md.append("")

    with open(os.path.join(d, "report.md"), "w") as f:
        f.write("\n".join(md))
    print(f"wrote {os.path.join(d, 'report.md')} and {os.path.join(d, 'error_vs_time.png')}")
    if nonfinite:
        print(f"bench_report: {nonfinite} NaN or infinite values in the images", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
