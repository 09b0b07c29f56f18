"""rtlab.converge: how fast each sampler's error falls with the samples.

    python3 -m rtlab.converge SCENE.json [--samplers stratified,independent,halton,sobol]
                              [--max-spp N] [--factor F] [--accel NAME] [--threads N] [--camera C] [--out DIR]
    python3 -m rtlab.converge SCENE.json --adaptive [--samplers S (default sobol)] [--cap 4] [--adaptive-min 16]
                              [--factor F]

The second form finds the time adaptive sampling needs to reach the error
uniform sampling has at the scene's own count (adaptive_at_equal_error).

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
    """1, 4, 16, ... below `most`, the scene's own count, and `most`."""
    counts, n = [], 1
    while n < most:
        counts.append(n)
        n *= 4
    return sorted(set(counts + [min(own, most), most]))


def rmse(a, b):
    return compare.errors(a, b)["rmse"]


def mae(a, b):
    return compare.errors(a, b)["mae"]


def slope(counts, errors):
    """Least-squares slope of log error against log samples (nan if fewer than 2 points)."""
    pts = [(math.log(n), math.log(e)) for n, e in zip(counts, errors) if e > 0]
    if len(pts) < 2:
        return float("nan")
    x, y = np.array(pts).T
    return float(np.polyfit(x, y, 1)[0])


def converged(scene, path, camera, spp, settings, cache_dir):
    """The scene at spp samples (stratified, another seed), cached by the
    scene file's contents, the camera, the samples and the settings that
    change the image."""
    shown = {k: v for k, v in sorted(settings.items()) if k not in ("accel", "threads", "sampler", "seed")}
    digest = hashlib.sha256(Path(path).read_bytes() + repr(shown).encode()).hexdigest()[:16]
    f = Path(cache_dir) / f"{Path(path).stem}-{digest}-cam{camera}-spp{spp}.npy"
    if f.exists():
        return np.load(f)
    img = np.array(scene.render(camera, **{**settings, "adaptive": "0"}, spp=str(spp), seed=str(CONVERGED_SEED),
                                sampler="stratified"))
    f.parent.mkdir(parents=True, exist_ok=True)
    np.save(f, img)
    return img


def run_scene(path, variants, max_spp=None, factor=16, camera=0, base=None, cache_dir=None, repetitions=1,
              ref_dir=None, beyond=4.0, log=print):
    """Every variant ({name: settings}, e.g. a sampler each) at each sample
    count. Rows {variant, spp, render_ms, rmse, mae_ref, mean_spp} and the
    scene's info: its own samples, the converged image's, that image's
    estimated own RMSE, and the reference's RMSE from it (the floor). Plain
    values in and out, so a Dask worker can run it."""
    base = dict(base or {})
    cache_dir = cache_dir or ROOT / "build" / "converged"
    with Scene.load(path) as scene:
        cam = scene.cameras[camera]
        own = cam.samples
        ref_path = compare.course_reference(path, cam.image_name, ref_dir)
        ref = compare.read_image(ref_path) if ref_path else None
        truth = converged(scene, path, camera, own * factor, base, cache_dir)
        counts = sample_counts(own, max_spp or max(1, round(beyond * own)))
        rows = []
        for name, settings in variants.items():
            for n in counts:
                times = []
                for _ in range(max(1, repetitions)):
                    img = scene.render(camera, **{**base, **settings}, spp=str(n))
                    times.append(img.render_ms)
                e = rmse(img, truth)
                mae = compare.errors(compare.to_bytes(img), ref)["mae"] if ref is not None else None
                mean_spp = float(img.samples.mean()) if img.samples is not None else 1.0
                rows.append({"variant": name, "spp": n, "render_ms": float(np.median(times)), "rmse": e,
                             "mae_ref": mae, "mean_spp": mean_spp})
                log(f"  {name:12s} {n:6d} spp  {rows[-1]['render_ms']:9.1f} ms  RMSE {e:8.4f}"
                    + (f"  mean spp {mean_spp:.1f}" if mean_spp != n else "")
                    + (f"  MAE to the reference {mae:.3f}" if mae is not None else ""))
        own_rmse = rmse(scene.render(camera, **base, spp=str(own), sampler="stratified", adaptive="0"), truth)
    # The reference is 8-bit and truncated: its values + 0.5 estimate the
    # radiance (what is left of the 8 bits is 1/sqrt(12) = 0.29 RMS).
    floor = rmse(ref.astype(np.float64) + 0.5, truth) if ref is not None else None
    return rows, {"own_spp": own, "converged_spp": own * factor,
                  "converged_rmse_estimate": own_rmse / math.sqrt(factor), "reference_rmse": floor}


