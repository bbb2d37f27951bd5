"""Illustration-style example textures for the samples: stipple, hatching, cells and trabeculae
in the colours anatomy atlases use, 256x256 pixels, with features a few pixels across (dots,
strokes, cells) that a solid texture reproduces.

Deterministic (fixed seeds), so a rebake reuses the cubes. Needs Debian's python3-numpy and
python3-pil. Provenance: drawn by this code, no third-party pixels."""
import os

import numpy as np
from PIL import Image, ImageDraw, ImageFilter

SIZE = 256


def rgb(hex_colour):
    return tuple(int(hex_colour[i:i + 2], 16) for i in (1, 3, 5))


def shade(colour, f):
    return tuple(int(max(0, min(255, c * f))) for c in colour)


def stipple(base, ink, density, radius, seed, jitter=0.45):
    """Dots on a jittered grid (even, like a stipple engraving), sizes varying, on a mottled ground."""
    rng = np.random.default_rng(seed)
    im = Image.new('RGB', (SIZE, SIZE), base)
    ground = rng.normal(0, 1, (SIZE // 8, SIZE // 8))
    ground = Image.fromarray(np.uint8(np.clip(128 + 40 * ground, 0, 255))).resize((SIZE, SIZE), Image.BICUBIC)
    g = np.asarray(ground, np.float32) / 255.0
    a = np.asarray(im, np.float32) * (0.9 + 0.2 * g[..., None])
    im = Image.fromarray(np.uint8(np.clip(a, 0, 255)))
    d = ImageDraw.Draw(im)
    step = 1.0 / np.sqrt(density)
    for gy in np.arange(0, SIZE, step):
        for gx in np.arange(0, SIZE, step):
            x = gx + rng.uniform(-jitter, jitter) * step
            y = gy + rng.uniform(-jitter, jitter) * step
            r = radius * rng.uniform(0.6, 1.3)
            d.ellipse([x - r, y - r, x + r, y + r], fill=shade(ink, rng.uniform(0.85, 1.1)))
    return im.filter(ImageFilter.GaussianBlur(0.6))


def hatching(base, ink, spacing, angle, seed, width=1.4, wobble=1.5):
    """Parallel strokes with jittered spacing and wobble (muscle fibres, vessel walls)."""
    rng = np.random.default_rng(seed)
    big = SIZE * 2
    im = Image.new('RGB', (big, big), base)
    d = ImageDraw.Draw(im)
    y = 0.0
    while y < big:
        pts = [(x, y + wobble * np.sin(x / rng.uniform(12, 30) + rng.uniform(0, 6))) for x in range(0, big + 8, 8)]
        d.line(pts, fill=shade(ink, rng.uniform(0.8, 1.1)), width=max(1, int(round(width * rng.uniform(0.7, 1.3)))))
        y += spacing * rng.uniform(0.7, 1.3)
    im = im.rotate(angle, resample=Image.BICUBIC).crop((SIZE // 2, SIZE // 2, SIZE // 2 + SIZE, SIZE // 2 + SIZE))
    return im.filter(ImageFilter.GaussianBlur(0.5))


def cells(base, wall, cell, seed):
    """Irregular cells with darker walls and a dot inside (liver lobules, renal cortex)."""
    rng = np.random.default_rng(seed)
    n = int((SIZE / cell) ** 2)
    pts = rng.uniform(0, SIZE, (n, 2))
    yy, xx = np.mgrid[0:SIZE, 0:SIZE]
    d1 = np.full((SIZE, SIZE), 1e9)
    d2 = np.full((SIZE, SIZE), 1e9)
    for px, py in pts:  # periodic: the texture tiles
        for ox in (-SIZE, 0, SIZE):
            for oy in (-SIZE, 0, SIZE):
                dd = np.hypot(xx - px - ox, yy - py - oy)
                d2 = np.where(dd < d1, d1, np.minimum(d2, dd))
                d1 = np.minimum(d1, dd)
    edge = np.clip(1.0 - (d2 - d1) / 2.5, 0, 1)
    centre = np.clip(1.0 - d1 / 2.2, 0, 1)
    b = np.array(base, np.float32)
    w = np.array(wall, np.float32)
    a = b[None, None] * (1 - edge[..., None]) + w[None, None] * edge[..., None]
    a = a * (1 - 0.6 * centre[..., None]) + w[None, None] * 0.6 * centre[..., None]
    a *= (0.92 + 0.16 * rng.uniform(0, 1, (SIZE, SIZE)))[..., None]
    return Image.fromarray(np.uint8(np.clip(a, 0, 255))).filter(ImageFilter.GaussianBlur(0.5))


def trabecular(base, ink, seed):
    """Bone: a net of trabeculae (thresholded smooth noise) in ivory."""
    rng = np.random.default_rng(seed)
    f = np.zeros((SIZE, SIZE))
    for octave, amp in ((16, 1.0), (8, 0.5), (4, 0.25)):
        n = rng.normal(0, 1, (SIZE // octave, SIZE // octave))
        f += amp * np.asarray(Image.fromarray(n.astype(np.float32)).resize((SIZE, SIZE), Image.BICUBIC))
    band = np.exp(-(f / 0.25) ** 2)  # thin ridges where the field crosses zero
    b = np.array(base, np.float32)
    k = np.array(ink, np.float32)
    a = b[None, None] * (1 - band[..., None]) + k[None, None] * band[..., None]
    return Image.fromarray(np.uint8(np.clip(a, 0, 255))).filter(ImageFilter.GaussianBlur(0.5))


def write_examples(out, examples, tag):
    """Writes every example as OUT/NAME.png, each through a temporary file (never a half-written
    example), and says how many it wrote."""
    os.makedirs(out, exist_ok=True)
    for name, make in examples.items():
        path = os.path.join(out, name + '.png')
        tmp = path + '.tmp.png'
        make().save(tmp)
        os.replace(tmp, path)
    print(f'{tag}: {len(examples)} examples in {out}')
