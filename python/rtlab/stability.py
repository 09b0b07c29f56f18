"""The stability table: every adversarial scene of experiments/stability,
rendered with every method (accelerator x culling x triangle test x ray
offset), judged for what breaks where (docs/stability.md).

    /usr/bin/python3 -m rtlab.stability                   # all of it, ~2 min on 2 cores
    /usr/bin/python3 -m rtlab.stability --accel bvh-sah --cull none   # the 4 robustness methods

Writes results.csv, results.json and table.md into --out and prints the
table. Columns, per method:

  cracks   pixels of the closed-mesh scenes whose ray must meet the
           visible (green) side of a closed surface but shows something
           else: the ray slipped through an edge or vertex
  acne %   of the pixels the reference shows lit, those rendered at less
           than half its brightness (self-shadowing)
  leaks %  of the pixels the reference shows in shadow, those rendered lit
  flicker %  of the overlap of two coplanar meshes, the pixels showing the
           colour seen less there: 0 when one tie rule holds throughout
  off %    pixels with a channel more than 8/255 off the reference (every
           scene): the agreement scenes' only measure
  NaN      pixels with a NaN or infinite channel
  crashes  renders that killed their process (each scene renders in a
           child process, so a crash costs only that render)
  ms       render time summed over the scenes (tracing and shading)

References: a crack scene's mask (written by the generator, in double
precision); a lighting scene's reference scene when it names one (the
same room at scale 1, a plane for a huge floor), else the scene itself
rendered with the robust method naive / watertight / scaled.
"""
import argparse
import csv
import importlib.util
import itertools
import json
import multiprocessing
import sys
from pathlib import Path

import numpy as np

from .errors import RtlabError
from .scene import Scene, accelerators, settings

ROOT = Path(__file__).resolve().parent.parent.parent
GENERATOR = ROOT / "experiments" / "stability" / "generate.py"
ROBUST = {"accel": "naive", "cull": "none", "tri_test": "watertight", "offset": "scaled", "precision": "float"}
AXES = ("accel", "cull", "tri_test", "offset", "precision")
# Structures whose kernels are float only: the double core (precision
# double, include/rtlab.h) has every other one.
FLOAT_ONLY = {"bvh-wide", "bvh-wide-sbvh", "bvh-wide-q", "embree"}


def methods(accels, culls, tri_tests, offsets, precisions=("float",)):
    """Every combination, but double with a structure of float kernels."""
    return [dict(zip(AXES, m)) for m in itertools.product(accels, culls, tri_tests, offsets, precisions)
            if not (m[4] == "double" and m[0] in FLOAT_ONLY)]


def method_name(m):
    return " / ".join(m[a] for a in AXES)


# ---- rendering, one child process per scene ------------------------------------

def _worker(conn, scene_path, todo, threads, stats=False):
    try:
        scene = Scene.load(scene_path)
    except RtlabError as e:
        for i, _ in todo:
            conn.send(("error", i, str(e)))
        conn.send(("end",))
        return
    with scene:
        for i, m in todo:
            conn.send(("start", i))
            try:
                img = scene.render(0, threads=threads, **m)
                ms, extra = scene.last_render_ms, {}
                if stats:  # a second render, counted, so that the timed one is not
                    scene.render(0, threads=threads, stats=True, **m)
                    extra = dict(scene.stats(), build_ms=scene.build_ms)
                conn.send(("done", i, np.array(img, dtype=np.float32), ms, extra))
            except RtlabError as e:
                conn.send(("error", i, str(e)))
    conn.send(("end",))


def render_methods(scene_path, method_list, threads=0, stats=False):
    """{index: result} for each method: {"image": H x W x 3 float32 in 0..1
    (radiance / 255), "ms", "stats"} (stats: the structure's and a counted
    render's statistics and build_ms, with stats=True; else empty), or
    {"error": message}, or {"crash": exit code}.
    A crash ends the child; a fresh one carries on after the method that
    crashed."""
    # spawn, not fork: a parent that has rendered holds OpenMP threads,
    # which a forked child would inherit broken.
    ctx = multiprocessing.get_context("spawn")
    results, todo = {}, list(enumerate(method_list))
    while todo:
        parent, child = ctx.Pipe(duplex=False)
        proc = ctx.Process(target=_worker, args=(child, str(scene_path), todo, threads, stats))
        proc.start()
        child.close()
        current, ended = None, False
        while not ended:
            try:
                msg = parent.recv()
            except EOFError:
                break
            if msg[0] == "start":
                current = msg[1]
            elif msg[0] == "done":
                results[msg[1]] = {"image": msg[2] / 255.0, "ms": msg[3], "stats": msg[4]}
                current = None
            elif msg[0] == "error":
                results[msg[1]] = {"error": msg[2]}
                current = None
            else:
                ended = True
        proc.join()
        if ended:
            break
        if current is None:  # died between renders: blame the next one
            current = next(i for i, _ in todo if i not in results)
        results[current] = {"crash": proc.exitcode}
        todo = [(i, m) for i, m in todo if i not in results]
    return results


