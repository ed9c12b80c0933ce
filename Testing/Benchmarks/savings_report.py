#!/usr/bin/env python3
"""Table of the savings of a frame from the logs of savings.sh.

usage: savings_report.py LOGDIR [LOGDIR ...] > table.md

One row per case: the scene's features, ms/frame with the saving and, for interleaved
cases, without it (the same frames, alternating) and their ratio, and bytes per tet.
Each LOGDIR is one backend's run; its device (or host) is read from the logs.
"""
import pathlib
import re
import sys


def parse(path):
    text = path.read_text(errors="replace")
    row = {"case": path.stem}

    def grab(pattern, key, cast=str):
        m = re.search(pattern, text, re.M)
        if m:
            row[key] = cast(m.group(1))

    grab(r"^image: (.*)$", "image")
    grab(r"^features: (.*)$", "features")
    grab(r"integration ([a-z]+)", "integration")
    grab(r"^ms/frame: ([0-9.]+)", "ms", float)
    grab(r"^ms/frame without ([a-z-]+):", "saving")
    grab(r"^ms/frame without [a-z-]+: ([0-9.]+)", "ms_without", float)
    grab(r"^with/without [a-z-]+ time per frame: ([0-9.]+)", "ratio", float)
    grab(r"^bytes/tet: ([0-9.]+)", "bytes_per_tet", float)
    grab(r"^mesh: (.*)$", "mesh")
    grab(r"^rc: ([0-9]+)", "rc", int)
    return row


def table(rows):
    # A feature's cost: its specialised frame against the one without any (spec-perspective).
    base = next((r["ms"] for r in rows if r["case"] == "spec-perspective" and "ms" in r), None)
    out = ["| case | features | ms/frame with | ms/frame without | with/without | vs spec-perspective | bytes/tet |",
           "|---|---|---|---|---|---|---|"]
    for r in rows:
        if r.get("rc", 1) != 0:
            out.append(f"| {r['case']} | failed (rc {r.get('rc', '?')}) | | | | | |")
            continue
        saving = r.get("saving")
        without = f"{r['ms_without']:.3f} (no {saving})" if saving else ""
        ratio = f"{r['ratio']:.3f}" if "ratio" in r else ""
        cost = f"{r['ms'] / base:.3f}" if base and "ms" in r and r["case"].startswith(("spec-", "cells-")) else ""
        out.append(f"| {r['case']} | {r.get('features', '')}, {r.get('integration', '')} | {r.get('ms', float('nan')):.3f} | {without} | "
                   f"{ratio} | {cost} | {r.get('bytes_per_tet', float('nan')):.2f} |")
    return "\n".join(out)


UPLOAD = re.compile(r"^uploads (\w+)\s+reuse (on|off)\s*: ([0-9.]+) ms/frame .*?, ([0-9.]+) bytes/frame uploaded "
                    r"\(mesh ([0-9.]+), scalars ([0-9.]+), tf ([0-9.]+), other ([0-9.]+)\), ([0-9.]+) allocations/frame", re.M)


def uploads_table(path):
    """The --uploads case's frames, reuse on against off."""
    found = {}
    for m in UPLOAD.finditer(path.read_text(errors="replace")):
        found[(m.group(1), m.group(2))] = m
    if not found:
        return ""
    out = ["| frames | reuse on: ms/frame | bytes/frame (mesh, scalars, tf) | allocations/frame | "
           "reuse off: ms/frame | bytes/frame | allocations/frame |", "|---|---|---|---|---|---|---|"]
    for case in dict.fromkeys(k[0] for k in found):
        on, off = found.get((case, "on")), found.get((case, "off"))
        if not on or not off:
            continue
        out.append(f"| {case} | {float(on.group(3)):.3f} | {float(on.group(4)):.0f} ({float(on.group(5)):.0f}, "
                   f"{float(on.group(6)):.0f}, {float(on.group(7)):.0f}) | {float(on.group(9)):.1f} | "
                   f"{float(off.group(3)):.3f} | {float(off.group(4)):.0f} | {float(off.group(9)):.1f} |")
    return "\n".join(out)


def main():
    for d in sys.argv[1:]:
        rows = [parse(p) for p in sorted(pathlib.Path(d).glob("*.log"))]
        images = sorted({r.get("image", "") for r in rows if r.get("image")})
        print(f"### {d}\n")
        for i in images:
            print(f"- {i}")
        print()
        print(table([r for r in rows if r["case"] != "uploads"]))
        print()
        up = pathlib.Path(d) / "uploads.log"
        if up.exists():
            print(uploads_table(up))
            print()


if __name__ == "__main__":
    main()
