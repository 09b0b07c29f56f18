"""rtlab-ablate: run an experiment config, time every variant, diff every
image against its reference, write the results and print the table.

    python3 -m rtlab.ablate experiments/hw2-bvh.toml [--out DIR] [--dask ADDRESS]

Each scene x variant is a cell: load the scene, build the variant's
structure (timed), one warm-up render, then `repetitions` timed renders in
the same process. With --dask the cells run on a Dask cluster instead; the
results are the same but for the timings.

A config with kind = "cheapest" searches, per scene, the fastest setting
of the knobs that trade accuracy for speed whose images stay within the
config's tolerance of the reference (python/rtlab/cheapest.py).

A config with kind = "convergence" renders each variant (a sampler, an
adaptive target) at 1, 4, 16, ... samples against a converged image of
rtlab's own (python/rtlab/converge.py).

A config with kind = "frames" measures sequences instead (an animation's
frames): each sequence x variant is rendered in one run, each scene loaded
as the next of the one before, and frame by frame alone, both timed whole;
every frame must be byte-identical to its scene rendered alone.
"""
import argparse
import csv
import json
import statistics
import sys
import time
from pathlib import Path

from . import cheapest, compare, config as cfg, converge
from .errors import RtlabError
from .results import machine
from .scene import Scene, accelerators, sequence
from .table import cheapest_markdown, frames_markdown, long_markdown, markdown


def sampled(cam, settings):
    """Whether a camera's image is an average of random samples."""
    spp = settings.get("spp", "scene")
    return (cam.samples if spp == "scene" else int(spp)) > 1


def run_cell(scene_path, settings, repetitions, noise=False):
    """One scene x variant, every camera. Returns a list of per-camera dicts
    (image as uint8 bytes). A plain function of plain values, so a Dask
    worker can run it. With noise, a sampled camera is rendered once more
    with the next seed (pixels2), for the noise gate: that render, with the
    counters on, gives the statistics, and a sampled render, long enough
    to warm itself, gets no warm-up."""
    out = []
    with Scene.load(scene_path) as scene:
        build_ms = scene.commit(**settings)
        for cam in scene.cameras:
            gated = noise and sampled(cam, settings)
            if not gated:
                scene.render(cam.index, **settings)  # warm-up
            times, img, nonfinite = [], None, 0
            for _ in range(repetitions):
                raw = scene.render(cam.index, **settings)
                img, nonfinite = compare.to_bytes(raw), max(nonfinite, raw.nonfinite)
                times.append(scene.last_render_ms)
            cell = {"camera": cam.image_name, "build_ms": build_ms, "render_ms": times, "shape": list(img.shape),
                    "pixels": img.tobytes(), "nonfinite": nonfinite}
            if gated:
                seed2 = str(int(settings.get("seed", 1)) + 1)
                cell["pixels2"] = compare.to_bytes(scene.render(cam.index, **{**settings, "seed": seed2,
                                                                              "stats": True})).tobytes()
            else:
                # One more render with the counters on, untimed, for the statistics.
                scene.render(cam.index, stats=True, **settings)
            out.append({**cell, "stats": scene.stats()})
    return out


def _frames_in_one_run(paths, settings):
    """Every frame's images, each scene loaded as the next of the one
    before, and what was reused; frames = the sequence's length unless the
    variant sets it, as `rtlab a.json b.json ...` does."""
    settings = {"frames": len(paths), **settings}
    images, reused, saved, builds = [], 0, 0.0, []
    trees = dict.fromkeys(TREE_STATS, 0)
    for scene in sequence(paths):
        scene.commit(**settings)
        builds.append(0.0 if scene.reused else scene.layout_ms + scene.build_ms)
        if not scene.reused:
            stats = scene.stats()
            for k in trees:
                trees[k] += int(stats.get(f"accel.trees_{k}", 0))
        images.append(compare.images(scene, settings))
        reused += scene.reused
        saved += scene.reused_ms
    return images, reused, saved, builds, trees


# What a sequence's frames kept of the frame before's mesh trees (rebuild changed, refit).
TREE_STATS = ("kept", "rebuilt", "refitted")


def _frames_alone(paths, settings):
    images = []
    for path in paths:
        with Scene.load(path) as scene:
            scene.commit(**settings)
            images.append(compare.images(scene, settings))
    return images


