"""kind = "images" (the default): each scene x variant a cell, every
camera's image timed and held to its reference (the course's, or another
variant's): rtlab-ablate's first kind (ablate.py)."""
import statistics
from pathlib import Path

import numpy as np

from . import compare, config as cfg
from .kind import timing_fields, timing_rows
from .scene import Scene
from .table import long_markdown, markdown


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


def _pixels(cell, key="pixels"):
    return np.frombuffer(cell[key], dtype=np.uint8).reshape(cell["shape"])


def _gate(conf, variant, metrics, reference):
    if "passed" in metrics:  # the noise gate of a sampled image
        return metrics["passed"]
    if reference == "course":
        return metrics["mae"] <= 1.0 and metrics["pct_off"] <= 1.0
    return metrics["identical"] or metrics["pct_off"] <= conf.variant(variant).gate_pct


class Images:
    name = "images"

    def run(self, conf, runner, course_override, image_dir, log):
        """The rows: a scene's camera x variant each."""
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

    def markdown(self, conf, rows):
        table = long_markdown if conf.layout == "long" else markdown
        return table(rows, [v.name for v in conf.variants], conf.baseline, conf.reference, conf.columns,
                     conf.own_reference)

    def csv_fields(self, conf, rows):
        return timing_fields(rows)

    def csv_rows(self, conf, rows, meta):
        return timing_rows(rows, meta)


KIND = Images()
