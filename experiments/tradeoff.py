"""What the speed-against-accuracy experiments share (aliasing.py,
env_sampling.py, path_estimators.py): a render timed as rtlab reports it,
the relative MSE of linear radiance, the chart of error against time with
one line per method, and the CSV. Importable only."""
import csv
import statistics

import numpy as np


def timed(scene, settings, repetitions):
    """(image as float64, median render ms): one warm-up render (whose
    image is returned), then `repetitions` timed ones (tracing only, as
    rtlab reports it)."""
    img = np.array(scene.render(**settings), np.float64)
    times = []
    for _ in range(repetitions):
        scene.render(**settings)
        times.append(scene.last_render_ms)
    return img, statistics.median(times)


def rel_mse(img, ref):
    """mean((x - ref)^2 / (ref^2 + 0.01)), radiance in the EXR's units (x /
    255), as rendering papers report it: unlike 8-bit errors it is not
    hidden by clamping where radiance is brighter than white."""
    x, r = np.asarray(img, np.float64) / 255, np.asarray(ref, np.float64) / 255
    return float(np.mean((x - r) ** 2 / (r * r + 0.01)))


def chart(rows, method, methods, error, ylabel, title, out, ax=None):
    """Error (rows' `error` key) against ms, log-log, one line per value of
    rows' `method` key, each point labelled with its spp; into ax (one
    panel of a figure the caller saves) or a figure of its own saved to out."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    own = ax is None
    if own:
        fig, ax = plt.subplots(figsize=(7, 4.5))
    for m in methods:
        r = [x for x in rows if x[method] == m]
        ax.plot([x["ms"] for x in r], [x[error] for x in r], "o-", label=m)
        for x in r:
            ax.annotate(str(x["spp"]), (x["ms"], x[error]), textcoords="offset points", xytext=(4, 4), fontsize=7)
    ax.set_xscale("log"), ax.set_yscale("log")
    ax.set_xlabel("render time (ms, tracing)"), ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    if own:
        fig.tight_layout()
        fig.savefig(out, dpi=110)


def write_csv(rows, path):
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
