#!/usr/bin/python3
"""make_ct_recipe.py OUT_DIR [--dims X,Y,Z]

The untuned-data check of docs/solid.md: TotalSegmentator's abdominal CT from ../shared/data
(3 mm, 122x101x30) resampled to 1 mm (366x303x90), or to the grid --dims gives (512,424,126 and
512,512,400 are the full-size grids of docs), the scan linearly and the labels by nearest; and a
recipe with every label present as its own object, each with the abdomen sample's generated
example for its tissue and nothing else set. Writes OUT_DIR/ct.nii.gz, labels.nii.gz, ct41.json.
Run samples/abdomen/make_examples.py first (scripts/demo does). Needs python3-nibabel."""
import json
import os
import sys

import nibabel as nib
import numpy as np

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
DATA = os.path.join(ROOT, "..", "shared", "data", "segmented")
EXAMPLES = os.path.join(ROOT, "samples", "abdomen", "examples")
FACTOR = 3


def source_coordinates(n, m):
    """Where each of m output samples along an axis of n input samples lies (centres aligned)."""
    return (np.arange(m) + 0.5) * n / m - 0.5


def resample_linear(a, axis, m):
    x = source_coordinates(a.shape[axis], m)
    n = a.shape[axis]
    i0 = np.clip(np.floor(x).astype(int), 0, n - 1)
    i1 = np.clip(i0 + 1, 0, n - 1)
    t = np.clip(x - np.floor(x), 0, 1)
    shape = [1] * a.ndim
    shape[axis] = -1
    t = t.reshape(shape).astype(np.float32)
    return np.take(a, i0, axis=axis) * (1 - t) + np.take(a, i1, axis=axis) * t


def resample_nearest(a, axis, m):
    x = source_coordinates(a.shape[axis], m)
    return np.take(a, np.clip(np.rint(x).astype(int), 0, a.shape[axis] - 1), axis=axis)


def tissue(name):
    for key, ex in (("liver", "liver"), ("spleen", "spleen"), ("kidney", "kidney"), ("stomach", "stomach"),
                    ("pancreas", "gland"), ("adrenal", "gland"), ("gallbladder", "gland"), ("bowel", "bowel"),
                    ("duodenum", "bowel"), ("colon", "bowel"), ("esophagus", "bowel"), ("lung", "lung"),
                    ("vertebrae", "bone"), ("rib", "bone"), ("sacrum", "bone"), ("sternum", "bone"),
                    ("costal", "bone"), ("hip", "bone"), ("aorta", "artery"), ("artery", "artery"),
                    ("vena", "vein"), ("vein", "vein"), ("heart", "artery"), ("autochthon", "muscle"),
                    ("iliopsoas", "muscle"), ("gluteus", "muscle"), ("spinal", "gland"), ("bladder", "gland")):
        if key in name:
            return ex
    return "gland"


def main():
    args = sys.argv[1:]
    dims = None
    if len(args) == 3 and args[1] == "--dims":
        dims = [int(v) for v in args[2].split(",")]
        args = args[:1]
    if len(args) != 1 or (dims is not None and (len(dims) != 3 or min(dims) < 1)):
        print(__doc__)
        return 2
    out = args[0]
    os.makedirs(out, exist_ok=True)
    ct = nib.load(os.path.join(DATA, "totalseg_abdomen_ct_122x101x30_i16.nii.gz"))
    seg = nib.load(os.path.join(DATA, "totalseg_abdomen_ct_seg_122x101x30_u8.nii.gz"))
    a = np.asanyarray(ct.dataobj).astype(np.float32)
    labels = np.asanyarray(seg.dataobj)
    source = a.shape
    dims = dims or [n * FACTOR for n in source]
    for axis in range(3):
        a = resample_linear(a, axis, dims[axis])
        labels = resample_nearest(labels, axis, dims[axis])
    scale = np.array([source[k] / dims[k] for k in range(3)])
    affine = ct.affine.copy()
    affine[:3, :3] = ct.affine[:3, :3] * scale  # columns scaled: each axis's new spacing
    affine[:3, 3] += ct.affine[:3, :3] @ ((scale - 1) / 2)
    nib.save(nib.Nifti1Image(np.round(a).astype(np.int16), affine), os.path.join(out, "ct.nii.gz"))
    nib.save(nib.Nifti1Image(labels.astype(np.uint8), affine), os.path.join(out, "labels.nii.gz"))
    names = json.load(open(os.path.join(DATA, "totalseg_label_names.json")))["total"]
    objects = []
    for label in sorted(int(v) for v in np.unique(labels) if v != 0):
        name = names[str(label)]
        objects.append({"name": name, "label": label,
                        "example": {"image": os.path.join(EXAMPLES, tissue(name) + ".png")}})
    recipe = {"volume": "ct.nii.gz", "labels": "labels.nii.gz", "objects": objects}
    json.dump(recipe, open(os.path.join(out, "ct41.json"), "w"), indent=1)
    print("make_ct_recipe: %d objects, %s voxels, in %s" % (len(objects), "x".join(map(str, a.shape)), out))
    return 0


sys.exit(main())
