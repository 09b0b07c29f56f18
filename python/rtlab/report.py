"""A static HTML report of results folders: python3 -m rtlab.report RESULTS... -o DIR

Reads what the ablation, cheapest, convergence, frames and stability runs
already write (results.json, results.csv, images/) and writes DIR/index.html
with its assets beside it: per experiment the machine and revision its
numbers come from, its table (every column of results.csv, sortable, the
gate's failures marked), charts, and each camera's render beside its
reference with a difference heat map, flipped or slid between at full
resolution. It opens from the file system: no server, nothing fetched.

    python3 -m rtlab.report build/ablations/hw2 build/ablations/smoke -o build/report
"""
import argparse
import csv
import json
import math
import re
import shutil
import sys
from pathlib import Path

# Shown once per experiment, above its table, rather than in every row.
MACHINE_COLUMNS = ("git_revision", "cpu", "build")


class ReportError(Exception):
    pass


def _slug(text):
    return re.sub(r"[^A-Za-z0-9]+", "-", text).strip("-").lower() or "x"


def _number(text):
    """The cell's value for sorting: a float where it reads as one."""
    try:
        x = float(text)
    except (TypeError, ValueError):
        return None
    return x if math.isfinite(x) else (1e308 if x > 0 else -1e308)


def read_results(folder):
    """results.json and results.csv of one results folder."""
    folder = Path(folder)
    try:
        data = json.loads((folder / "results.json").read_text())
        with open(folder / "results.csv", newline="") as f:
            table = list(csv.reader(f))
    except (OSError, ValueError) as e:
        raise ReportError(f"{folder}: not a results folder ({e})") from None
    if not table:
        raise ReportError(f"{folder}/results.csv: empty")
    if isinstance(data, list):  # a stability run's: its rows alone
        data = {"experiment": folder.name, "title": f"Stability: {folder.name}", "kind": "stability", "rows": data}
    return data, table[0], table[1:]


def table_view(header, rows):
    """The CSV as the template shows it: columns but the machine's, each
    cell with its sort value, and whether its row failed the gate."""
    keep = [i for i, h in enumerate(header) if h not in MACHINE_COLUMNS]
    gate = header.index("gate_ok") if "gate_ok" in header else None
    out = []
    for r in rows:
        cells = [{"text": r[i] if i < len(r) else "", "value": _number(r[i] if i < len(r) else "")} for i in keep]
        out.append({"cells": cells, "failed": gate is not None and gate < len(r) and r[gate] == "False"})
    return [header[i] for i in keep], out


def _reference_image(data, row, folder):
    """The image a row's render is judged against, where there is one."""
    if row.get("reference_image"):
        return Path(row["reference_image"])
    ref = data.get("reference") or ""
    if ref.startswith("variant:") and row.get("image"):
        return folder / "images" / ref[len("variant:"):] / row["image"]
    return None


def _heat_map(render, reference, out):
    """The largest channel difference per pixel, false colour (inferno),
    scaled so that the largest difference is the top of the scale (at
    least 16 levels, so that a few levels' noise does not look like a
    defect); returns that top."""
    import numpy as np
    from matplotlib import cm
    from . import compare
    a, b = compare.read_image(render).astype(np.int16), compare.read_image(reference).astype(np.int16)
    if a.shape != b.shape:
        return None
    d = np.abs(a - b).max(axis=2).astype(np.float32)
    top = max(16.0, float(d.max()))
    rgb = (cm.inferno(d / top)[:, :, :3] * 255).astype(np.uint8)
    compare.write_image(out, rgb)
    return top


def comparisons(data, folder, assets, rel):
    """Per row with an image: the render, its reference and their
    difference, copied under assets (rel: how index.html names assets)."""
    out = []
    for row in data.get("rows", []):
        name = row.get("image")
        if not name:
            continue
        render = folder / "images" / row["variant"] / name
        reference = _reference_image(data, row, folder)
        if not render.is_file():
            continue
        key = _slug(f"{row['scene']}-{row['variant']}")
        item = {"label": f"{row['scene']} · {row['variant']}", "id": key, "mae": row.get("mae"),
                "gate_ok": row.get("gate_ok", True)}
        shutil.copyfile(render, assets / f"{key}-render.png")
        item["render"] = f"{rel}/{key}-render.png"
        if reference is not None and reference.is_file():
            shutil.copyfile(reference, assets / f"{key}-reference.png")
            item["reference"] = f"{rel}/{key}-reference.png"
            top = _heat_map(render, reference, assets / f"{key}-difference.png")
            if top is not None:
                item["difference"] = f"{rel}/{key}-difference.png"
                item["top"] = top
        out.append(item)
    return out


