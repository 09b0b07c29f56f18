"""rtlab.cheapest: the fastest settings whose images still match a scene's
reference, and the table of what was tried.

    python3 -m rtlab.cheapest SCENE.json [--tolerance mae=0.5,px8=0.2] [--search auto|greedy|exhaustive]
                              [--reference DIR] [--knobs K,...] [--repetitions N] [--accel NAME] [--threads N]
                              [--out DIR]

The knobs are the settings that change the image for speed: scale,
max_depth, cull, fast_math, tri_test, offset, precision, and where the
scene samples (NumSamples above 1) spp (the powers of two below its own
count, down to a sixteenth of it), sampler, adaptive (a target; the count stays the cap),
with area lights, light_samples, with image textures texture_filter
(every image nearest, bilinear or trilinear instead of as the scene says),
with environment lights env_sampler (cosine, uniform or importance
instead of each one's Sampler), and where a camera path-traces the path
tracer's nee, mis, roulette, min_depth and splitting (each camera's
RendererParams, MinRecursionDepth and SplittingFactor otherwise). Each evaluation renders every
camera `repetitions` times (after a warm-up) and compares it with the
reference: the course's image (ref/ beside the scene, or --reference DIR),
else the scene rendered at the defaults. A setting is within tolerance
when, over every camera, its MAE (0-255) and its % of pixels off by more
than 8 (px8) are at most the tolerance's (images as their PNG files show
them: tone-mapped where the camera has a Tonemap).

The search is exhaustive when the combinations are few (at most
--exhaustive-limit), else greedy: knob by knob, the fastest value within
tolerance replaces the current one only if it is faster by more than
--margin (so that timing noise does not pick a setting the scene does not
need), in passes until one changes nothing. Either way the winner is then
pruned (a knob goes back to its default when the setting without it is
within tolerance and within the margin of its time) and confirmed: timed
again against the defaults, in turn, five times each; unless it is faster
by the margin, the defaults are the answer.
"""
import argparse
import itertools
import json
import statistics
import sys
from pathlib import Path

from . import compare
from .config import KNOBS, parse_tolerance, scene_list
from .errors import RtlabError
from .results import machine
from .scene import Scene
from .table import cheapest_markdown

DEFAULTS = {"scale": "1", "max_depth": "scene", "cull": "none", "fast_math": "off", "tri_test": "mt",
            "offset": "fixed", "precision": "float", "spp": "scene", "sampler": "stratified", "adaptive": "0",
            "light_samples": "1", "texture_filter": "scene", "env_sampler": "scene", "nee": "scene", "mis": "scene",
            "roulette": "scene", "min_depth": "scene", "splitting": "scene"}
assert tuple(DEFAULTS) == KNOBS


def knob_values(scene):
    """Each knob's values, its default first, in the order the greedy
    search tries them (the largest savings first). The sampling knobs
    only where the scene samples (a camera's NumSamples above 1), and
    light samples only where it has area lights: elsewhere they change
    nothing."""
    depth = scene.max_recursion_depth
    own = max(c.samples for c in scene.cameras)
    # Powers of two below the scene's count, down to a sixteenth of it:
    # where the low-discrepancy samplers' points are whole nets.
    fewer, n = [], 1
    while n < own:
        if 16 * n >= own:
            fewer.insert(0, str(n))
        n *= 2
    sampled = own > 1
    traced = any(c.path_tracing for c in scene.cameras)
    return {"scale": ["1", "0.75", "0.5", "0.25"],
            "max_depth": ["scene"] + [str(d) for d in range(depth - 1, -1, -1)],
            "cull": ["none", "primary", "all"],
            "fast_math": ["off", "on"],
            "tri_test": ["mt", "watertight"],
            "offset": ["fixed", "scaled"],
            "precision": ["float", "double"],
            "spp": ["scene"] + (fewer if sampled else []),
            "sampler": ["stratified"] + (["sobol", "halton", "independent"] if sampled else []),
            "adaptive": ["0"] + (["4", "2", "1", "0.5"] if sampled else []),
            "light_samples": ["1"] + (["2", "4"] if sampled and scene.area_light_count else []),
            "texture_filter": ["scene"] + (["nearest", "bilinear", "trilinear"] if scene.image_texture_count else []),
            "env_sampler": ["scene"] + (["cosine", "uniform", "importance"]
                                        if scene.light_count("SphericalDirectionalLight") else []),
            # The path tracer's estimators, where a camera path-traces.
            "nee": ["scene"] + (["on", "off"] if traced else []),
            "mis": ["scene"] + (["balance", "power", "off"] if traced else []),
            "roulette": ["scene"] + (["on", "off"] if traced else []),
            "min_depth": ["scene"] + ([str(d) for d in range(0, min(depth, 4))] if traced else []),
            "splitting": ["scene"] + (["2", "4"] if traced else [])}


