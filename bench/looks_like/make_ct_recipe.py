#!/usr/bin/python3
"""make_ct_recipe.py OUT_DIR

The untuned-data check of docs/solid.md: TotalSegmentator's abdominal CT from ../shared/data
(3 mm, 122x101x30) resampled to 1 mm (366x303x90; the scan linearly, the labels by nearest), and a
recipe with every label present as its own object, each with the abdomen sample's generated
example for its tissue and nothing else set. Writes OUT_DIR/ct.nii.gz, labels.nii.gz, ct41.json.
Run samples/abdomen/make_examples.py first (scripts/demo does)."""
import json
import os
import sys

import nibabel as nib
import numpy as np

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
DATA = os.path.join(ROOT, "..", "shared", "data", "segmented")
EXAMPLES = os.path.join(ROOT, "samples", "abdomen", "examples")
FACTOR = 3


def upsample_linear(a, axis):
    n = a.shape[axis]
    x = (np.arange(n * FACTOR) + 0.5) / FACTOR - 0.5
    i0 = np.clip(np.floor(x).astype(int), 0, n - 1)
    i1 = np.clip(i0 + 1, 0, n - 1)
    t = np.clip(x - np.floor(x), 0, 1)
    shape = [1] * a.ndim
    shape[axis] = -1
    t = t.reshape(shape)
    return np.take(a, i0, axis=axis) * (1 - t) + np.take(a, i1, axis=axis) * t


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
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    ct = nib.load(os.path.join(DATA, "totalseg_abdomen_ct_122x101x30_i16.nii.gz"))
    seg = nib.load(os.path.join(DATA, "totalseg_abdomen_ct_seg_122x101x30_u8.nii.gz"))
    a = np.asanyarray(ct.dataobj).astype(np.float32)
    for axis in range(3):
        a = upsample_linear(a, axis)
    labels = np.asanyarray(seg.dataobj)
    for axis in range(3):
        labels = np.repeat(labels, FACTOR, axis=axis)
    affine = ct.affine.copy()
    affine[:3, :3] /= FACTOR
    affine[:3, 3] += ct.affine[:3, :3] @ np.full(3, (1.0 / FACTOR - 1) / 2)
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
