"""rtlab-ablate's results.json files: what they say of the machine and
the build that made them, and reading them back for the notebooks."""
import json
import math
import os
import platform
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent.parent


def machine():
    """The machine, build and revision a result was measured on."""
    # Imported here: reading results (the notebooks) loads no library.
    from .scene import build_info, version

    cpu = platform.processor()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next((line.split(":", 1)[1].strip() for line in f if line.startswith("model name")), cpu)
    except OSError:
        pass
    try:
        rev = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "HEAD"], capture_output=True, text=True,
                             timeout=10).stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        rev = "unknown"
    return {"host": platform.node(), "system": platform.platform(), "cpu": cpu, "cpus": os.cpu_count(),
            "rtlab": version(), "build": build_info(), "git_revision": rev, "python": platform.python_version()}


def results_dir():
    """$RTLAB_RESULTS, else build/ablations of this checkout."""
    return Path(os.environ.get("RTLAB_RESULTS", ROOT / "build" / "ablations"))


def figures_dir():
    """$RTLAB_FIGURES, else docs/img of this checkout (created)."""
    d = Path(os.environ.get("RTLAB_FIGURES", ROOT / "docs" / "img"))
    d.mkdir(parents=True, exist_ok=True)
    return d


def load(folder=None, kinds=None):
    """{experiment name: results.json contents} for every results.json
    under folder (sorted by name), of the given kinds only (e.g. ("images",
    "cheapest"); default all: a convergence run's rows are errors per
    sample count, not timed images)."""
    folder = Path(folder or results_dir())
    found = {}
    for p in sorted(folder.rglob("results.json")):
        data = json.loads(p.read_text())
        if kinds is None or data.get("kind", "images") in kinds:
            found[data["experiment"]] = data
    return found


def pareto_front(points):
    """The points (x, y) no other point beats on both (smaller is better),
    sorted by x."""
    front, best_y = [], math.inf
    for x, y in sorted(points):
        if y < best_y:
            front.append((x, y))
            best_y = y
    return front