def slopes_of(rows):
    """{variant: fitted slope of log RMSE against log samples}."""
    out = {}
    for name in dict.fromkeys(r["variant"] for r in rows):
        mine = [r for r in rows if r["variant"] == name]
        out[name] = slope([r["spp"] for r in mine], [r["rmse"] for r in mine])
    return out


def run(path, samplers=SAMPLERS, max_spp=None, factor=16, camera=0, settings=None, cache_dir=None, log=print):
    """The command's run: a variant per sampler. Rows (with "sampler"), the
    slopes {sampler: slope} and the scene's info."""
    rows, info = run_scene(path, {name: {"sampler": name} for name in samplers}, max_spp, factor, camera, settings,
                           cache_dir, log=log)
    for r in rows:
        r["sampler"] = r["variant"]
    return rows, slopes_of(rows), info


def scene_cell(scene_path, variants, max_spp, factor, repetitions, ref_dir, beyond=4.0):
    """One scene of a convergence experiment (plain values, for Dask)."""
    rows, info = run_scene(scene_path, variants, max_spp or None, factor, 0, None, None, repetitions, ref_dir,
                           beyond, log=lambda *a: None)
    return {"rows": rows, "info": info}


def run_experiment(conf, runner, course_override=None, log=print):
    """The rows of a kind = "convergence" config: a row per scene, variant
    and sample count, with the scene's info (the converged image's noise
    and the reference's floor) on each."""
    from . import config as cfg
    scenes = cfg.scene_list(conf, course_override, log)
    variants = {v.name: v.settings for v in conf.variants}
    log(f"{conf.name}: {len(scenes)} scene(s) x {len(variants)} variant(s), converged at {conf.factor} x NumSamples")
    jobs = [(scene_cell, str(path), variants, conf.max_spp, conf.factor, conf.repetitions,
             str(ref) if ref is not None else None, conf.beyond) for _, path, ref in scenes]
    out = []
    for (label, _, _), cell in zip(scenes, runner(jobs)):
        slopes = slopes_of(cell["rows"])
        for r in cell["rows"]:
            out.append({"scene": label, **r, "slope": slopes[r["variant"]], **cell["info"], "gate_ok": True})
            log(f"  {label:32s} {r['variant']:14s} {r['spp']:6d} spp {r['render_ms']:9.1f} ms  RMSE {r['rmse']:.4f}")
    return out


CSV_FIELDS = ["scene", "variant", "spp", "mean_spp", "render_ms", "rmse", "mae_ref", "slope", "own_spp",
              "converged_spp", "converged_rmse_estimate", "reference_rmse"]