def run_frames_cell(paths, settings, repetitions):
    """One sequence x variant: `repetitions` times the whole sequence in one
    run, then frame by frame alone, each timed whole (wall ms, in this
    process: parse, layout, build, render). The last repetition's frames
    are compared with their alone renders. Plain values in and out."""
    with Scene.load(paths[0]) as warm:  # the PLY files into the page cache
        warm.commit(**settings)
    one_ms, alone_ms = [], []
    for _ in range(repetitions):
        t0 = time.perf_counter()
        seq, reused, saved, builds, trees = _frames_in_one_run(paths, settings)
        t1 = time.perf_counter()
        alone = _frames_alone(paths, settings)
        t2 = time.perf_counter()
        one_ms.append((t1 - t0) * 1e3)
        alone_ms.append((t2 - t1) * 1e3)
    frames = [[compare.diff(a, b) for a, b in zip(x, y)] for x, y in zip(seq, alone)]
    diffs = [d for frame in frames for d in frame]
    identical = sum(all(d["identical"] for d in frame) for frame in frames)
    later = builds[1:] or builds
    return {"frames": len(paths), "sequence_ms": one_ms, "alone_ms": alone_ms, "reused": reused, "saved_ms": saved,
            "build_ms": builds[0], "later_build_ms": statistics.median(later),
            **{f"trees_{k}": v for k, v in trees.items()}, "identical_frames": identical, "mae": max(d["mae"] for d in diffs),
            "pct_off": max(d["pct_off"] for d in diffs), "psnr": min(d["psnr"] for d in diffs)}


def local_runner(jobs):
    return [fn(*args) for fn, *args in jobs]


def dask_runner(address):
    def run(jobs):
        from distributed import Client
        client = address if hasattr(address, "submit") else Client(address)
        futures = [client.submit(fn, *args, pure=False) for fn, *args in jobs]
        return client.gather(futures)
    return run


def _pixels(cell, key="pixels"):
    import numpy as np
    return np.frombuffer(cell[key], dtype=np.uint8).reshape(cell["shape"])


def _gate(conf, variant, metrics, reference):
    if "passed" in metrics:  # the noise gate of a sampled image
        return metrics["passed"]
    if reference == "course":
        return metrics["mae"] <= 1.0 and metrics["pct_off"] <= 1.0
    return metrics["identical"] or metrics["pct_off"] <= conf.variant(variant).gate_pct


def run_frames(conf, runner, log):
    """The rows of a frames experiment: a sequence x variant each."""
    sequences = cfg.sequence_list(conf, log)
    jobs = [(run_frames_cell, [str(p) for p in paths], v.settings, conf.repetitions)
            for _, paths in sequences for v in conf.variants]
    log(f"{conf.name}: {len(sequences)} sequence(s) x {len(conf.variants)} variant(s), {conf.repetitions} timed "
        f"run(s) each way")
    cells = iter(runner(jobs))
    rows = []
    for label, paths in sequences:
        for v in conf.variants:
            c = next(cells)
            one, alone = statistics.median(c["sequence_ms"]), statistics.median(c["alone_ms"])
            rows.append({"scene": label, "variant": v.name, "settings": v.settings, **c,
                         "saved_pct": 100 * (1 - one / alone) if alone > 0 else 0.0,
                         "identical_to_reference": c["identical_frames"] == c["frames"],
                         "gate_ok": c["identical_frames"] == c["frames"]})
            log(f"  {label:32s} {v.name:14s} {c['frames']} frames: one run {one:8.1f} ms, alone {alone:8.1f} ms, "
                f"{c['identical_frames']} identical" + ("" if rows[-1]["gate_ok"] else "  FRAMES DIFFER"))
    return rows


def run_cheapest_cell(scene_path, base, repetitions, tolerance, ref_dir, mode="auto", knobs=None):
    """One scene's cheapest search (plain values in and out, for Dask)."""
    chosen, default, rows, reference = cheapest.search(scene_path, base, cfg.parse_tolerance(tolerance), repetitions,
                                                       mode, ref_dir=ref_dir, knobs=knobs or None,
                                                       log=lambda *a: None)
    return {"chosen": chosen, "default": default, "rows": rows, "reference": reference}


def run_cheapest(conf, runner, course_override, log):
    """The rows of a cheapest experiment: a scene each, its cheapest
    setting within tolerance, with every setting tried under "tried"."""
    scenes = cfg.scene_list(conf, course_override, log)
    base = conf.variants[0].settings
    jobs = [(run_cheapest_cell, str(path), base, conf.repetitions, conf.tolerance,
             str(ref) if ref is not None else None, conf.search, conf.knobs) for _, path, ref in scenes]
    log(f"{conf.name}: the cheapest setting of {len(scenes)} scene(s) within {conf.tolerance}")
    rows = []
    for (label, _, _), c in zip(scenes, runner(jobs)):
        best, d = c["chosen"], c["default"]
        r = best or d
        ms, dms = cheapest.timed_ms(r), cheapest.timed_ms(d)
        rows.append({"scene": label, "variant": best["label"] if best else "none within tolerance",
                     "settings": r["settings"], "build_ms": r["build_ms"], "render_ms": r["render_ms"],
                     "render_ms_median": ms, "default_ms": dms, "mae": r["mae"], "pct_off": r["px8"],
                     "psnr": r["psnr"], "gate_ok": best is not None, "reference": c["reference"],
                     "tried": c["rows"], "stats": {}})
        log(f"  {label:32s} {rows[-1]['variant']:40s} {ms:8.1f} ms (defaults {dms:.1f})  "
            f"MAE {r['mae']:.3f}  px8 {r['px8']:.3f} %")
    return rows


