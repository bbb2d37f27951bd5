#!/usr/bin/python3
"""Illustration-style examples for samples/abdomen, one 256x256 PNG per material, for the organs
no real image in reach fits (the drawing is in samples/illustration.py).

    make_examples.py OUT_DIR
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..'))
from illustration import cells, hatching, rgb, stipple, trabecular, write_examples  # noqa: E402

# Atlas colours (Netter-like): liver red-brown, spleen purple-red, kidneys dark red, stomach and
# bowel pink, arteries red, veins blue, bone ivory, muscle red with fibres, lung pale pink.
EXAMPLES = {
    'liver': lambda: cells(rgb('#9b4a3a'), rgb('#6e2c22'), 11, 1),
    'spleen': lambda: stipple(rgb('#7d3650'), rgb('#4e1f33'), 0.018, 1.6, 2),
    'kidney': lambda: hatching(rgb('#9a3030'), rgb('#5e1a1a'), 5.5, 75, 3),
    'stomach': lambda: hatching(rgb('#e0a39a'), rgb('#b06d66'), 7.0, 20, 4, width=2.0, wobble=3.0),
    'bowel': lambda: stipple(rgb('#e6b8a2'), rgb('#b07e6a'), 0.012, 2.0, 5),
    'artery': lambda: hatching(rgb('#d23a2a'), rgb('#8a1c14'), 4.5, 0, 6, width=1.2),
    'vein': lambda: hatching(rgb('#3b5fb0'), rgb('#1f356e'), 4.5, 0, 7, width=1.2),
    'bone': lambda: trabecular(rgb('#efe4c8'), rgb('#b8a47a'), 8),
    'muscle': lambda: hatching(rgb('#b2473c'), rgb('#742a22'), 3.5, 90, 9, width=1.1, wobble=0.8),
    'lung': lambda: stipple(rgb('#f0c8c4'), rgb('#c89892'), 0.02, 1.2, 10),
    'gland': lambda: stipple(rgb('#d9b25a'), rgb('#9c7a2e'), 0.03, 1.1, 11),
}

if __name__ == '__main__':
    write_examples(sys.argv[1] if len(sys.argv) > 1 else '.', EXAMPLES, 'make_examples')
