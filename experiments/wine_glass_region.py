#!/usr/bin/python3
"""The wine glass's dark base (issue 31 item 2), measured: the region of
rows 328-452, columns 288-512 of ramazan_tokay/wine_glass_scene.json
rendered alone (rtl_render_region) under variants of the scene and the
settings, each against the course reference's same pixels: the mean
signed difference, the MAE, and the 4x4 blocks off by more than 8.

    PYTHONPATH=python /usr/bin/python3 experiments/wine_glass_region.py [--spp 225]

docs/scene-format.md ("The wine glass") has the table this printed."""
import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import rtlab
from rtlab import compare

ROOT = Path(__file__).resolve().parents[1]
HW3 = ROOT.parent / "shared" / "scenes" / "course" / "hw3"
SCENE = HW3 / "ramazan_tokay" / "wine_glass_scene.json"
REF = HW3 / "ref" / "ramazan_tokay" / "wine_glass.png"
X0, Y0, X1, Y1 = 288, 328, 512, 452


def depth(n):
    return lambda s: s.__setitem__("MaxRecursionDepth", str(n))


def epsilon(e):
    return lambda s: s.__setitem__("ShadowRayEpsilon", e)


def no_absorption(s):
    s["Materials"]["Material"][2]["AbsorptionCoefficient"] = "0 0 0"


VARIANTS = [("as given", None, {}), ("MaxRecursionDepth 5", depth(5), {}), ("MaxRecursionDepth 7", depth(7), {}),
            ("MaxRecursionDepth 8", depth(8), {}), ("MaxRecursionDepth 12", depth(12), {}),
            ("offset scaled", None, {"offset": "scaled"}), ("no absorption", no_absorption, {}),
            ("ShadowRayEpsilon 1e-4", epsilon("1e-4"), {}), ("ShadowRayEpsilon 1e-2", epsilon("1e-2"), {})]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--spp", type=int, default=225)
    args = ap.parse_args(argv)
    if not SCENE.exists():
        print(f"{SCENE}: absent", file=sys.stderr)
        return 1
    ref = compare.read_image(REF)[Y0:Y1, X0:X1].astype(np.float64)
    with tempfile.TemporaryDirectory() as tmp:
        for name, edit, settings in VARIANTS:
            scene = json.loads(SCENE.read_text())
            if edit:
                edit(scene["Scene"])
            path = Path(tmp) / "scene.json"
            path.write_text(json.dumps(scene))
            t = time.time()
            with rtlab.Scene.load(path) as s:
                img = compare.to_bytes(s.render_region(X0, Y0, X1, Y1, spp=args.spp, seed=1, **settings))
            d = img.astype(np.float64) - ref
            blocks = d.reshape(d.shape[0] // 4, 4, d.shape[1] // 4, 4, 3).mean(axis=(1, 3))
            off = int((np.abs(blocks) > compare.OFF_BY).any(axis=2).sum())
            print(f"| {name} | {d.mean():+.2f} | {np.abs(d).mean():.2f} | {off} | {time.time() - t:.1f} s |", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