# ---- measures ------------------------------------------------------------------

def read_mask(path):
    """A binary PGM (P5) as an H x W bool array."""
    data = Path(path).read_bytes()
    magic, w, h, maxval, rest = data.split(maxsplit=4)
    if magic != b"P5" or maxval != b"255":
        raise ValueError(f"{path}: not an 8-bit binary PGM")
    return np.frombuffer(rest[: int(w) * int(h)], dtype=np.uint8).reshape(int(h), int(w)) > 0


def cracks(image, mask):
    """Masked pixels that are not the closed surface's green."""
    return int(np.count_nonzero(mask & ~_green(image)))


def _green(image):
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    return np.isfinite(g) & (g > 2 * r) & (g > 2 * b) & (g > 0.05)


def flicker(image, mask):
    """% of the masked overlap showing the minority of its two colours."""
    green = np.count_nonzero(mask & _green(image))
    red = np.count_nonzero(mask & (image[..., 0] > 2 * image[..., 1]) & (image[..., 0] > 0.05))
    return 100.0 * min(green, red) / max(1, np.count_nonzero(mask))


def lighting(image, ref):
    """(acne %, leaks %): lit pixels of ref rendered dark, dark ones lit.
    The lighting scenes have no ambient light and a blue background, so a
    surface pixel in shadow is black: dark means it writes as black in
    8 bits, not exactly 0, since a far surface can get 1e-16 of light or
    none depending on how a shadow ray rounds at the light."""
    background = (ref[..., 0] == 0) & (ref[..., 1] == 0) & (ref[..., 2] == 1)
    lum, ref_lum = image.sum(axis=2), ref.sum(axis=2)
    lit, dark = (ref_lum > 2 / 255) & ~background, (ref_lum < 0.5 / 255)
    acne = np.count_nonzero(lit & ~(lum >= 0.5 * ref_lum))
    leaks = np.count_nonzero(dark & ~(lum <= 2 / 255))
    return 100.0 * acne / max(1, np.count_nonzero(lit)), 100.0 * leaks / max(1, np.count_nonzero(dark))


def off_pct(image, ref):
    from . import compare
    return compare.errors(image, ref, peak=1.0)["pct_off"]


def nonfinite(image):
    return int(np.count_nonzero(~np.isfinite(image).all(axis=2)))


# ---- the run -------------------------------------------------------------------

def generate(folder):
    spec = importlib.util.spec_from_file_location("rtlab_stability_scenes", GENERATOR)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    mod.generate(folder)


def save_image(folder, scene, method, image):
    """A render as the 8-bit PNG a user would look at: OUT/images/scene/method.png."""
    from . import compare
    path = Path(folder) / scene / (method_name(method).replace(" / ", "-") + ".png")
    path.parent.mkdir(parents=True, exist_ok=True)
    compare.write_image(path, compare.to_bytes(np.nan_to_num(image) * 255.0))


FIGURE = [("closed-grid", "bvh-sah-none-mt-fixed-float"), ("closed-grid", "bvh-sah-none-watertight-fixed-float"),
          ("scale-1e5", "bvh-sah-none-mt-fixed-float"), ("scale-1e5", "bvh-sah-none-watertight-scaled-float"),
          ("scale-1e-4", "bvh-sah-none-mt-fixed-float"), ("scale-1e-4", "bvh-sah-none-watertight-scaled-float")]


def figure_label(scene, method):
    """A tile's caption: the scene, the triangle test (MT: Moller-Trumbore)
    and the secondary-ray offset (fixed epsilon or scaled)."""
    tri = "watertight" if "-watertight-" in method else "MT"
    offset = "scaled" if "-scaled" in method else "fixed"
    return f"{scene}: {tri}, {offset}"


