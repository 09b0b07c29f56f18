#!/usr/bin/env python3
"""The path tracer's knobs against noise and time (homework 6): our lamps
scene (a small LightSphere and a large LightMesh panel over a glossy and a
diffuse sphere) and our Cornell box (a mirror and a glass sphere), each
rendered with bounce rays alone, light samples alone (NEE), MIS by the
balance and the power heuristic, MIS without Russian roulette, with
roulette from the first bounce (MinRecursionDepth 0), and with the first
hit split four ways, at 1 to 64 samples a pixel; each image's error
against a converged render against its render time, and the cheapest
setting of each scene within a tolerance.

    /usr/bin/python3 experiments/path_estimators.py [--out docs/img/path-estimators.png] [--csv FILE]
                                                     [--repetitions 3] [--tolerance 0.02] [--reference-spp 4096]

The reference is MIS (balance) at --reference-spp samples a pixel: every
estimator converges to the same image (tests/python/test_path.py holds
them to each other and to the white furnace). Error is the relative MSE
of linear radiance (tradeoff.rel_mse). Each render is timed as rtlab
reports it (tracing only), the median of --repetitions after a warm-up,
at the machine's threads. Prints a markdown table per scene and each
scene's cheapest setting within the tolerance; writes the chart (error
against time, log-log, one panel per scene, one line per setting).
"""
import argparse
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "python"))
sys.path.insert(0, str(ROOT / "experiments"))
import pathtraced as pt  # noqa: E402
import rtlab  # noqa: E402
from tradeoff import chart, rel_mse, timed, write_csv  # noqa: E402

BASE = {"bsdf_sampling": "importance", "nee": "on", "mis": "balance", "roulette": "on"}
SETTINGS = {
    "bounce rays": {"nee": "off"},
    "light samples": {"mis": "off"},
    "mis balance": {},
    "mis power": {"mis": "power"},
    "mis, no roulette": {"roulette": "off"},
    "mis, roulette from 0": {"min_depth": "0"},
    "mis, split 4": {"splitting": "4"},
}
SPP = (1, 2, 4, 8, 16, 32, 64)
SCENES = {"lamps": lambda: pt.lamps(res=(160, 100), spp=1), "cornell": lambda: pt.cornell(res=(100, 100), spp=1)}


def measure(repetitions, reference_spp):
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, make in SCENES.items():
            path = pt.write_scene(Path(tmp) / f"{name}.json", make())
            with rtlab.Scene.load(str(path)) as scene:
                ref = np.array(scene.render(spp=str(reference_spp), **BASE), np.float64)
                for label, change in SETTINGS.items():
                    for spp in SPP:
                        # splitting's 4 rays a sample: a quarter of the samples for its time
                        img, ms = timed(scene, dict(BASE, spp=str(spp), **change), repetitions)
                        rows.append({"scene": name, "setting": label, "spp": spp, "ms": ms,
                                     "relmse": rel_mse(img, ref)})
    return rows


def cheapest(rows, scene, tolerance):
    ok = [r for r in rows if r["scene"] == scene and r["relmse"] <= tolerance]
    return min(ok, key=lambda r: r["ms"]) if ok else None


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "img" / "path-estimators.png")
    ap.add_argument("--csv", type=Path)
    ap.add_argument("--repetitions", type=int, default=3)
    ap.add_argument("--tolerance", type=float, default=0.02, help="relative MSE the cheapest must meet")
    ap.add_argument("--reference-spp", type=int, default=4096)
    args = ap.parse_args(argv)
    rows = measure(args.repetitions, args.reference_spp)
    for name in SCENES:
        print(f"\n{name}:\n\n| setting | spp | ms | relMSE |\n|---|---:|---:|---:|")
        for r in rows:
            if r["scene"] == name:
                print(f"| {r['setting']} | {r['spp']} | {r['ms']:.1f} | {r['relmse']:.4f} |")
        c = cheapest(rows, name, args.tolerance)
        print(f"\ncheapest within relMSE {args.tolerance}: "
              + (f"{c['setting']} at {c['spp']} spp, {c['ms']:.1f} ms, relMSE {c['relmse']:.4f}" if c else "none"))
    if args.csv:
        write_csv(rows, args.csv)
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(SCENES), figsize=(13, 5))
    for ax, name in zip(axes, SCENES):
        chart([r for r in rows if r["scene"] == name], "setting", list(SETTINGS), "relmse",
              f"relative MSE against MIS at {args.reference_spp} spp", f"{name}: the path tracer's knobs (labels: spp)",
              None, ax=ax)
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"chart: {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