def run(conf, runner=local_runner, course_override=None, image_dir=None, log=print):
    """Runs every cell and returns the result rows (no images)."""
    built = accelerators()
    for v in [v for v in conf.variants if v.optional and v.settings.get("accel") not in built]:
        log(f"{conf.name}: skipping variant {v.name}: accelerator {v.settings.get('accel')} is not built in")
        conf.variants.remove(v)
    if conf.kind == "frames":
        return run_frames(conf, runner, log)
    if conf.kind == "cheapest":
        return run_cheapest(conf, runner, course_override, log)
    if conf.kind == "convergence":
        return converge.run_experiment(conf, runner, course_override, log)
    scenes = cfg.scene_list(conf, course_override, log)
    jobs = [(run_cell, str(path), v.settings, conf.repetitions, conf.reference_for(ref is not None) == "course")
            for _, path, ref in scenes for v in conf.variants]
    log(f"{conf.name}: {len(scenes)} scene(s) x {len(conf.variants)} variant(s), {conf.repetitions} timed run(s) each")
    cells = iter(runner(jobs))
    rows = []
    for label, path, ref_dir in scenes:
        results = {v.name: next(cells) for v in conf.variants}
        for i, first in enumerate(results[conf.variants[0].name]):
            name = first["camera"]
            scene_label = label if len(results[conf.variants[0].name]) == 1 else f"{label}/{name}"
            reference = conf.reference_for(ref_dir is not None)
            if reference == "course":
                ref = compare.read_image(ref_dir / name)
            else:
                ref = _pixels(results[reference[8:]][i])
            for v in conf.variants:
                cell = results[v.name][i]
                img = _pixels(cell)
                m = compare.diff(img, ref)
                if "pixels2" in cell:
                    m.update(compare.noise_gate(img, _pixels(cell, "pixels2"), ref))
                if image_dir:
                    d = Path(image_dir) / v.name
                    d.mkdir(parents=True, exist_ok=True)
                    compare.write_image(d / name, img)
                rows.append({"scene": scene_label, "variant": v.name, "settings": v.settings, "image": name,
                             "reference_image": str(ref_dir / name) if reference == "course" else None,
                             "build_ms": cell["build_ms"], "render_ms": cell["render_ms"],
                             "render_ms_median": statistics.median(cell["render_ms"]), "mae": m["mae"],
                             "pct_off": m["pct_off"], "psnr": m["psnr"], "identical_to_reference": m["identical"],
                             "nonfinite": cell["nonfinite"],
                             "gate_ok": _gate(conf, v.name, m, reference) and not cell["nonfinite"],
                             "stats": cell["stats"],
                             **{k: m[k] for k in ("noise", "bias", "blocks_pct") if k in m}})
                noise = f" (seeds apart {m['noise']:.3f}, bias {m['bias']:+.3f})" if "noise" in m else ""
                nan_note = f"  {cell['nonfinite']} NaN/Inf SAMPLES" if cell["nonfinite"] else ""
                log(f"  {scene_label:32s} {v.name:14s} build {cell['build_ms']:8.1f} ms  render "
                    f"{statistics.median(cell['render_ms']):8.1f} ms  MAE {m['mae']:.3f}{noise}"
                    f"{nan_note}"
                    f"{'' if rows[-1]['gate_ok'] else '  DIFFERS FROM REFERENCE'}")
    return rows


