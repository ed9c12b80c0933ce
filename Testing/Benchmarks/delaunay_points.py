"""Writes the Delaunay tessellation (Qhull, through scipy) of N random points in the
unit cube, with its corners, and a smooth field, as a VF-Ray snapshot; vfray-bench
--mesh renders it with the generated scenes' camera and transfer function. Needs only
numpy and scipy (no VTK), so it runs on the GPU machine too."""
import argparse
import struct
import sys

import numpy as np
from scipy.spatial import Delaunay


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("output")
    ap.add_argument("--points", type=int, default=920000, help="random interior points")
    ap.add_argument("--seed", type=int, default=11)
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    corners = np.array([[c & 1, (c >> 1) & 1, (c >> 2) & 1] for c in range(8)], dtype=float)
    pts = np.vstack([corners, rng.random((a.points, 3))])
    tets = Delaunay(pts).simplices.astype(np.int64)
    f = np.sin(6 * pts[:, 0]) * np.cos(5 * pts[:, 1]) + pts[:, 2]
    with open(a.output, "wb") as out:
        out.write(b"VFRAYSNP")
        out.write(struct.pack("<IQQ", 1, len(pts), len(tets)))
        out.write(pts.astype("<f4").tobytes())
        out.write(f.astype("<f4").tobytes())
        out.write(tets.astype("<i8").tobytes())
        lo, hi = float(f.min()), float(f.max())
        out.write(struct.pack("<I", 2) + struct.pack("<8f", lo, 0, 0, 1, hi, 1, 0, 0))
        out.write(struct.pack("<I", 2) + struct.pack("<4f", lo, 0, hi, 0.5))
        out.write(struct.pack("<f", 0.5))
        # A camera the reader accepts; --mesh replaces it with the orbit camera.
        out.write(struct.pack("<11d", 0.5, 0.5, 4, 0.5, 0.5, 0.5, 0, 1, 0, 30, 1))
        out.write(struct.pack("<III", 0, 512, 512))
    print(f"delaunay_points: {len(pts)} points, {len(tets)} tets -> {a.output}")


if __name__ == "__main__":
    sys.exit(main())
