"""Reading rtlab-ablate's results.json files back, for the notebooks."""
import json
import math
import os
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent.parent


def results_dir():
    """$RTLAB_RESULTS, else build/ablations of this checkout."""
    return Path(os.environ.get("RTLAB_RESULTS", ROOT / "build" / "ablations"))


def figures_dir():
    """$RTLAB_FIGURES, else docs/img of this checkout (created)."""
    d = Path(os.environ.get("RTLAB_FIGURES", ROOT / "docs" / "img"))
    d.mkdir(parents=True, exist_ok=True)
    return d


def load(folder=None):
    """{experiment name: results.json contents} for every results.json
    under folder (sorted by name)."""
    folder = Path(folder or results_dir())
    found = {}
    for p in sorted(folder.rglob("results.json")):
        data = json.loads(p.read_text())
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
