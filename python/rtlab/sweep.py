"""Sweeps over a scene's parameters (a camera's position, a light's
intensity, ...), rendered as a sequence: each variant of the scene is
written as a file and loaded as the next of the one before, so the
geometry is laid out and built once (rtlab.sequence).

    for change, scene in rtlab.sweep("scene.json", [{"Scene.Lights.PointLight.0.Intensity": f"{i} {i} {i}"}
                                                    for i in (100, 1000, 10000)], workdir="build/sweep"):
        img = scene.render(accel="bvh-sah")

A key is a dotted path into the scene's JSON; a number picks an element
of a list. The files are written into workdir (a temporary folder when
None), with every PLY path made absolute so that they read the scene's
own meshes.
"""
import copy
import json
import tempfile
from pathlib import Path

from .errors import RtlabError
from .scene import sequence


def _set(doc, dotted, value, where):
    keys = dotted.split(".")
    node = doc
    for i, k in enumerate(keys):
        last = i == len(keys) - 1
        if isinstance(node, list):
            if not k.isdigit() or int(k) >= len(node):
                raise RtlabError(1, f"{where}: {dotted}: '{k}' is not an index of the list there")
            k = int(k)
        elif not isinstance(node, dict) or (k not in node and not last):
            raise RtlabError(1, f"{where}: {dotted}: no '{k}' there")
        if last:
            node[k] = value
        else:
            node = node[k]


def _absolute_plys(node, base):
    if isinstance(node, dict):
        for k, v in node.items():
            if k == "_plyFile" and isinstance(v, str) and not Path(v).is_absolute():
                node[k] = str((base / v).resolve())
            else:
                _absolute_plys(v, base)
    elif isinstance(node, list):
        for v in node:
            _absolute_plys(v, base)


def write_variants(scene_path, changes, workdir):
    """The scene files of a sweep: one per change (a dict of dotted keys
    to values), written into workdir; returns their paths."""
    scene_path = Path(scene_path)
    try:
        doc = json.loads(scene_path.read_text())
    except (OSError, ValueError) as e:
        raise RtlabError(1, f"{scene_path}: {e}") from None
    _absolute_plys(doc, scene_path.resolve().parent)
    paths = []
    for i, change in enumerate(changes):
        variant = copy.deepcopy(doc)
        for key, value in change.items():
            _set(variant, key, value, f"{scene_path} (sweep step {i})")
        p = Path(workdir) / f"{scene_path.stem}-sweep-{i:04d}.json"
        p.write_text(json.dumps(variant))
        paths.append(p)
    return paths


def sweep(scene_path, changes, workdir=None):
    """(change, scene) for each change of the sweep, in order: the scene is
    loaded as the next of the one before and closed when the next is."""
    changes = list(changes)
    tmp = tempfile.TemporaryDirectory(prefix="rtlab-sweep-") if workdir is None else None
    folder = Path(tmp.name if tmp else workdir)
    folder.mkdir(parents=True, exist_ok=True)
    try:
        paths = write_variants(scene_path, changes, folder)
        for change, scene in zip(changes, sequence(paths)):
            yield change, scene
    finally:
        if tmp:
            tmp.cleanup()
