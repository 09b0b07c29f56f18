"""The experiment kinds of rtlab-ablate: one module each (images.py,
frames.py, cheapest.py, converge.py, stability.py), each with a KIND of this
protocol, which ablate.py dispatches on by the config's `kind`."""
import json
import statistics
from typing import Iterable, Protocol


class Kind(Protocol):
    name: str  # the config's kind

    def run(self, conf, runner, course_override, image_dir, log) -> list:
        """Every cell of the config (through runner: local or Dask), as result rows."""

    def markdown(self, conf, rows) -> str:
        """The table printed and written to table.md."""

    def csv_fields(self, conf, rows) -> list:
        """results.csv's columns."""

    def csv_rows(self, conf, rows, meta) -> Iterable[dict]:
        """results.csv's rows; meta: the machine (results.machine())."""


def _noise(rows):
    """The noise gate's numbers, where a sampled image was judged by it,
    and NaN or infinite samples, where the kind renders images."""
    keys = [k for k in ("noise", "bias", "blocks_pct") if any(k in r for r in rows)]
    return keys + (["nonfinite"] if any("nonfinite" in r for r in rows) else [])


def timing_fields(rows, timed=("render_ms",), counts=()):
    """results.csv's columns for a kind whose rows are timed cells (images,
    frames): each time as median, min and max of its list, the counts as
    they are, the image errors and the noise gate's numbers."""
    return ["scene", "variant", "settings", "threads", "build_ms", *counts,
            *(f"{t}_{s}" for t in timed for s in ("median", "min", "max")), "mae", "pct_off", "psnr",
            *_noise(rows), "gate_ok", "git_revision", "cpu", "build"]


def timing_rows(rows, meta, timed=("render_ms",), counts=()):
    """Those rows as timing_fields names them."""
    noise, out = _noise(rows), []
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
        out.append(row)
    return out