def figure(image_dir, path):
    """The docs' figure: the default method beside the robust one on a crack
    scene and on both scaled rooms, from the images of an --images run;
    each tile doubled in size and named under it, as the milestone contact
    sheet names its tiles."""
    from . import compare, milestones
    tiles = []
    for scene, m in FIGURE:
        img = compare.read_image(Path(image_dir) / scene / f"{m}.png")
        tiles.append(milestones.labelled(np.repeat(np.repeat(img, 2, axis=0), 2, axis=1), figure_label(scene, m), 13))
    compare.write_image(path, milestones.grid(tiles, 2, fill=255))


def run(scene_dir, method_list, threads=0, only=None, log=print, image_dir=None):
    """Rows of measures, one per (scene, method); with image_dir, every
    render is saved there as a PNG too."""
    scene_dir = Path(scene_dir)
    manifest = json.loads((scene_dir / "manifest.json").read_text())["scenes"]
    rows = []
    for entry in manifest:
        name = entry["scene"][:-5]
        if only and name not in only:
            continue
        ref_scene = scene_dir / entry.get("reference", entry["scene"])
        ref = render_methods(ref_scene, [ROBUST], threads)[0]
        if "image" not in ref:
            raise RuntimeError(f"{ref_scene}: the robust reference did not render: {ref}")
        mask = read_mask(scene_dir / entry["mask"]) if "mask" in entry else None
        structure = entry.get("structures", False)
        results = render_methods(scene_dir / entry["scene"], method_list, threads, stats=structure)
        for i, m in enumerate(method_list):
            r = results[i]
            row = dict(m, scene=name, kind=entry["kind"], crashed=int("crash" in r), error=r.get("error", ""),
                       cracks=None, acne_pct=None, leaks_pct=None, flicker_pct=None, off_pct=None, nan=None,
                       ms=None, structures=int(structure), build_ms=None, bytes=None, tests_per_ray=None,
                       refs_per_prim=None, naive_px=None)
            if "image" in r:
                img = r["image"]
                if image_dir:
                    save_image(image_dir, name, m, img)
                row.update(nan=nonfinite(img), off_pct=off_pct(img, ref["image"]), ms=r["ms"])
                if structure:
                    st = r["stats"]
                    row.update(build_ms=st["build_ms"], bytes=st.get("accel.bytes"),
                               tests_per_ray=st.get("render.prim_tests_per_ray"),
                               refs_per_prim=st.get("accel.refs_per_prim", 1.0))
                    row["naive_px"] = naive_pixels(results, method_list, m, img)
                if entry["kind"] == "cracks":
                    row["cracks"] = cracks(img, mask)
                if entry["kind"] == "coplanar":
                    row["flicker_pct"] = flicker(img, mask)
                if entry["kind"] == "lighting":
                    row["acne_pct"], row["leaks_pct"] = lighting(img, ref["image"])
            rows.append(row)
        log(f"{name}: {len(method_list)} methods")
    return rows


def naive_pixels(results, method_list, m, img):
    """Pixels in which img differs from naive's render with the same
    culling, triangle test and offset (None when naive was not among the
    methods): every structure is meant to find naive's hits."""
    twin = dict(m, accel="naive")
    k = next((i for i, mm in enumerate(method_list) if mm == twin), None)
    if k is None or "image" not in results[k]:
        return None
    return int(np.any(img != results[k]["image"], axis=2).sum())


def _cell(v, fmt="{:.2f}"):
    return "—" if v is None else fmt.format(v)


def _failed(r, method):
    """The table row of a render that crashed or was refused."""
    return f"| {r['scene']} | {method} | {'crash' if r['crashed'] else r['error']} ||||||"


def structures_table(rows):
    """The structure scenes, one row per scene and accelerator (the first
    culling, triangle test and offset): render and build time, memory,
    tests per ray, references per primitive, and pixels unlike naive's."""
    sel = [r for r in rows if r["structures"]]
    if not sel:
        return ""
    first = (sel[0]["cull"], sel[0]["tri_test"], sel[0]["offset"], sel[0]["precision"])
    lines = [f"Structure scenes ({' / '.join(first)}):", "",
             "| scene | accel | render ms | build ms | MiB | tests/ray | refs/prim | px ≠ naive |",
             "|---|---|---:|---:|---:|---:|---:|---:|"]

    for r in sel:
        if (r["cull"], r["tri_test"], r["offset"], r["precision"]) != first:
            continue
        if r["crashed"] or r["error"]:
            lines.append(_failed(r, r["accel"]))
            continue
        lines.append(f"| {r['scene']} | {r['accel']} | {r['ms']:.1f} | {_cell(r['build_ms'], '{:.1f}')} | "
                     f"{_cell(r['bytes'] and r['bytes'] / 2**20)} | {_cell(r['tests_per_ray'], '{:.1f}')} | "
                     f"{_cell(r['refs_per_prim'])} | {_cell(r['naive_px'], '{}')} |")
    return "\n".join(lines) + "\n"