def timed_ms(row):
    """A row's render ms: as timed again against the defaults where the
    search confirmed it (Search.confirm), else as the search measured it."""
    return row.get("confirmed_ms", row["ms"])


def key(knobs):
    return tuple(sorted(knobs.items()))


def label(knobs):
    """The knobs that differ from their defaults, e.g. "scale=0.5 max_depth=2"; "defaults" when none."""
    changed = [f"{k}={v}" for k, v in knobs.items() if DEFAULTS.get(k) != v]
    return " ".join(changed) or "defaults"


class Search:
    """The evaluations of one scene under fixed base settings (accel, threads)."""

    def __init__(self, scene_path, base, repetitions, tolerance, ref_dir=None, knobs=None, log=print):
        self.base, self.reps, self.tol, self.log = dict(base), repetitions, tolerance, log
        self.scene = Scene.load(scene_path)
        self.values = knob_values(self.scene)
        unknown = set(knobs or ()) - set(self.values)
        if unknown:
            self.scene.close()
            raise RtlabError(1, f"knobs: '{sorted(unknown)[0]}' is not one of: {', '.join(self.values)}")
        if knobs:
            self.values = {k: v for k, v in self.values.items() if k in knobs}
        self.tried, self.refused = {}, {}
        refs = [compare.course_reference(scene_path, c.image_name, ref_dir) for c in self.scene.cameras]
        if all(refs):
            self.reference = "course"
            self.refs = [compare.read_image(r) for r in refs]
        else:
            self.reference = "defaults"
            self.refs = self._images(dict(DEFAULTS))

    def close(self):
        self.scene.close()

    def _settings(self, knobs):
        return {**self.base, **{k: v for k, v in knobs.items() if DEFAULTS.get(k) != v}}

    def _images(self, knobs):
        return compare.images(self.scene, self._settings(knobs))

    def evaluate(self, knobs):
        """{"knobs", "ms" (median of the per-repetition totals over the
        cameras), "render_ms", "build_ms", "mae", "px8", "psnr", "within"};
        each setting is measured once."""
        k = key(knobs)
        if k in self.tried or k in self.refused:
            return self.tried.get(k)
        st = self._settings(knobs)
        try:
            build_ms = self.scene.commit(**st)
        except RtlabError as e:  # e.g. precision double with a structure of float kernels
            self.refused[k] = str(e)
            self.log(f"  {label(knobs):48s} refused: {e}")
            return None
        images = self._images(knobs)  # also the warm-up
        totals = [self._repetition(st) for _ in range(self.reps)]
        diffs = [compare.diff(a, b) for a, b in zip(images, self.refs)]
        r = {"knobs": dict(knobs), "label": label(knobs), "settings": st, "ms": statistics.median(totals),
             "render_ms": totals, "build_ms": build_ms, "mae": max(d["mae"] for d in diffs),
             "px8": max(d["pct_off"] for d in diffs), "psnr": min(d["psnr"] for d in diffs)}
        r["within"] = r["mae"] <= self.tol["mae"] and r["px8"] <= self.tol["px8"]
        self.tried[k] = r
        self.log(f"  {r['label']:48s} {r['ms']:9.1f} ms  MAE {r['mae']:.3f}  px8 {r['px8']:.3f} %"
                 f"{'' if r['within'] else '  (beyond tolerance)'}")
        return r

    def greedy(self, margin):
        """Knob by knob from the defaults, in passes until one changes nothing."""
        best = self.evaluate(dict(DEFAULTS))
        for _ in range(4):
            changed = False
            for knob, values in self.values.items():
                for v in values:
                    if v == best["knobs"][knob]:
                        continue
                    r = self.evaluate({**best["knobs"], knob: v})
                    if r is not None and r["within"] and (not best["within"] or r["ms"] < best["ms"] * (1 - margin)):
                        best, changed = r, True
            if not changed:
                break

    def exhaustive(self):
        names = list(self.values)
        for combo in itertools.product(*(self.values[n] for n in names)):
            self.evaluate({**DEFAULTS, **dict(zip(names, combo))})

    def prune(self, best, margin):
        """best with every knob it does not need put back to its default:
        one whose default is within tolerance and within margin of best's
        time (timing noise, not the knob, made it look faster)."""
        changed = True
        while best is not None and changed:
            changed = False
            for knob, value in best["knobs"].items():
                if value == DEFAULTS[knob]:
                    continue
                r = self.evaluate({**best["knobs"], knob: DEFAULTS[knob]})
                if r is not None and r["within"] and r["ms"] <= best["ms"] * (1 + margin):
                    best, changed = r, True
                    break
        return best

    def _repetition(self, st):
        """One repetition's render ms over the cameras, settings committed."""
        total = 0.0
        for c in self.scene.cameras:
            self.scene.render(c.index, **st)
            total += self.scene.last_render_ms
        return total

    def _once(self, knobs):
        """A repetition of knobs' setting, committed first (confirm switches
        between two settings)."""
        st = self._settings(knobs)
        self.scene.commit(**st)
        return self._repetition(st)

    def confirm(self, chosen, margin, rounds=5):
        """The chosen setting timed again against the defaults, in turn,
        `rounds` times each, so that neither has the first, cold
        measurement of the search (which made the defaults look slow); the
        defaults' row instead when chosen is not faster by the margin.
        Both rows get "confirmed_ms"."""
        default = self.tried[key(DEFAULTS)]
        if chosen is None or chosen is default:
            return chosen
        times = {id(default): [], id(chosen): []}
        for _ in range(rounds):
            for r in (default, chosen):
                times[id(r)].append(self._once(r["knobs"]))
        default["confirmed_ms"] = statistics.median(times[id(default)])
        chosen["confirmed_ms"] = statistics.median(times[id(chosen)])
        self.log(f"  confirmed: {chosen['label']} {chosen['confirmed_ms']:.1f} ms against the defaults' "
                 f"{default['confirmed_ms']:.1f} ms")
        if default["within"] and chosen["confirmed_ms"] >= default["confirmed_ms"] * (1 - margin):
            return default
        return chosen

    def best(self, margin):
        """The fastest setting within tolerance; among those within margin
        of it, the one that changes the fewest knobs (the simplest model)."""
        within = [r for r in self.tried.values() if r["within"]]
        if not within:
            return None
        fastest = min(r["ms"] for r in within)
        near = [r for r in within if r["ms"] <= fastest * (1 + margin)]
        return min(near, key=lambda r: (len(r["label"].split()) if r["label"] != "defaults" else 0, r["ms"]))

    def combinations(self):
        n = 1
        for values in self.values.values():
            n *= len(values)
        return n


