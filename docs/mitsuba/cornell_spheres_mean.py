"""Renders docs/mitsuba/cornell_spheres.xml (scenes/cornell_spheres.ron in Mitsuba 3) in
independent batches and prints the image mean per channel with its standard error (from the
batch means): the reference the tracers' sphere-scene tests hold their means to.

    python3 -m venv /tmp/mitsuba && /tmp/mitsuba/bin/pip install mitsuba==3.9.1 numpy
    /tmp/mitsuba/bin/python docs/mitsuba/cornell_spheres_mean.py --batches 8 --spp 256
"""
import argparse
import json
import os

import mitsuba as mi
import numpy as np

parser = argparse.ArgumentParser()
parser.add_argument("--variant", default="scalar_rgb")
parser.add_argument("--batches", type=int, default=8)
parser.add_argument("--spp", type=int, default=256)
args = parser.parse_args()

mi.set_variant(args.variant)
scene = mi.load_file(os.path.join(os.path.dirname(__file__), "cornell_spheres.xml"), spp=args.spp)
means = []
for seed in range(args.batches):
    image = np.array(mi.render(scene, spp=args.spp, seed=seed))[..., :3]
    means.append(image.reshape(-1, 3).mean(axis=0))
means = np.array(means)
mean = means.mean(axis=0)
stderr = means.std(axis=0, ddof=1) / np.sqrt(len(means))
print(json.dumps({
    "renderer": f"mitsuba {mi.__version__} {args.variant}",
    "width": 256,
    "height": 256,
    "spp": args.spp * args.batches,
    "image_mean": [round(float(c), 6) for c in mean],
    "standard_error": [float(f"{c:.2g}") for c in stderr],
}))