def summary(rows):
    """One row per method: the measures over every scene."""
    out = {}
    for r in rows:
        key = method_name(r)
        s = out.setdefault(key, dict({a: r[a] for a in AXES}, cracks=0, acne=[], leaks=[], flicker=[], off=[], nan=0,
                                     crashes=0, errors=0, ms=0.0))
        s["cracks"] += r["cracks"] or 0
        s["nan"] += r["nan"] or 0
        s["crashes"] += r["crashed"]
        s["errors"] += bool(r["error"])
        s["ms"] += r["ms"] or 0.0
        for k, col in (("acne", "acne_pct"), ("leaks", "leaks_pct"), ("flicker", "flicker_pct"), ("off", "off_pct")):
            if r[col] is not None:
                s[k].append(r[col])
    return list(out.values())


def _mean(xs):
    return f"{sum(xs) / len(xs):.2f}" if xs else "—"


def headline(r):
    """The one measure a scene is about, for the per-scene table."""
    if r["crashed"]:
        return "crash"
    if r["error"]:
        return "error"
    nan = f", NaN {r['nan']}" if r["nan"] else ""
    if r["kind"] == "cracks":
        return f"{r['cracks']}{nan}"
    if r["kind"] == "lighting":
        return f"{r['acne_pct']:.1f} / {r['leaks_pct']:.1f}{nan}"
    if r["kind"] == "coplanar":
        return f"{r['flicker_pct']:.2f}{nan}"
    return f"{r['off_pct']:.2f}{nan}"