def write_results(out_dir, conf, rows, table):
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    meta = machine()
    with open(out_dir / "results.json", "w") as f:
        json.dump({"experiment": conf.name, "title": conf.title, "config": str(conf.path), "machine": meta,
                   "repetitions": conf.repetitions, "reference": conf.reference, "baseline": conf.baseline,
                   "kind": conf.kind, "tolerance": conf.tolerance if conf.kind == "cheapest" else None,
                   "rows": rows}, f, indent=1, default=str)
    if conf.kind == "cheapest":
        with open(out_dir / "results.csv", "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=cheapest.CSV_FIELDS)
            w.writeheader()
            for r in rows:
                w.writerows(cheapest.csv_rows(r["scene"], r["tried"], {"label": r["variant"]} if r["gate_ok"] else None, meta))
        (out_dir / "table.md").write_text(table)
        return
    if conf.kind == "convergence":
        with open(out_dir / "results.csv", "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=converge.CSV_FIELDS + ["git_revision", "cpu", "build"],
                               extrasaction="ignore")
            w.writeheader()
            w.writerows({**r, "git_revision": meta["git_revision"], "cpu": meta["cpu"], "build": meta["build"]}
                        for r in rows)
        (out_dir / "table.md").write_text(table)
        return
    # Times as median, min and max of their list; the frames kind times
    # whole sequences both ways instead of renders.
    timed = ["sequence_ms", "alone_ms"] if conf.kind == "frames" else ["render_ms"]
    counts = (["frames", "reused", "later_build_ms", *(f"trees_{k}" for k in TREE_STATS), "identical_frames",
               "saved_pct"] if conf.kind == "frames" else [])
    # The noise gate's numbers, where a sampled image was judged by it.
    noise = [k for k in ("noise", "bias", "blocks_pct") if any(k in r for r in rows)]
    # NaN or infinite samples, where the kind renders images.
    noise += ["nonfinite"] if any("nonfinite" in r for r in rows) else []
    fields = ["scene", "variant", "settings", "threads", "build_ms", *counts,
              *(f"{t}_{s}" for t in timed for s in ("median", "min", "max")), "mae", "pct_off", "psnr", *noise,
              "gate_ok", "git_revision", "cpu", "build"]
    with open(out_dir / "results.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            row = {"scene": r["scene"], "variant": r["variant"], "settings": json.dumps(r["settings"]),
                   "threads": r["settings"].get("threads", meta["cpus"]), "build_ms": f"{r['build_ms']:.3f}",
                   "mae": f"{r['mae']:.4f}", "pct_off": f"{r['pct_off']:.4f}", "psnr": f"{r['psnr']:.3f}",
                   "gate_ok": r["gate_ok"], "git_revision": meta["git_revision"], "cpu": meta["cpu"],
                   "build": meta["build"], **{c: round(r[c], 2) for c in counts},
                   **{k: f"{r[k]:.4f}" if k != "nonfinite" else r[k] for k in noise if k in r}}
            for t in timed:
                row.update({f"{t}_median": f"{statistics.median(r[t]):.3f}", f"{t}_min": f"{min(r[t]):.3f}",
                            f"{t}_max": f"{max(r[t]):.3f}"})
            w.writerow(row)
    (out_dir / "table.md").write_text(table)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="rtlab-ablate", description=__doc__.splitlines()[0])
    ap.add_argument("config", type=Path)
    ap.add_argument("--out", type=Path, help="results folder (default build/ablations/NAME)")
    ap.add_argument("--repetitions", type=int, help="override the config's timed runs per cell")
    ap.add_argument("--tolerance", help="kind cheapest: override the config's tolerance (mae=M,px8=P)")
    ap.add_argument("--course-scenes", help="folder of the course scenes (default $RTLAB_COURSE_SCENES)")
    ap.add_argument("--dask", metavar="ADDRESS", help="run the cells on the Dask scheduler at ADDRESS")
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args(argv)
    try:
        conf = cfg.load(args.config)
        if args.repetitions:
            conf.repetitions = args.repetitions
        if args.tolerance:
            cfg.parse_tolerance(args.tolerance)
            conf.tolerance = args.tolerance
        out = args.out or Path(__file__).resolve().parent.parent.parent / "build" / "ablations" / conf.name
        runner = dask_runner(args.dask) if args.dask else local_runner
        rows = run(conf, runner, args.course_scenes, out / "images", log=(lambda *a: None) if args.quiet else print)
    except (cfg.ConfigError, RtlabError, OSError, ValueError) as e:
        print(f"rtlab-ablate: {e}", file=sys.stderr)
        return 1
    if conf.kind == "frames":
        table = frames_markdown(rows, [v.name for v in conf.variants], conf.repetitions)
    elif conf.kind == "cheapest":
        table = cheapest_markdown(rows, conf.tolerance, conf.variants[0].settings)
    elif conf.kind == "convergence":
        table = converge.experiment_markdown(rows)
    else:
        table = (long_markdown if conf.layout == "long" else markdown)(rows, [v.name for v in conf.variants],
                                                                       conf.baseline, conf.reference, conf.columns,
                                                                       conf.own_reference)
    write_results(out, conf, rows, table)
    print(f"\n## {conf.title or conf.name}\n\n{table}\nresults: {out}/results.csv, results.json, table.md")
    return 0 if all(r["gate_ok"] for r in rows) else 2


if __name__ == "__main__":
    sys.exit(main())
