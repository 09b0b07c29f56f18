#!/usr/bin/env python3
"""The environment-sampling experiment (homework 5): spheres on a floor
under a sky whose sun is 2000 times brighter than the rest of it
(experiments/hdr.py env), lit with the environment sampled cosine,
uniform or by importance (the image's luminance) at 1 to 64 samples a
pixel; each image's error against a converged render against its render
time, and the cheapest setting of each sampler within a tolerance.

    /usr/bin/python3 experiments/env_sampling.py [--out docs/img/env-sampling.png] [--csv FILE]
                                                  [--repetitions 3] [--tolerance 0.05]

The reference is importance sampling at 2048 samples a pixel (every
sampler converges to the same image: tests/python/test_hdr.py holds each
to the white furnace). Error is the relative mean squared error of the
linear radiance, mean((x - ref)^2 / (ref^2 + 0.01)) with radiance in the
EXR's units, as rendering papers report it: unlike 8-bit errors it is not
hidden by clamping where the sun makes radiance far brighter than white.
Each render is timed as rtlab reports it (tracing only), the median of
--repetitions after a warm-up, at the machine's threads. Prints a
markdown table and each sampler's cheapest setting within the tolerance;
writes the chart (error against time, log-log, one line per sampler).
"""
import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "python"))
sys.path.insert(0, str(ROOT / "experiments"))
import hdr  # noqa: E402
import rtlab  # noqa: E402
from tradeoff import chart, rel_mse, timed, write_csv  # noqa: E402

SAMPLERS = ("cosine", "uniform", "importance")
SPP = (1, 2, 4, 8, 16, 32, 64)
REFERENCE_SPP = 2048
RES = (160, 100)


def measure(repetitions, reference_spp=REFERENCE_SPP):
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        path = hdr.env(Path(tmp), "cosine", 1, res=RES)
        with rtlab.Scene.load(str(path)) as scene:
            ref = np.array(scene.render(spp=str(reference_spp), env_sampler="importance"), np.float64)
            for sampler in SAMPLERS:
                for spp in SPP:
                    img, ms = timed(scene, {"spp": str(spp), "env_sampler": sampler}, repetitions)
                    rows.append({"sampler": sampler, "spp": spp, "ms": ms, "relmse": rel_mse(img, ref)})
    return rows


def cheapest(rows, tolerance):
    """Each sampler's fastest row within the tolerance (None: none is)."""
    out = {}
    for s in SAMPLERS:
        ok = [r for r in rows if r["sampler"] == s and r["relmse"] <= tolerance]
        out[s] = min(ok, key=lambda r: r["ms"]) if ok else None
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "img" / "env-sampling.png")
    ap.add_argument("--csv", type=Path)
    ap.add_argument("--repetitions", type=int, default=3)
    ap.add_argument("--tolerance", type=float, default=0.05, help="relative MSE the cheapest must meet")
    ap.add_argument("--reference-spp", type=int, default=REFERENCE_SPP)
    args = ap.parse_args(argv)
    rows = measure(args.repetitions, args.reference_spp)
    print("| sampler | spp | ms | relMSE |\n|---|---:|---:|---:|")
    for r in rows:
        print(f"| {r['sampler']} | {r['spp']} | {r['ms']:.1f} | {r['relmse']:.4f} |")
    print(f"\ncheapest within relMSE {args.tolerance}:")
    for s, r in cheapest(rows, args.tolerance).items():
        print(f"  {s}: " + (f"{r['spp']} spp, {r['ms']:.1f} ms, relMSE {r['relmse']:.4f}" if r else "none of these"))
    if args.csv:
        write_csv(rows, args.csv)
    chart(rows, "sampler", SAMPLERS, "relmse", f"relative MSE against {args.reference_spp} samples",
          "A sky with a small sun: each environment sampler (labels: spp)", args.out)
    print(f"chart: {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