def pivot(rows, accel, cull="none"):
    """Scenes down, the triangle-test x offset (x precision) methods
    across, for one accelerator and culling mode: cracks (pixels), acne % /
    leaks %, or off % by what the scene measures."""
    sel = [r for r in rows if r["accel"] == accel and r["cull"] == cull]
    cols = list(dict.fromkeys((r["tri_test"], r["offset"], r["precision"]) for r in sel))
    by = {(r["scene"], r["tri_test"], r["offset"], r["precision"]): r for r in sel}
    name = lambda t, o, p: f"{t} / {o}" + ("" if p == "float" else f" / {p}")
    lines = ["| scene | measure | " + " | ".join(name(*c) for c in cols) + " |",
             "|---|---|" + "---:|" * len(cols)]
    measure = {"cracks": "cracks (px)", "lighting": "acne % / leaks %", "coplanar": "flicker %",
               "agreement": "off %"}
    for scene in dict.fromkeys(r["scene"] for r in sel):
        kind = next(r["kind"] for r in sel if r["scene"] == scene)
        cells = [headline(by[(scene, *c)]) if (scene, *c) in by else "—" for c in cols]
        lines.append(f"| {scene} | {measure[kind]} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def markdown(rows):
    """The summary table, the per-scene table of the first accelerator,
    then every cell."""
    lines = ["| accel | cull | tri-test | offset | precision | cracks | acne % | leaks % | flicker % | off % | NaN | "
             "crashes | ms |", "|---|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for s in summary(rows):
        crashes = str(s["crashes"]) + (f" (+{s['errors']} errors)" if s["errors"] else "")
        lines.append(f"| {s['accel']} | {s['cull']} | {s['tri_test']} | {s['offset']} | {s['precision']} | "
                     f"{s['cracks']} | "
                     f"{_mean(s['acne'])} | {_mean(s['leaks'])} | {_mean(s['flicker'])} | {_mean(s['off'])} | "
                     f"{s['nan']} | {crashes} | "
                     f"{s['ms']:.0f} |")
    accel = "bvh-sah" if any(r["accel"] == "bvh-sah" for r in rows) else rows[0]["accel"]
    cull = "none" if any(r["cull"] == "none" for r in rows) else rows[0]["cull"]
    lines += ["", "acne, leaks, flicker and off: means over the scenes that measure them.", "",
              f"Per scene, {accel} / cull {cull}:", "", pivot(rows, accel, cull),
              "| scene | method | cracks | acne % | leaks % | flicker % | off % | NaN | ms |",
              "|---|---|---:|---:|---:|---:|---:|---:|---:|"]

    for r in rows:
        if r["crashed"] or r["error"]:
            lines.append(_failed(r, method_name(r)))
            continue
        lines.append(f"| {r['scene']} | {method_name(r)} | {_cell(r['cracks'], '{}')} | {_cell(r['acne_pct'])} | "
                     f"{_cell(r['leaks_pct'])} | {_cell(r['flicker_pct'])} | {_cell(r['off_pct'])} | {r['nan']} | "
                     f"{r['ms']:.1f} |")
    structures = structures_table(rows)
    return "\n".join(lines) + "\n" + ("\n" + structures if structures else "")


CSV_FIELDS = ["scene", "kind", *AXES, "cracks", "acne_pct", "leaks_pct", "flicker_pct", "off_pct", "nan", "crashed",
              "error", "ms", "structures", "build_ms", "bytes", "tests_per_ray", "refs_per_prim", "naive_px"]


def write(out_dir, rows):
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    with open(out_dir / "results.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_FIELDS, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    (out_dir / "results.json").write_text(json.dumps(rows, indent=1) + "\n")
    table = markdown(rows)
    (out_dir / "table.md").write_text(table)
    return table


class Stability:
    """kind = "stability": each [[variant]] a method (accel, cull, tri_test,
    offset, precision; the library's defaults where it names none), over
    every adversarial scene of experiments/stability, generated into the
    results folder. Renders run here, each scene in a child process (a
    crash costs one render), not through the runner."""
    name = "stability"

    def run(self, conf, runner, course_override, image_dir, log):
        out = Path(image_dir).parent if image_dir else Path("build") / "stability" / conf.name
        generate(out / "scenes")
        defaults = {k.replace("-", "_"): d for k, d, _ in settings()}
        method_list = [{a: str(v.settings.get(a, defaults[a])) for a in AXES} for v in conf.variants]
        threads = int(conf.variants[0].settings.get("threads", 0))
        rows = run(out / "scenes", method_list, threads, log=log)
        names = {method_name(m): v.name for m, v in zip(method_list, conf.variants)}
        for r in rows:
            r.update(variant=names[method_name(r)], settings={a: r[a] for a in AXES},
                     gate_ok=not (r["crashed"] or r["error"]))
        return rows

    def markdown(self, conf, rows):
        return markdown(rows)

    def csv_fields(self, conf, rows):
        return ["variant", *CSV_FIELDS, "gate_ok"]

    def csv_rows(self, conf, rows, meta):
        return [{k: r.get(k) for k in self.csv_fields(conf, rows)} for r in rows]


KIND = Stability()


def main(argv=None):
    built = [a for a in accelerators() if a != "auto"]
    ap = argparse.ArgumentParser(prog="rtlab-stability", description=__doc__.splitlines()[0])
    ap.add_argument("--scenes", help="folder of generated scenes (default: generate them into OUT/scenes)")
    ap.add_argument("--out", default="build/stability", help="folder for results and scenes")
    ap.add_argument("--accel", default=",".join(built), help="accelerators, comma-separated (default: all)")
    ap.add_argument("--cull", default="none,primary,all", help="culling modes (default: all three)")
    ap.add_argument("--tri-test", default="mt,watertight", help="triangle tests (default: both)")
    ap.add_argument("--offset", default="fixed,scaled", help="ray offsets (default: both)")
    ap.add_argument("--precision", default="float,double", help="precisions (default: both; double skips "
                    + ", ".join(sorted(FLOAT_ONLY)) + ")")
    ap.add_argument("--only", help="scene names, comma-separated (default: all)")
    ap.add_argument("-t", "--threads", type=int, default=0, help="render threads (default: all cores)")
    ap.add_argument("--images", action="store_true", help="also save every render as OUT/images/SCENE/METHOD.png")
    ap.add_argument("--figure", help="with --images: write the docs' side-by-side figure to this PNG")
    args = ap.parse_args(argv)
    scene_dir = Path(args.scenes) if args.scenes else Path(args.out) / "scenes"
    if not args.scenes:
        generate(scene_dir)
    for name in args.accel.split(","):
        if name not in built:
            ap.error(f"--accel: '{name}' is not one of: {', '.join(built)}")
    ms = methods(args.accel.split(","), args.cull.split(","), args.tri_test.split(","), args.offset.split(","),
                 args.precision.split(","))
    rows = run(scene_dir, ms, args.threads, args.only.split(",") if args.only else None,
               log=lambda s: print(s, file=sys.stderr), image_dir=Path(args.out) / "images" if args.images else None)
    print(write(args.out, rows), end="")
    if args.figure and args.images:
        figure(Path(args.out) / "images", args.figure)
    return 1 if any(r["crashed"] for r in rows) else 0


if __name__ == "__main__":
    sys.exit(main())
