#!/usr/bin/python3
"""Illustration-style examples for samples/brain, one 256x256 PNG per object: each lobe in the
colour lobe diagrams commonly give it, its texture drawn at the scale of what a stained section
shows (the drawing is in samples/illustration.py). No real colour image of brain tissue in reach
is 200 px across: the Visible Woman head slice in insighttoolkit5-examples is 142 x 167 pixels in all.

    make_examples.py OUT_DIR
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..'))
from illustration import cells, hatching, rgb, stipple, write_examples  # noqa: E402

# Cortex: a stipple of cell bodies, as in a Nissl-stained section; the deep nuclei as clustered
# cells; the cerebellum as the fine parallel lamellae of its folia.
EXAMPLES = {
    'frontal': lambda: stipple(rgb('#5b86c8'), rgb('#2c4f8a'), 0.02, 1.4, 21),
    'parietal': lambda: stipple(rgb('#e3c45a'), rgb('#a3852a'), 0.02, 1.4, 22),
    'temporal': lambda: stipple(rgb('#6cae64'), rgb('#39703a'), 0.02, 1.4, 23),
    'occipital': lambda: stipple(rgb('#dc7668'), rgb('#9c3f36'), 0.02, 1.4, 24),
    'limbic': lambda: stipple(rgb('#a982c4'), rgb('#6a4a86'), 0.03, 1.1, 25),
    'deep_grey': lambda: cells(rgb('#e0955a'), rgb('#9c5a2c'), 9, 26),
    'cerebellum': lambda: hatching(rgb('#cfa882'), rgb('#8c6440'), 4.0, 15, 27, width=1.3, wobble=2.5),
}

if __name__ == '__main__':
    write_examples(sys.argv[1] if len(sys.argv) > 1 else '.', EXAMPLES, 'make_examples')