def search(scene_path, base=None, tolerance=None, repetitions=3, mode="auto", exhaustive_limit=64, margin=0.03,
           ref_dir=None, knobs=None, log=print):
    """Runs the search on one scene over the knobs named (default all);
    returns (the chosen row or None, the defaults' row, every row tried,
    fastest first, and the reference used: "course" or "defaults")."""
    s = Search(scene_path, base or {}, repetitions, tolerance or parse_tolerance("mae=0.5,px8=0.2"), ref_dir, knobs,
               log)
    try:
        exhaustive = mode == "exhaustive" or (mode == "auto" and s.combinations() <= exhaustive_limit)
        log(f"{scene_path}: {'exhaustive' if exhaustive else 'greedy'} search over {s.combinations()} combinations, "
            f"against the {'course reference' if s.reference == 'course' else 'render at the defaults'}")
        s.exhaustive() if exhaustive else s.greedy(margin)
        chosen = s.confirm(s.prune(s.best(margin), margin), margin)
        default = s.tried[key(DEFAULTS)]
        return chosen, default, sorted(s.tried.values(), key=lambda r: r["ms"]), s.reference
    finally:
        s.close()


def markdown(rows, chosen, default, tolerance, reference):
    lines = ["| setting | ms | speed-up | MAE | px8 % | within |", "|---|---:|---:|---:|---:|---|"]
    for r in rows:
        mark = " **← cheapest**" if chosen is not None and r["label"] == chosen["label"] else ""
        speed = f"{default['ms'] / r['ms']:.2f}×" if r["ms"] > 0 else "—"
        lines.append(f"| {r['label']}{mark} | {r['ms']:.1f} | {speed} | {r['mae']:.3f} | {r['px8']:.3f} | "
                     f"{'yes' if r['within'] else 'no'} |")
    ref = "the course's reference image" if reference == "course" else "the render at the defaults"
    lines += ["", f"Render ms: median of the per-repetition totals over the scene's cameras. Error against {ref}, "
                  f"the worst camera: MAE (0–255), % of pixels off by more than 8. Tolerance: MAE ≤ "
                  f"{tolerance['mae']:g}, px8 ≤ {tolerance['px8']:g} %."]
    return "\n".join(lines) + "\n"