def _chart(path, title, draw):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 3.6))
    draw(ax)
    ax.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def _images_charts(rows):
    times = [(f"{r['scene']} {r['variant']}", r["render_ms_median"]) for r in rows if "render_ms_median" in r]

    def speed(ax):
        ax.barh([t[0] for t in times], [t[1] for t in times], color="C0")
        ax.set_xscale("log")
        ax.set_xlabel("render ms (median)")
        ax.invert_yaxis()
        ax.tick_params(axis="y", labelsize=7)

    def accuracy(ax):
        for r in rows:
            ax.scatter(r["render_ms_median"], r["mae"], color="C0" if r.get("gate_ok", True) else "C3")
            ax.annotate(r["variant"], (r["render_ms_median"], r["mae"]), fontsize=7)
        ax.set_xscale("log")
        ax.set(xlabel="render ms (median)", ylabel="MAE against the reference (0..255)")

    return [("Render time", speed), ("Speed against accuracy", accuracy)] if times else []


def _convergence_charts(rows):
    def error(ax):
        for v in dict.fromkeys(r["variant"] for r in rows):
            pts = sorted((r["spp"], r["rmse"]) for r in rows if r["variant"] == v and r.get("rmse"))
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", label=v)
        ax.set(xscale="log", yscale="log", xlabel="samples per pixel", ylabel="RMSE (0..255)")
        ax.legend(fontsize=7)
    return [("Error against samples", error)]


def _frames_charts(rows):
    def runs(ax):
        labels = [f"{r['scene'][:24]} {r['variant']}" for r in rows]
        ys = range(len(rows))
        ax.barh([y - 0.2 for y in ys], [min(r["sequence_ms"]) for r in rows], height=0.4, label="one run")
        ax.barh([y + 0.2 for y in ys], [min(r["alone_ms"]) for r in rows], height=0.4, label="each frame alone")
        ax.set_yticks(list(ys), labels, fontsize=7)
        ax.invert_yaxis()
        ax.set_xlabel("ms, whole sequence (fastest run)")
        ax.legend(fontsize=7)
    return [("A sequence in one run against its frames alone", runs)]


def _cheapest_charts(rows):
    def tried(ax):
        for r in rows:
            pts = [(t["render_ms"][0] if isinstance(t.get("render_ms"), list) else t.get("render_ms"), t.get("mae"))
                   for t in r.get("tried", [])]
            pts = [p for p in pts if p[0] is not None and p[1] is not None]
            ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=12, label=r["scene"])
        ax.set(xscale="log", xlabel="render ms", ylabel="MAE (0..255)")
        ax.legend(fontsize=7)
    return [("Every setting tried", tried)]


CHARTS = {"images": _images_charts, "convergence": _convergence_charts, "frames": _frames_charts,
          "cheapest": _cheapest_charts}


def charts(data, folder, assets, rel):
    """The kind's own charts, and any PNG the run wrote beside its results."""
    out = []
    for k, (title, draw) in enumerate(CHARTS.get(data.get("kind", "images"), lambda rows: [])(data.get("rows", []))):
        name = f"chart-{k}.png"
        try:
            _chart(assets / name, title, draw)
        except (KeyError, TypeError, ValueError):
            continue  # a results file of an older shape: its table still shows
        out.append({"title": title, "src": f"{rel}/{name}"})
    for png in sorted(Path(folder).glob("*.png")):
        shutil.copyfile(png, assets / png.name)
        out.append({"title": png.stem.replace("_", " "), "src": f"{rel}/{png.name}"})
    return out


def experiment(folder, out_dir, taken):
    folder = Path(folder)
    data, header, rows = read_results(folder)
    name = data.get("experiment") or folder.name
    key = _slug(name)
    while key in taken:
        key += "-2"
    taken.add(key)
    assets = out_dir / "assets" / key
    assets.mkdir(parents=True, exist_ok=True)
    columns, table = table_view(header, rows)
    machine = data.get("machine", {})
    return {"id": key, "name": name, "title": data.get("title") or name, "kind": data.get("kind", "images"),
            "folder": str(folder.resolve()), "machine": machine, "columns": columns, "rows": table,
            "failed": sum(r["failed"] for r in table), "reference": data.get("reference"),
            "charts": charts(data, folder, assets, f"assets/{key}"),
            "comparisons": comparisons(data, folder, assets, f"assets/{key}")}


def write(folders, out_dir):
    from jinja2 import Environment, FileSystemLoader, select_autoescape
    out_dir = Path(out_dir)
    if (out_dir / "assets").exists():
        shutil.rmtree(out_dir / "assets")
    out_dir.mkdir(parents=True, exist_ok=True)
    taken = set()
    experiments = [experiment(f, out_dir, taken) for f in folders]
    env = Environment(loader=FileSystemLoader(Path(__file__).resolve().parent / "templates"),
                      autoescape=select_autoescape(["html"]))
    html = env.get_template("report.html").render(experiments=experiments)
    (out_dir / "index.html").write_text(html)
    return out_dir / "index.html"


def main(argv=None):
    ap = argparse.ArgumentParser(prog="rtlab.report", description=__doc__.splitlines()[0])
    ap.add_argument("results", nargs="+", type=Path, help="results folders (each with results.json and results.csv)")
    ap.add_argument("-o", "--output", type=Path, default=Path("build/report"), help="the report's folder")
    args = ap.parse_args(argv)
    try:
        index = write(args.results, args.output)
    except (ReportError, OSError) as e:
        print(f"rtlab.report: {e}", file=sys.stderr)
        return 1
    print(index)
    return 0


if __name__ == "__main__":
    sys.exit(main())
