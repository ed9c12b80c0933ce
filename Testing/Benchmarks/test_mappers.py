#!/usr/bin/env python3
"""Quick test of the benchmark: vfray-mappers on a tiny window with one frame, then
bench_report.py; checks that the CSV holds every mapper's rows and the report was written,
and that VF-Ray's Exact rays on the crater (without early termination) are within the
mapper image tests' bound.

    test_mappers.py VFRAY_MAPPERS REPORT_PY OUT_DIR
"""

import csv
import os
import subprocess
import sys

SCENES = ["cube", "transparent", "crater"]
RESAMPLE = [8, 12]


def main():
    tool, report, out = sys.argv[1:4]
    os.makedirs(out, exist_ok=True)
    subprocess.run([tool, "--size", "24", "--frames", "1", "--vtk-frames", "1", "--slow-frames", "1",
                    "--scenes", ",".join(SCENES), "--resample", ",".join(map(str, RESAMPLE)),
                    "--out", out], check=True)
    subprocess.run([sys.executable, report, out], check=True)
    with open(os.path.join(out, "mappers.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(out, "conditions.txt")) as f:
        modes = next(l for l in f if l.startswith("integration modes:")).split(":", 1)[1].split(",")
    failures = []
    for s in SCENES:
        mine = [r for r in rows if r["scene"] == s]
        want = {("vtkVFRayMapper", "window"): len(modes) * 2 * 4, ("vtkVFRayMapper", "rays"): len(modes) * 2 * 4,
                ("vtkProjectedTetrahedraMapper", "window"): 1, ("Bunyk (default integrator)", "window"): 1,
                ("Bunyk (linear integrator)", "window"): 1, ("vtkUnstructuredGridVolumeZSweepMapper", "window"): 1,
                ("Resample To Image + vtkGPUVolumeRayCastMapper", "window"): len(RESAMPLE)}
        for (mapper, measured), n in want.items():
            got = sum(r["mapper"] == mapper and r["measured"] == measured and r["backend"] in ("OpenMP", "-")
                      for r in mine)
            if got != n:
                failures.append(f"{s}: {got} rows of {mapper} ({measured}), expected {n}")
        for r in mine:
            if not (float(r["rmse_rgba"]) < 1.0 and float(r["ms_median"]) > 0.0):
                failures.append(f"{s}: implausible row {r}")
    # The crater is made by VTK's filters, collapsed and inverted cells included: VF-Ray's
    # Exact rays there without early termination (which cuts rays short on purpose) must
    # meet the bound of the mapper's image tests (test_mapper_image).
    for r in rows:
        if (r["scene"] == "crater" and r["mapper"] == "vtkVFRayMapper" and r["mode"] == "Exact"
                and r["measured"] == "rays" and r["et"] == "1" and not float(r["rmse_rgba"]) < 1e-5):
            failures.append(f"crater: VF-Ray's Exact RMSE {r['rmse_rgba']} against the reference, not below 1e-5")
    for name in ("report.md", "error_vs_time.png", "slab.csv"):
        if not os.path.getsize(os.path.join(out, name)):
            failures.append(f"{name} is empty")
    for f in failures:
        print("FAIL:", f)
    print(f"{len(rows)} rows, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