CSV_FIELDS = ["scene", "variant", "settings", "threads", "build_ms", "render_ms_median", "render_ms_min",
              "render_ms_max", "mae", "pct_off", "psnr", "gate_ok", "chosen", "git_revision", "cpu", "build"]


def csv_rows(scene, rows, chosen, meta):
    """results.csv rows, one per setting tried, as the ablations write
    them (gate_ok: within tolerance; chosen: the cheapest)."""
    return [{"scene": scene, "variant": r["label"], "settings": json.dumps(r["settings"]),
             "threads": r["settings"].get("threads", meta["cpus"]), "build_ms": f"{r['build_ms']:.3f}",
             "render_ms_median": f"{r['ms']:.3f}", "render_ms_min": f"{min(r['render_ms']):.3f}",
             "render_ms_max": f"{max(r['render_ms']):.3f}", "mae": f"{r['mae']:.4f}", "pct_off": f"{r['px8']:.4f}",
             "psnr": f"{r['psnr']:.3f}", "gate_ok": r["within"],
             "chosen": chosen is not None and r["label"] == chosen["label"], "git_revision": meta["git_revision"],
             "cpu": meta["cpu"], "build": meta["build"]} for r in rows]


def run_cell(scene_path, base, repetitions, tolerance, ref_dir, mode="auto", knobs=None):
    """One scene's cheapest search (plain values in and out, for Dask)."""
    chosen, default, rows, reference = search(scene_path, base, parse_tolerance(tolerance), repetitions,
                                                       mode, ref_dir=ref_dir, knobs=knobs or None,
                                                       log=lambda *a: None)
    return {"chosen": chosen, "default": default, "rows": rows, "reference": reference}


class Cheapest:
    """kind = "cheapest": per scene, the fastest setting of the knobs whose
    image stays within the config's tolerance of the reference."""
    name = "cheapest"

    def run(self, conf, runner, course_override, image_dir, log):
        """The rows: a scene each, its cheapest setting within tolerance,
        with every setting tried under "tried"."""
        scenes = scene_list(conf, course_override, log)
        base = conf.variants[0].settings
        jobs = [(run_cell, str(path), base, conf.repetitions, conf.tolerance,
                 str(ref) if ref is not None else None, conf.search, conf.knobs) for _, path, ref in scenes]
        log(f"{conf.name}: the cheapest setting of {len(scenes)} scene(s) within {conf.tolerance}")
        rows = []
        for (label, _, _), c in zip(scenes, runner(jobs)):
            best, d = c["chosen"], c["default"]
            r = best or d
            ms, dms = timed_ms(r), timed_ms(d)
            rows.append({"scene": label, "variant": best["label"] if best else "none within tolerance",
                         "settings": r["settings"], "build_ms": r["build_ms"], "render_ms": r["render_ms"],
                         "render_ms_median": ms, "default_ms": dms, "mae": r["mae"], "pct_off": r["px8"],
                         "psnr": r["psnr"], "gate_ok": best is not None, "reference": c["reference"],
                         "tried": c["rows"], "stats": {}})
            log(f"  {label:32s} {rows[-1]['variant']:40s} {ms:8.1f} ms (defaults {dms:.1f})  "
                f"MAE {r['mae']:.3f}  px8 {r['px8']:.3f} %")
        return rows

    def markdown(self, conf, rows):
        return cheapest_markdown(rows, conf.tolerance, conf.variants[0].settings)

    def csv_fields(self, conf, rows):
        return CSV_FIELDS

    def csv_rows(self, conf, rows, meta):
        return [row for r in rows
                for row in csv_rows(r["scene"], r["tried"], {"label": r["variant"]} if r["gate_ok"] else None, meta)]


