"""rtlab.converge: how fast each sampler's error falls with the samples.

    python3 -m rtlab.converge SCENE.json [--samplers stratified,independent,halton,sobol]
                              [--max-spp N] [--factor F] [--accel NAME] [--threads N] [--camera C] [--out DIR]

For each sampler, renders the camera at 1, 4, 16, ... samples a pixel, up
to four times its own NumSamples (or --max-spp), and measures each
render's time and its RMSE (radiance, 0-255 units, clamped to 255 as the
PNG is) against a converged image of rtlab's own: the scene at F times its
own samples (default 16) with the stratified sampler and another seed,
made once and cached under build/converged/. Its own error is about the
RMSE of the stratified render at the scene's samples over sqrt(F), which
the table states, so that an error near it is the floor, not the
sampler. Where the course's reference image is found (ref/ beside the
scene), each render's MAE against it is printed too (8-bit, truncated as
the PNG). The slope of log RMSE against log samples is fitted per sampler:
-0.5 for independent samples, steeper where stratification pays.
"""
import argparse
import csv
import hashlib
import math
import sys
from pathlib import Path

import numpy as np

from . import compare
from .errors import RtlabError
from .scene import Scene

ROOT = Path(__file__).resolve().parent.parent.parent
SAMPLERS = ("stratified", "independent", "halton", "sobol")
CONVERGED_SEED = 1000003


def sample_counts(own, most):
    """1, 4, 16, ... up to `most` (which ends the list even when it is not a power of 4)."""
    counts, n = [], 1
    while n < most:
        counts.append(n)
        n *= 4
    return counts + [most]


def _clamped(img):
    return np.clip(np.asarray(img, dtype=np.float64), 0.0, 255.0)


def rmse(a, b):
    return float(np.sqrt(np.mean((_clamped(a) - _clamped(b)) ** 2)))


def slope(counts, errors):
    """Least-squares slope of log error against log samples (nan if fewer than 2 points)."""
    pts = [(math.log(n), math.log(e)) for n, e in zip(counts, errors) if e > 0]
    if len(pts) < 2:
        return float("nan")
    x, y = np.array(pts).T
    return float(np.polyfit(x, y, 1)[0])


def converged(scene, path, camera, spp, settings, cache_dir):
    """The scene at spp samples (stratified, another seed), cached by the
    scene file's contents, the camera and the samples."""
    digest = hashlib.sha256(Path(path).read_bytes()).hexdigest()[:16]
    f = Path(cache_dir) / f"{Path(path).stem}-{digest}-cam{camera}-spp{spp}.npy"
    if f.exists():
        return np.load(f)
    img = np.array(scene.render(camera, **settings, spp=str(spp), seed=str(CONVERGED_SEED), sampler="stratified"))
    f.parent.mkdir(parents=True, exist_ok=True)
    np.save(f, img)
    return img


def run(path, samplers=SAMPLERS, max_spp=None, factor=16, camera=0, settings=None, cache_dir=None, log=print):
    """Rows {sampler, spp, render_ms, rmse, mae_ref} and the summary
    {sampler: slope}, with the converged image's estimated own RMSE."""
    settings = dict(settings or {})
    cache_dir = cache_dir or ROOT / "build" / "converged"
    with Scene.load(path) as scene:
        cam = scene.cameras[camera]
        own = cam.samples
        ref_path = Path(path).parent / "ref" / cam.image_name
        ref = compare.read_image(ref_path) if ref_path.exists() else None
        truth = converged(scene, path, camera, own * factor, settings, cache_dir)
        counts = sample_counts(own, max_spp or 4 * own)
        rows, slopes = [], {}
        for name in samplers:
            errors = []
            for n in counts:
                img = scene.render(camera, **settings, spp=str(n), sampler=name)
                e = rmse(img, truth)
                errors.append(e)
                mae = float(np.abs(compare.to_bytes(img).astype(float) - ref).mean()) if ref is not None else None
                rows.append({"sampler": name, "spp": n, "render_ms": scene.last_render_ms, "rmse": e, "mae_ref": mae})
                log(f"  {name:12s} {n:6d} spp  {scene.last_render_ms:9.1f} ms  RMSE {e:8.4f}"
                    + (f"  MAE to the reference {mae:.3f}" if mae is not None else ""))
            slopes[name] = slope(counts, errors)
        own_rmse = rmse(scene.render(camera, **settings, spp=str(own), sampler="stratified"), truth)
    return rows, slopes, {"own_spp": own, "converged_spp": own * factor,
                          "converged_rmse_estimate": own_rmse / math.sqrt(factor)}


def markdown(rows, slopes, info):
    counts = sorted({r["spp"] for r in rows})
    head = "| sampler | " + " | ".join(f"{n} spp" for n in counts) + " | slope |"
    lines = [head, "|---|" + "---:|" * (len(counts) + 1)]
    for name, s in slopes.items():
        cells = {r["spp"]: r for r in rows if r["sampler"] == name}
        lines.append(f"| {name} | " + " | ".join(f"{cells[n]['rmse']:.3f} ({cells[n]['render_ms']:.0f} ms)"
                                                for n in counts) + f" | {s:.2f} |")
    lines.append("")
    lines.append(f"RMSE (0-255) against rtlab's own image at {info['converged_spp']} samples, whose own RMSE is "
                 f"about {info['converged_rmse_estimate']:.3f}; render ms in brackets; slope of log RMSE against "
                 f"log samples. The scene's own NumSamples: {info['own_spp']}.")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="rtlab.converge", description=__doc__.splitlines()[0])
    ap.add_argument("scene", type=Path)
    ap.add_argument("--samplers", default=",".join(SAMPLERS))
    ap.add_argument("--max-spp", type=int, help="the largest sample count (default 4 x NumSamples)")
    ap.add_argument("--factor", type=int, default=16, help="the converged image's samples over the scene's")
    ap.add_argument("--accel", default="auto")
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--camera", type=int, default=0)
    ap.add_argument("--out", type=Path, help="folder for results.csv and table.md")
    args = ap.parse_args(argv)
    if args.factor < 1 or (args.max_spp is not None and args.max_spp < 1):
        print("rtlab.converge: --factor and --max-spp must be at least 1", file=sys.stderr)
        return 1
    try:
        rows, slopes, info = run(args.scene, args.samplers.split(","), args.max_spp, args.factor, args.camera,
                                 {"accel": args.accel, "threads": str(args.threads)})
    except (RtlabError, OSError) as e:
        print(f"rtlab.converge: {e}", file=sys.stderr)
        return 1
    table = markdown(rows, slopes, info)
    print(f"\n## {args.scene.stem}: convergence\n\n{table}")
    if args.out:
        args.out.mkdir(parents=True, exist_ok=True)
        with open(args.out / "results.csv", "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=["sampler", "spp", "render_ms", "rmse", "mae_ref"])
            w.writeheader()
            w.writerows(rows)
        (args.out / "table.md").write_text(table + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