def experiment_markdown(rows):
    """A row per scene and variant: the slope, the error and time at the
    scene's own samples and at the most, and the floors."""
    lines = ["| scene | variant | slope | RMSE at own spp | ms at own spp | RMSE at most spp | ms at most spp "
             "| converged's own RMSE | reference's RMSE |", "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    for scene in dict.fromkeys(r["scene"] for r in rows):
        mine = [r for r in rows if r["scene"] == scene]
        for name in dict.fromkeys(r["variant"] for r in mine):
            v = [r for r in mine if r["variant"] == name]
            # The scene's own count, or the largest below it measured.
            own = max((r for r in v if r["spp"] <= r["own_spp"]), key=lambda r: r["spp"])
            most = max(v, key=lambda r: r["spp"])
            ref = f"{own['reference_rmse']:.3f}" if own["reference_rmse"] is not None else "-"
            lines.append(f"| {scene} | {name} | {own['slope']:.2f} | {own['rmse']:.3f} | {own['render_ms']:.0f} | "
                         f"{most['rmse']:.3f} ({most['spp']}) | {most['render_ms']:.0f} | "
                         f"{own['converged_rmse_estimate']:.3f} | {ref} |")
    lines += ["", "RMSE (0-255, clamped) against rtlab's own image at factor x NumSamples (stratified, another seed), "
              "whose own RMSE is estimated as the stratified render's at NumSamples over sqrt(factor); the "
              "reference's RMSE is the course image's (8-bit + 0.5) from it; slope: log RMSE against log samples."]
    return "\n".join(lines) + "\n"


class Convergence:
    """kind = "convergence": each variant (a sampler, an adaptive target)
    at 1, 4, 16, ... samples against a converged image of rtlab's own."""
    name = "convergence"

    def run(self, conf, runner, course_override, image_dir, log):
        return run_experiment(conf, runner, course_override, log)

    def markdown(self, conf, rows):
        return experiment_markdown(rows)

    def csv_fields(self, conf, rows):
        return CSV_FIELDS + ["git_revision", "cpu", "build"]

    def csv_rows(self, conf, rows, meta):
        return [{**{k: r.get(k) for k in CSV_FIELDS}, "git_revision": meta["git_revision"], "cpu": meta["cpu"],
                 "build": meta["build"]} for r in rows]


KIND = Convergence()


def adaptive_at_equal_error(path, sampler="sobol", cap=4, adaptive_min=16, factor=16, camera=0, settings=None,
                            cache_dir=None, steps=4, log=print):
    """The time adaptive sampling needs to reach the error of uniform
    sampling at the scene's own count (the default sampler, stratified):
    adaptive with `sampler`, at most cap x NumSamples a pixel, its target
    searched (from 4 x uniform's RMSE, doubled or halved, then bisected
    `steps` times on a log scale) for the largest whose RMSE and MAE
    against the converged image are both at most uniform's: RMSE alone,
    ruled by a few noisy pixels, would let the flat rest stay noisier.
    Returns {uniform_ms, uniform_rmse, uniform_mae, target, adaptive_ms,
    adaptive_rmse, adaptive_mae, mean_spp, tried: [(target, ms, rmse, mae,
    mean spp)]}, the adaptive fields None when no target reached it."""
    settings = dict(settings or {})
    cache_dir = cache_dir or ROOT / "build" / "converged"
    with Scene.load(path) as scene:
        own = scene.cameras[camera].samples
        truth = converged(scene, path, camera, own * factor, settings, cache_dir)
        img = scene.render(camera, **settings, spp=str(own), sampler="stratified", adaptive="0")
        out = {"uniform_ms": img.render_ms, "uniform_rmse": rmse(img, truth), "uniform_mae": mae(img, truth),
               "own_spp": own, "cap_spp": cap * own, "sampler": sampler, "tried": []}
        log(f"  uniform, {own} spp (stratified): {img.render_ms:9.1f} ms  RMSE {out['uniform_rmse']:.4f}  "
            f"MAE {out['uniform_mae']:.4f}")

        def trial(target):
            a = scene.render(camera, **settings, spp=str(cap * own), sampler=sampler, adaptive=f"{target:.6g}",
                             adaptive_min=str(min(adaptive_min, cap * own)))
            t = (target, a.render_ms, rmse(a, truth), mae(a, truth), float(a.samples.mean()))
            out["tried"].append(t)
            log(f"  adaptive {target:8.4g}: {t[1]:9.1f} ms  RMSE {t[2]:.4f}  MAE {t[3]:.4f}  mean spp {t[4]:.1f}")
            return t[2] <= out["uniform_rmse"] and t[3] <= out["uniform_mae"]

        target = max(4 * out["uniform_rmse"], 1e-3)
        good, bad = (target, None) if trial(target) else (None, target)
        for _ in range(8):
            if good is not None and bad is not None:
                break
            if good is None:
                target = bad / 2
                good, bad = (target, bad) if trial(target) else (None, target)
            else:
                target = good * 2
                good, bad = (good, target) if not trial(target) else (target, None)
        for _ in range(steps if good is not None and bad is not None else 0):
            mid = math.sqrt(good * bad)
            good, bad = (mid, bad) if trial(mid) else (good, mid)
    best = next((t for t in out["tried"] if good is not None and t[0] == good), None)
    out.update({"target": best[0] if best else None, "adaptive_ms": best[1] if best else None,
                "adaptive_rmse": best[2] if best else None, "adaptive_mae": best[3] if best else None,
                "mean_spp": best[4] if best else None})
    return out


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
    ap.add_argument("--adaptive", action="store_true",
                    help="instead: the time adaptive sampling (the first of --samplers, at most --cap x "
                         "NumSamples) needs to reach uniform sampling's error at NumSamples")
    ap.add_argument("--cap", type=int, default=4, help="--adaptive: the sample cap over NumSamples (default 4)")
    ap.add_argument("--adaptive-min", type=int, default=16, help="--adaptive: samples before the first test")
    args = ap.parse_args(argv)
    if args.factor < 1 or (args.max_spp is not None and args.max_spp < 1):
        print("rtlab.converge: --factor and --max-spp must be at least 1", file=sys.stderr)
        return 1
    if args.adaptive:
        return _main_adaptive(args)
    try:
        rows, slopes, info = run(args.scene, args.samplers.split(","), args.max_spp, args.factor, args.camera,
                                 {"accel": args.accel, "threads": str(args.threads)})
        if info["reference_rmse"] is not None:
            print(f"the course reference's RMSE from the converged image: {info['reference_rmse']:.3f}")
    except (RtlabError, OSError) as e:
        print(f"rtlab.converge: {e}", file=sys.stderr)
        return 1
    table = markdown(rows, slopes, info)
    print(f"\n## {args.scene.stem}: convergence\n\n{table}")
    if args.out:
        args.out.mkdir(parents=True, exist_ok=True)
        with open(args.out / "results.csv", "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=["sampler", "spp", "mean_spp", "render_ms", "rmse", "mae_ref"],
                               extrasaction="ignore")
            w.writeheader()
            w.writerows(rows)
        (args.out / "table.md").write_text(table + "\n")
    return 0


def _main_adaptive(args):
    try:
        # Adaptive rounds double the samples: sobol's prefixes are then nets.
        sampler = args.samplers.split(",")[0] if args.samplers != ",".join(SAMPLERS) else "sobol"
        r = adaptive_at_equal_error(args.scene, sampler, args.cap, args.adaptive_min, args.factor,
                                    args.camera, {"accel": args.accel, "threads": str(args.threads)})
    except (RtlabError, OSError) as e:
        print(f"rtlab.converge: {e}", file=sys.stderr)
        return 1
    print(f"\n## {args.scene.stem}: adaptive ({r['sampler']}, at most {r['cap_spp']} spp) against uniform "
          f"({r['own_spp']} spp, stratified)\n")
    if r["target"] is None:
        print(f"no target tried reached uniform's RMSE {r['uniform_rmse']:.4f} in {r['uniform_ms']:.0f} ms")
        return 2
    print(f"uniform: {r['uniform_ms']:.0f} ms, RMSE {r['uniform_rmse']:.4f}, MAE {r['uniform_mae']:.4f}; adaptive "
          f"{r['target']:.4g}: {r['adaptive_ms']:.0f} ms, RMSE {r['adaptive_rmse']:.4f}, MAE {r['adaptive_mae']:.4f}, "
          f"mean {r['mean_spp']:.1f} spp: {r['adaptive_ms'] / r['uniform_ms']:.2f} x uniform's time")
    return 0


if __name__ == "__main__":
    sys.exit(main())
