#!/usr/bin/python3
"""scale.py PACK... [--play LIMNER_PLAY] [--runs N]: what a pack costs, per pack.

Prints a markdown table: voxels, SVOL's element type, pack bytes and bytes per voxel, stored
bytes per section kind, and `limner-play render --mode slice` as a whole process (open to the
first slice written; the median of N runs, 3 by default) with its peak RSS. Compare packs
measured in the same run only. A second table gives the paper's memory claim on what the bake
wrote: the cube atlas (RGBA8, as uploaded, gutters and unused slots included) against one RGBA8
texture of the volume's size per object with cubes. The grids of docs/format.md come from
bench/looks_like/make_ct_recipe.py --dims X,Y,Z.
"""
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# A child that runs the command and prints its peak RSS (kB): one process per measurement, since
# RUSAGE_CHILDREN keeps the largest child seen so far.
PEAK_RSS = ("import resource, subprocess, sys\n"
            "subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, check=True)\n"
            "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)\n")


def slice_seconds(command):
    start = time.perf_counter()
    done = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if done.returncode != 0:
        sys.exit(f"scale: {' '.join(command)}: {done.stderr.strip()}")
    return time.perf_counter() - start


def measure(play, pack, runs, png):
    info = json.loads(subprocess.run([play, "info", "--json", pack], check=True, capture_output=True).stdout)
    stored = {}
    for s in info["sections"]:
        stored[s["kind"]] = stored.get(s["kind"], 0) + s["stored_size"]
    svol = next(s for s in info["sections"] if s["kind"] == "SVOL")
    command = [play, "render", pack, "--mode", "slice", "--out", png]
    seconds = statistics.median(slice_seconds(command) for _ in range(runs))
    peak = subprocess.run([sys.executable, "-c", PEAK_RSS] + command, check=True, capture_output=True, text=True)
    voxels = svol["dims"][0] * svol["dims"][1] * svol["dims"][2]
    atlas = next((s["raw_size"] for s in info["sections"] if s["kind"] == "ATLS"), 0)
    textured = sum(1 for o in info.get("objects", []) if o.get("has_cubes"))
    return {"pack": os.path.basename(pack), "voxels": voxels, "type": svol["element_type"], "size": info["file_size"],
            "stored": stored, "seconds": seconds, "rss_mb": int(peak.stdout.strip()) / 1024.0,
            "atlas": atlas, "textured": textured}


def main(argv):
    play = os.path.join(ROOT, "build/release/runtime/limner-play")
    runs, packs, i = 3, [], 0
    while i < len(argv):
        if argv[i] == "--play" and i + 1 < len(argv):
            play, i = argv[i + 1], i + 2
        elif argv[i] == "--runs" and i + 1 < len(argv):
            runs, i = max(1, int(argv[i + 1])), i + 2
        else:
            packs.append(argv[i])
            i += 1
    if not packs:
        print(__doc__, file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory() as tmp:
        rows = [measure(play, p, runs, os.path.join(tmp, "slice.png")) for p in packs]
    kinds = []
    for r in rows:
        kinds += [k for k in r["stored"] if k not in kinds]
    head = ["pack", "voxels", "SVOL", "pack MB", "bytes / voxel"] + [f"{k} MB" for k in kinds] + \
        [f"slice, whole process (median of {runs})", "its peak RSS MB"]
    print("| " + " | ".join(head) + " |")
    print("|---|" + "---:|" * (len(head) - 1))
    for r in rows:
        cells = [r["pack"], f"{r['voxels'] / 1e6:.1f} M", r["type"], f"{r['size'] / 1e6:.1f}",
                 f"{r['size'] / r['voxels']:.2f}"]
        cells += [f"{r['stored'].get(k, 0) / 1e6:.2f}" for k in kinds]
        cells += [f"{r['seconds']:.2f} s", f"{r['rss_mb']:.0f}"]
        print("| " + " | ".join(cells) + " |")
    print()
    print("| pack | objects with cubes | atlas MiB | full-resolution textures MiB | atlas share |")
    print("|---|---:|---:|---:|---:|")
    for r in rows:
        full = r["textured"] * r["voxels"] * 4
        share = f"1/{full / r['atlas']:.1f}" if r["atlas"] else "n/a"
        print(f"| {r['pack']} | {r['textured']} | {r['atlas'] / 2**20:.2f} | {full / 2**20:.1f} | {share} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
