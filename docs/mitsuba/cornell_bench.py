"""Times Mitsuba 3 on its built-in Cornell box with the settings of
`candela bench trace scenes/cornell_box.ron --spp 32` (which reproduces `mi.cornell_box()`):
256x256, box pixel filter, independent sampler, `path` with unbounded depth and Russian roulette
from depth 5 (Mitsuba's default), and prints the same JSON fields, so both can be compared side by
side on one machine.

    python3 -m venv /tmp/mitsuba && /tmp/mitsuba/bin/pip install mitsuba==3.9.1 numpy
    /tmp/mitsuba/bin/python docs/mitsuba/cornell_bench.py --variant scalar_rgb --threads 1
    # The vectorised CPU variant JIT-compiles with LLVM >= 16 (Debian: apt-get install libllvm19):
    DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM-19.so \
        /tmp/mitsuba/bin/python docs/mitsuba/cornell_bench.py --variant llvm_ad_rgb --threads 1

The scene is loaded once and rendered `--runs` times with the same seed; the fastest run is
reported. With the same seed every llvm_ad_rgb run after the first reuses the compiled kernel, so
the fastest run is trace time alone, as Candela's figure is (its BVH build is not timed either).
The image mean is printed to show the scene is the same one (the converged mean is about
[0.2444, 0.1414, 0.0600]; at 32 spp expect agreement to ~1%).
"""
import argparse
import json
import time

import drjit as dr
import mitsuba as mi
import numpy as np

parser = argparse.ArgumentParser()
parser.add_argument("--variant", default="scalar_rgb")
parser.add_argument("--threads", type=int, default=1)
parser.add_argument("--spp", type=int, default=32)
parser.add_argument("--runs", type=int, default=3)
args = parser.parse_args()

mi.set_variant(args.variant)
dr.set_thread_count(args.threads)
scene_dict = mi.cornell_box()
film = scene_dict["sensor"]["film"]
film["width"], film["height"] = 256, 256
film["rfilter"] = {"type": "box"}
scene_dict["sensor"]["sampler"] = {"type": "independent", "sample_count": args.spp}
scene_dict["integrator"] = {"type": "path", "max_depth": -1}
scene = mi.load_dict(scene_dict)

fastest = float("inf")
for _ in range(max(args.runs, 1)):
    start = time.perf_counter()
    image = mi.render(scene, spp=args.spp, seed=0)
    dr.eval(image)
    dr.sync_thread()
    fastest = min(fastest, time.perf_counter() - start)

mean = np.array(image)[..., :3].reshape(-1, 3).mean(axis=0)
print(json.dumps({
    "renderer": f"mitsuba {mi.__version__} {args.variant}",
    "width": 256,
    "height": 256,
    "spp": args.spp,
    "threads": args.threads,
    "runs": args.runs,
    "trace_ms": fastest * 1e3,
    "samples_per_s": 256 * 256 * args.spp / fastest,
    "image_mean": [round(float(c), 6) for c in mean],
}))
