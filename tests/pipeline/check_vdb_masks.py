#!/usr/bin/env python3
"""Reads a pack's MASK section with pyopenvdb (Debian python3-openvdb), as an ordinary VDB client would.

Runs mask_vdb_export to write OUT/masks.vdb (the section's bytes, taken out of the pack file) and
OUT/expected.json (figures of the label volume), then checks every grid: a FloatGrid of class
level set, named after its object, int metadata limner_label, voxel size = spacing, background =
the band's half-width, active voxels inside the volume, and exactly the object's voxels < 0.

  check_vdb_masks.py EXPORT OUT [RECIPE]            exit 0 when every check holds
  check_vdb_masks.py --perturb EXPORT OUT [RECIPE]  self-test: with one expected count off by one,
                                                    exit 0 only when exactly that mismatch is reported
  check_vdb_masks.py --bake LIMNER_BAKE EXPORT OUT  also `limner-bake export-masks OUT/masks.limner
                                                    OUT/objects`: one file per grid, each holding that
                                                    grid alone, passing the same checks
"""
import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pyopenvdb as vdb


def problems_of(vdb_path, expected):
    dims = tuple(expected["dims"])
    grids, _ = vdb.readAll(vdb_path)
    found = []
    if [g.name for g in grids] != [e["name"] for e in expected["grids"]]:
        found.append(f"grid names {[g.name for g in grids]} != {[e['name'] for e in expected['grids']]}")
        return found
    inside_any = np.zeros(dims, dtype=np.int32)
    for g, e in zip(grids, expected["grids"]):
        where = f"grid {g.name!r}"
        if not isinstance(g, vdb.FloatGrid):
            found.append(f"{where}: {type(g).__name__}, not a FloatGrid")
            continue
        if g.gridClass != vdb.GridClass.LEVEL_SET:
            found.append(f"{where}: class {g.gridClass!r}, not level set")
        if g.metadata.get("limner_label") != e["label"]:
            found.append(f"{where}: limner_label {g.metadata.get('limner_label')!r} != {e['label']}")
        if not np.allclose(g.transform.voxelSize(), expected["spacing"], rtol=1e-6):
            found.append(f"{where}: voxel size {g.transform.voxelSize()} != spacing {expected['spacing']}")
        if not np.isclose(g.background, expected["background"], rtol=1e-6):
            found.append(f"{where}: background {g.background} != {expected['background']}")
        lo, hi = g.evalActiveVoxelBoundingBox()
        if min(lo) < 0 or any(h >= d for h, d in zip(hi, dims)):
            found.append(f"{where}: active voxels {lo}..{hi} reach outside the volume {dims}")
        # One voxel beyond the volume on each side, which must all be >= 0.
        values = np.zeros(tuple(d + 2 for d in dims), dtype=np.float32)
        g.copyToArray(values, ijk=(-1, -1, -1))
        if (values < 0).sum() != (values[1:-1, 1:-1, 1:-1] < 0).sum():
            found.append(f"{where}: values < 0 outside the volume")
        inside = values[1:-1, 1:-1, 1:-1] < 0
        count = int(inside.sum())
        if count != e["count"]:
            found.append(f"{where}: {count} voxels < 0, the label volume has {e['count']}")
        if count:
            at = np.argwhere(inside)
            if at.min(axis=0).tolist() != e["min"] or at.max(axis=0).tolist() != e["max"]:
                found.append(f"{where}: voxels < 0 span {at.min(axis=0).tolist()}..{at.max(axis=0).tolist()}, "
                             f"the object's {e['min']}..{e['max']}")
        if np.abs(values).max() > g.background * (1 + 1e-6):
            found.append(f"{where}: |value| exceeds the background {g.background}")
        inside_any += inside
    if inside_any.max(initial=0) > 1:
        found.append(f"{int((inside_any > 1).sum())} voxels are < 0 in more than one grid")
    return found


def exported_problems(bake, out, expected):
    """limner-bake export-masks on the pack: every grid in its own file, which passes problems_of."""
    objects = f"{out}/objects"
    shutil.rmtree(objects, ignore_errors=True)  # files of an earlier run must not pass for this one's
    subprocess.run([bake, "export-masks", f"{out}/masks.limner", objects], check=True, stdout=subprocess.DEVNULL)
    files = sorted(f for f in os.listdir(objects) if f.endswith(".vdb"))
    found = []
    if len(files) != len(expected["grids"]):
        found.append(f"export-masks wrote {len(files)} files for {len(expected['grids'])} grids: {files}")
    by_name = {e["name"]: e for e in expected["grids"]}
    for f in files:
        grids, _ = vdb.readAll(f"{objects}/{f}")
        if len(grids) != 1 or grids[0].name not in by_name:
            found.append(f"{f}: holds {[g.name for g in grids]}, not one of the pack's grids")
            continue
        found += [f"{f}: {p}" for p in problems_of(f"{objects}/{f}", {**expected, "grids": [by_name.pop(grids[0].name)]})]
    found += [f"no exported file holds grid {n!r}" for n in by_name]
    refused = subprocess.run([bake, "export-masks", f"{out}/no_mask.limner", f"{out}/none"], capture_output=True, text=True)
    if refused.returncode != 1 or refused.stderr.count("\n") != 1 or "no_mask.limner: has no MASK section" not in refused.stderr:
        found.append(f"a pack without MASK: exit {refused.returncode}, stderr {refused.stderr!r}")
    return found


def main(argv):
    perturb = "--perturb" in argv
    args = [a for a in argv if a != "--perturb"]
    bake = None
    if "--bake" in args:
        at = args.index("--bake")
        bake = args[at + 1]
        del args[at:at + 2]
    if len(args) not in (2, 3):
        print(__doc__, file=sys.stderr)
        return 2
    export, out = args[0], args[1]
    subprocess.run([export, out] + args[2:], check=True)
    with open(f"{out}/expected.json") as f:
        expected = json.load(f)
    if perturb:
        expected["grids"][0]["count"] += 1
    found = problems_of(f"{out}/masks.vdb", expected)
    if bake and not found:
        found = exported_problems(bake, out, expected)
    for p in found:
        print(f"check_vdb_masks: {p}", file=sys.stderr)
    if perturb:
        e = expected["grids"][0]
        want = [f"grid {e['name']!r}: {e['count'] - 1} voxels < 0, the label volume has {e['count']}"]
        if found != want:
            print(f"check_vdb_masks: the perturbed count was not caught as exactly {want}", file=sys.stderr)
            return 1
        print("check_vdb_masks: the perturbed count was caught")
        return 0
    if not found:
        print(f"check_vdb_masks: {len(expected['grids'])} grids match the label volume {expected['dims']}"
              + (", in the section and exported one per file" if bake else ""))
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
