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

A config with kind = "stability" renders the adversarial scenes of
experiments/stability with each variant's method (python/rtlab/stability.py).

Each kind is a module of its own (images.py, frames.py, cheapest.py,
converge.py, stability.py) with a KIND of one protocol (kind.py: run, markdown, CSV
fields and rows); this file reads the config, dispatches and writes.
"""
import argparse
import csv
import json
import sys
from pathlib import Path

from . import cheapest, config as cfg, converge, frames, images, stability
from .errors import RtlabError
from .results import machine
from .scene import accelerators

KINDS = {k.name: k for k in (images.KIND, frames.KIND, cheapest.KIND, converge.KIND, stability.KIND)}


def local_runner(jobs):
    return [fn(*args) for fn, *args in jobs]


def dask_runner(address):
    def run(jobs):
        from distributed import Client
        client = address if hasattr(address, "submit") else Client(address)
        futures = [client.submit(fn, *args, pure=False) for fn, *args in jobs]
        return client.gather(futures)
    return run


def run(conf, runner=local_runner, course_override=None, image_dir=None, log=print):
    """Runs every cell and returns the result rows (no images)."""
    built = accelerators()
    for v in [v for v in conf.variants if v.optional and v.settings.get("accel") not in built]:
        log(f"{conf.name}: skipping variant {v.name}: accelerator {v.settings.get('accel')} is not built in")
        conf.variants.remove(v)
    return KINDS[conf.kind].run(conf, runner, course_override, image_dir, log)


def write_results(out_dir, conf, rows, table):
    """results.json (every kind's rows as they are), results.csv (the
    kind's columns) and table.md into out_dir."""
    kind = KINDS[conf.kind]
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    meta = machine()
    with open(out_dir / "results.json", "w") as f:
        json.dump({"experiment": conf.name, "title": conf.title, "config": str(conf.path), "machine": meta,
                   "repetitions": conf.repetitions, "reference": conf.reference, "baseline": conf.baseline,
                   "kind": conf.kind, "tolerance": conf.tolerance if conf.kind == "cheapest" else None,
                   "rows": rows}, f, indent=1, default=str)
    with open(out_dir / "results.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=kind.csv_fields(conf, rows))
        w.writeheader()
        w.writerows(kind.csv_rows(conf, rows, meta))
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
    table = KINDS[conf.kind].markdown(conf, rows)
    write_results(out, conf, rows, table)
    print(f"\n## {conf.title or conf.name}\n\n{table}\nresults: {out}/results.csv, results.json, table.md")
    return 0 if all(r["gate_ok"] for r in rows) else 2


if __name__ == "__main__":
    sys.exit(main())
