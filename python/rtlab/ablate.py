"""rtlab-ablate: run an experiment config, time every variant, diff every
image against its reference, write the results and print the table.

    python3 -m rtlab.ablate experiments/hw2-bvh.toml [--out DIR] [--dask ADDRESS]

Each scene x variant is a cell: load the scene, build the variant's
structure (timed), one warm-up render, then `repetitions` timed renders in
the same process. With --dask the cells run on a Dask cluster instead; the
results are the same but for the timings.
"""
import argparse
import csv
import json
import os
import platform
import statistics
import subprocess
import sys
from pathlib import Path

from . import compare, config as cfg
from .errors import RtlabError
from .scene import Scene, accelerators, build_info, version
from .table import long_markdown, markdown


def run_cell(scene_path, settings, repetitions):
    """One scene x variant, every camera. Returns a list of per-camera dicts
    (image as uint8 bytes). A plain function of plain values, so a Dask
    worker can run it."""
    out = []
    with Scene.load(scene_path) as scene:
        build_ms = scene.commit(**settings)
        for cam in scene.cameras:
            scene.render(cam.index, **settings)  # warm-up
            times, img = [], None
            for _ in range(repetitions):
                img = compare.to_bytes(scene.render(cam.index, **settings))
                times.append(scene.last_render_ms)
            # One more render with the counters on, untimed, for the statistics.
            scene.render(cam.index, stats=True, **settings)
            out.append({"camera": cam.image_name, "build_ms": build_ms, "render_ms": times,
                        "shape": list(img.shape), "pixels": img.tobytes(), "stats": scene.stats()})
    return out


def local_runner(jobs):
    return [run_cell(*job) for job in jobs]


def dask_runner(address):
    def run(jobs):
        from distributed import Client
        client = address if hasattr(address, "submit") else Client(address)
        futures = [client.submit(run_cell, *job, pure=False) for job in jobs]
        return client.gather(futures)
    return run


def _pixels(cell):
    import numpy as np
    return np.frombuffer(cell["pixels"], dtype=np.uint8).reshape(cell["shape"])


def _gate(conf, variant, metrics, reference):
    if reference == "course":
        return metrics["mae"] <= 1.0 and metrics["pct_off"] <= 1.0
    return metrics["identical"] or metrics["pct_off"] <= conf.variant(variant).gate_pct


def run(conf, runner=local_runner, course_override=None, image_dir=None, log=print):
    """Runs every cell and returns the result rows (no images)."""
    built = accelerators()
    for v in [v for v in conf.variants if v.optional and v.settings.get("accel") not in built]:
        log(f"{conf.name}: skipping variant {v.name}: accelerator {v.settings.get('accel')} is not built in")
        conf.variants.remove(v)
    scenes = cfg.scene_list(conf, course_override, log)
    jobs = [(str(path), v.settings, conf.repetitions) for _, path, _ in scenes for v in conf.variants]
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
                if image_dir:
                    d = Path(image_dir) / v.name
                    d.mkdir(parents=True, exist_ok=True)
                    compare.write_image(d / name, img)
                rows.append({"scene": scene_label, "variant": v.name, "settings": v.settings,
                             "build_ms": cell["build_ms"], "render_ms": cell["render_ms"],
                             "render_ms_median": statistics.median(cell["render_ms"]), "mae": m["mae"],
                             "pct_off": m["pct_off"], "psnr": m["psnr"], "identical_to_reference": m["identical"],
                             "gate_ok": _gate(conf, v.name, m, reference), "stats": cell["stats"]})
                log(f"  {scene_label:32s} {v.name:14s} build {cell['build_ms']:8.1f} ms  render "
                    f"{statistics.median(cell['render_ms']):8.1f} ms  MAE {m['mae']:.3f}"
                    f"{'' if rows[-1]['gate_ok'] else '  DIFFERS FROM REFERENCE'}")
    return rows


def machine():
    cpu = platform.processor()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next((line.split(":", 1)[1].strip() for line in f if line.startswith("model name")), cpu)
    except OSError:
        pass
    root = Path(__file__).resolve().parent.parent.parent
    try:
        rev = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True,
                             timeout=10).stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        rev = "unknown"
    return {"host": platform.node(), "system": platform.platform(), "cpu": cpu, "cpus": os.cpu_count(),
            "rtlab": version(), "build": build_info(), "git_revision": rev, "python": platform.python_version()}


def write_results(out_dir, conf, rows, table):
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    meta = machine()
    with open(out_dir / "results.json", "w") as f:
        json.dump({"experiment": conf.name, "title": conf.title, "config": str(conf.path), "machine": meta,
                   "repetitions": conf.repetitions, "reference": conf.reference, "baseline": conf.baseline,
                   "rows": rows}, f, indent=1, default=str)
    fields = ["scene", "variant", "settings", "threads", "build_ms", "render_ms_median", "render_ms_min",
              "render_ms_max", "mae", "pct_off", "psnr", "gate_ok", "git_revision", "cpu", "build"]
    with open(out_dir / "results.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow({"scene": r["scene"], "variant": r["variant"], "settings": json.dumps(r["settings"]),
                        "threads": r["settings"].get("threads", meta["cpus"]), "build_ms": f"{r['build_ms']:.3f}",
                        "render_ms_median": f"{r['render_ms_median']:.3f}", "render_ms_min": f"{min(r['render_ms']):.3f}",
                        "render_ms_max": f"{max(r['render_ms']):.3f}", "mae": f"{r['mae']:.4f}",
                        "pct_off": f"{r['pct_off']:.4f}", "psnr": f"{r['psnr']:.3f}", "gate_ok": r["gate_ok"],
                        "git_revision": meta["git_revision"], "cpu": meta["cpu"], "build": meta["build"]})
    (out_dir / "table.md").write_text(table)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="rtlab-ablate", description=__doc__.splitlines()[0])
    ap.add_argument("config", type=Path)
    ap.add_argument("--out", type=Path, help="results folder (default build/ablations/NAME)")
    ap.add_argument("--repetitions", type=int, help="override the config's timed runs per cell")
    ap.add_argument("--course-scenes", help="folder of the course scenes (default $RTLAB_COURSE_SCENES)")
    ap.add_argument("--dask", metavar="ADDRESS", help="run the cells on the Dask scheduler at ADDRESS")
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args(argv)
    try:
        conf = cfg.load(args.config)
        if args.repetitions:
            conf.repetitions = args.repetitions
        out = args.out or Path(__file__).resolve().parent.parent.parent / "build" / "ablations" / conf.name
        runner = dask_runner(args.dask) if args.dask else local_runner
        rows = run(conf, runner, args.course_scenes, out / "images", log=(lambda *a: None) if args.quiet else print)
    except (cfg.ConfigError, RtlabError, OSError, ValueError) as e:
        print(f"rtlab-ablate: {e}", file=sys.stderr)
        return 1
    table = (long_markdown if conf.layout == "long" else markdown)(rows, [v.name for v in conf.variants], conf.baseline,
                                                                   conf.reference, conf.columns, conf.own_reference)
    write_results(out, conf, rows, table)
    print(f"\n## {conf.title or conf.name}\n\n{table}\nresults: {out}/results.csv, results.json, table.md")
    return 0 if all(r["gate_ok"] for r in rows) else 2


if __name__ == "__main__":
    sys.exit(main())