KIND = Cheapest()


def write_results(out_dir, scene_path, rows, chosen, table, tolerance, reference):
    import csv

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    meta = machine()
    with open(out_dir / "results.json", "w") as f:
        json.dump({"scene": str(scene_path), "tolerance": tolerance, "reference": reference, "machine": meta,
                   "chosen": chosen["label"] if chosen else None, "rows": rows}, f, indent=1, default=str)
    with open(out_dir / "results.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_FIELDS)
        w.writeheader()
        w.writerows(csv_rows(Path(scene_path).stem, rows, chosen, meta))
    (out_dir / "table.md").write_text(table)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="rtlab.cheapest", description=__doc__.splitlines()[0])
    ap.add_argument("scene", type=Path)
    ap.add_argument("--tolerance", default="mae=0.5,px8=0.2", help="mae=M,px8=P (default mae=0.5,px8=0.2)")
    ap.add_argument("--search", choices=["auto", "greedy", "exhaustive"], default="auto")
    ap.add_argument("--exhaustive-limit", type=int, default=64, help="auto: exhaustive up to this many combinations")
    ap.add_argument("--margin", type=float, default=0.03, help="a change must be this much faster (default 0.03)")
    ap.add_argument("--reference", type=Path, help="folder of the reference images (default: ref/ beside the scene)")
    ap.add_argument("--repetitions", type=int, default=3)
    ap.add_argument("--knobs", help="comma-separated: search only these (default: " + ", ".join(DEFAULTS) + ")")
    ap.add_argument("--accel", default="auto")
    ap.add_argument("--threads", type=int)
    ap.add_argument("--out", type=Path, help="results folder (default build/cheapest/SCENE)")
    ap.add_argument("--quiet", action="store_true")
    args = ap.parse_args(argv)
    log = (lambda *a: None) if args.quiet else print
    base = {"accel": args.accel, **({"threads": args.threads} if args.threads is not None else {})}
    try:
        try:
            tol = parse_tolerance(args.tolerance)
        except ValueError as e:
            raise RtlabError(1, f"--tolerance: {e}") from None
        if args.repetitions < 1:
            raise RtlabError(1, "--repetitions: must be at least 1")
        chosen, default, rows, reference = search(args.scene, base, tol, args.repetitions, args.search,
                                                  args.exhaustive_limit, args.margin, args.reference,
                                                  args.knobs.split(",") if args.knobs else None, log)
    except (RtlabError, OSError, ValueError) as e:
        print(f"rtlab.cheapest: {e}", file=sys.stderr)
        return 1
    out = args.out or Path(__file__).resolve().parent.parent.parent / "build" / "cheapest" / args.scene.stem
    table = markdown(rows, chosen, default, tol, reference)
    write_results(out, args.scene, rows, chosen, table, tol, reference)
    print(f"\n{table}")
    if chosen is None:
        print(f"{args.scene}: no setting tried is within tolerance (not even the defaults)")
        return 2
    ms, dms = timed_ms(chosen), timed_ms(default)
    print(f"{args.scene}: cheapest within tolerance: {chosen['label']}: {ms:.1f} ms against {dms:.1f} ms at the "
          f"defaults ({dms / ms:.2f}×, timed again in turn)\n"
          f"results: {out}/results.csv, results.json, table.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
