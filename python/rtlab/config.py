"""Experiment configs (TOML): which scenes, which variants, how many runs,
and what each image is checked against. experiments/*.toml are the
course's milestones; docs/ablations.md describes the keys.

    name = "hw2-bvh"
    title = "..."
    course = "hw1"                     # which homework's folder course_scenes are in: hw1, hw2 or hw3
    course_scenes = ["bunny.json"]     # relative to $RTLAB_COURSE_SCENES (hw2: $RTLAB_COURSE_SCENES_HW2);
                                       # "hw2:spheres.json" names another homework's scene
    scenes = ["demo.json"]             # relative to experiments/scenes
    generated = ["instances --copies 1000"]   # experiments/generate.py arguments, written under build/generated
    repetitions = 5
    reference = "course"               # or "variant:NAME"
    own_reference = "variant:NAME"     # with reference = "course": what own and generated scenes are checked against
    columns = ["build_ms", "accel.bytes"]   # more table columns per variant: build_ms or --stats names
    layout = "long"                    # a row per scene and variant (default "wide": a row per scene)
    kind = "frames"                    # sequences instead of images (default "images"): each generated entry
                                       # (e.g. "orbit --frames 60") or scenes glob ("anim/*.json") is one
                                       # sequence, rendered in one run and frame by frame alone;
                                       # or "cheapest": per scene, the fastest knob setting within
    tolerance = "mae=0.5,px8=0.2"      # this of the reference (python/rtlab/cheapest.py), on top of the
                                       # one [[variant]]'s settings
    search = "exhaustive"              # cheapest: auto (default), greedy or exhaustive
    knobs = ["scale", "max_depth"]     # cheapest: the knobs searched (default all)
                                       # kind = "convergence": each variant (a sampler, adaptive target, ...)
                                       # at 1, 4, 16, ... samples against a converged image of rtlab's own
    max_spp = 400                      # convergence: the largest sample count (default: beyond x NumSamples)
    beyond = 4                         # convergence: the largest count over NumSamples when max_spp is unset
    factor = 16                        # convergence: the converged image's samples over NumSamples
    baseline = "mesh-aabb"             # speed-ups are against this variant
    [[variant]]
    name = "mesh-aabb"
    accel = "mesh-aabb"                # any render setting but stats and allow_unsupported (the
                                       # harness's): `python3 -m rtlab.settings_doc` lists them, keys
                                       # with _ for - (render: wavefront or recursive; packet: bench;
                                       # rebuild, refit_limit: a frames experiment's sequences)
"""
import os
import re
import shlex
import subprocess
import sys
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from .scene import settings

# The render settings a variant may set: the library's table (rtlab.h,
# src/api/settings.c), keys with _ for -, but those the harness sets itself
# (statistics on for the columns that need them; unsupported scenes are
# refused, never rendered, in an experiment).
HARNESS_OWNS = {"stats", "allow_unsupported"}
SETTINGS = {key.replace("-", "_") for key, _, _ in settings()} - HARNESS_OWNS
KINDS = ("images", "frames", "cheapest", "convergence", "stability")
# The settings rtlab.cheapest searches: those that change the image for speed.
KNOBS = ("scale", "max_depth", "cull", "fast_math", "tri_test", "offset", "precision", "spp", "sampler", "adaptive",
         "light_samples", "texture_filter", "env_sampler", "nee", "mis", "roulette", "min_depth", "splitting")
ROOT = Path(__file__).resolve().parent.parent.parent
OWN_SCENES = ROOT / "experiments" / "scenes"
GENERATED = ROOT / "build" / "generated"
# The course's homework folders: the environment variable, and the default
# beside the checkout.
COURSES = {"hw1": "RTLAB_COURSE_SCENES", "hw2": "RTLAB_COURSE_SCENES_HW2", "hw3": "RTLAB_COURSE_SCENES_HW3",
           "hw4": "RTLAB_COURSE_SCENES_HW4", "hw5": "RTLAB_COURSE_SCENES_HW5"}


class ConfigError(ValueError):
    """A malformed config; the message names the file and the key."""


@dataclass
class Variant:
    name: str
    settings: dict
    gate_pct: float = 0.0  # % of pixels allowed off against a variant reference
    optional: bool = False  # skipped when its accelerator is not built in


@dataclass
class Config:
    path: Path
    name: str
    title: str
    course_scenes: list
    scenes: list
    variants: list
    repetitions: int
    reference: str
    baseline: str
    notes: str = ""
    course: str = "hw1"
    generated: list = field(default_factory=list)
    own_reference: str = ""
    columns: list = field(default_factory=list)
    layout: str = "wide"
    kind: str = "images"
    tolerance: str = "mae=0.5,px8=0.2"
    search: str = "auto"
    knobs: list = field(default_factory=list)
    extra: dict = field(default_factory=dict)
    max_spp: int = 0  # convergence: 0 means beyond x each camera's NumSamples
    factor: int = 16
    beyond: float = 4.0

    def reference_for(self, scene_is_course):
        """What a scene's images are checked against: the course's image,
        or a variant's render."""
        return self.reference if scene_is_course or self.reference != "course" else self.own_reference

    def variant(self, name):
        return next(v for v in self.variants if v.name == name)


def parse_tolerance(text):
    """"mae=0.5,px8=0.2" -> {"mae": 0.5, "px8": 0.2}; a missing one is unbounded."""
    tol = {"mae": float("inf"), "px8": float("inf")}
    for part in filter(None, (p.strip() for p in text.split(","))):
        key, _, value = part.partition("=")
        if key not in tol:
            raise ConfigError(f"'{key}' is not one of: mae, px8")
        try:
            tol[key] = float(value)
        except ValueError:
            raise ConfigError(f"{key}: '{value}' is not a number") from None
        if not tol[key] >= 0:
            raise ConfigError(f"{key}: must be at least 0")
    return tol



def _get(d, key, kind, where, path, default=None, required=False):
    if key not in d:
        if required:
            raise ConfigError(f"{path}: {where}{key}: missing required key")
        return default
    value = d[key]
    if not isinstance(value, kind) or (kind is int and isinstance(value, bool)):
        names = kind.__name__ if isinstance(kind, type) else " or ".join(k.__name__ for k in kind)
        raise ConfigError(f"{path}: {where}{key}: expected {names}, got {type(value).__name__} {value!r}")
    return value


def _variant(v, i, path):
    where = f"variant[{i}]."
    if not isinstance(v, dict):
        raise ConfigError(f"{path}: variant[{i}]: expected a table")
    name = _get(v, "name", str, where, path, required=True)
    unknown = set(v) - SETTINGS - {"name", "gate_pct", "optional"}
    if unknown:
        raise ConfigError(f"{path}: {where}{sorted(unknown)[0]}: unknown key (valid: name, gate_pct, optional, "
                          f"{', '.join(sorted(SETTINGS))})")
    settings = {k: v[k] for k in SETTINGS if k in v}
    for k, val in settings.items():
        if not isinstance(val, (str, int, float)) or isinstance(val, bool):
            raise ConfigError(f"{path}: {where}{k}: expected a string or a number, got {val!r}")
    gate = _get(v, "gate_pct", (int, float), where, path, default=0.0)
    return Variant(name, settings, float(gate), _get(v, "optional", bool, where, path, default=False))


def load(path):
    path = Path(path)
    try:
        with open(path, "rb") as f:
            data = tomllib.load(f)
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"{path}: {e}") from None
    except OSError as e:
        raise ConfigError(f"{path}: {e.strerror}") from None
    known = {"name", "title", "course", "course_scenes", "scenes", "generated", "variant", "repetitions", "reference",
             "own_reference", "baseline", "notes", "columns", "layout", "kind", "tolerance", "search", "knobs",
             "max_spp", "factor", "beyond"}
    unknown = set(data) - known
    if unknown:
        raise ConfigError(f"{path}: {sorted(unknown)[0]}: unknown key (valid: {', '.join(sorted(known))})")
    variants = _get(data, "variant", list, "", path, required=True)
    if not variants:
        raise ConfigError(f"{path}: variant: needs at least one [[variant]]")
    variants = [_variant(v, i, path) for i, v in enumerate(variants)]
    names = [v.name for v in variants]
    if len(set(names)) != len(names):
        raise ConfigError(f"{path}: variant: names must be unique, got {names}")
    course = _get(data, "course_scenes", list, "", path, default=[])
    own = _get(data, "scenes", list, "", path, default=[])
    generated = _get(data, "generated", list, "", path, default=[])
    for key, lst in (("course_scenes", course), ("scenes", own), ("generated", generated)):
        for i, s in enumerate(lst):
            if not isinstance(s, str):
                raise ConfigError(f"{path}: {key}[{i}]: expected a string, got {s!r}")
    kind = _get(data, "kind", str, "", path, default="images")
    if kind == "stability" and (course or own or generated):
        raise ConfigError(f"{path}: scenes: a stability experiment renders the adversarial scenes of "
                          f"experiments/stability, which it generates; it takes no scene lists")
    if not course and not own and not generated and kind != "stability":
        raise ConfigError(f"{path}: scenes: needs course_scenes, scenes or generated")
    columns = _get(data, "columns", list, "", path, default=[])
    for i, c in enumerate(columns):
        if not isinstance(c, str):
            raise ConfigError(f"{path}: columns[{i}]: expected a string, got {c!r}")
    layout = _get(data, "layout", str, "", path, default="wide")
    if layout not in ("wide", "long"):
        raise ConfigError(f"{path}: layout: expected \"wide\" or \"long\", got {layout!r}")
    if kind not in KINDS:
        raise ConfigError(f"{path}: kind: expected one of {', '.join(KINDS)}, got {kind!r}")
    if kind == "frames" and course:
        raise ConfigError(f"{path}: course_scenes: a frames experiment renders sequences (generated or scenes "
                          f"globs); the course has none")
    homework = _get(data, "course", str, "", path, default="hw1")
    if homework not in COURSES:
        raise ConfigError(f"{path}: course: expected one of {', '.join(COURSES)}, got {homework!r}")
    reps = _get(data, "repetitions", int, "", path, default=3)
    if reps < 1:
        raise ConfigError(f"{path}: repetitions: must be at least 1, got {reps}")
    tolerance = _get(data, "tolerance", str, "", path, default="mae=0.5,px8=0.2")
    search = _get(data, "search", str, "", path, default="auto")
    if search not in ("auto", "greedy", "exhaustive"):
        raise ConfigError(f"{path}: search: expected auto, greedy or exhaustive, got {search!r}")
    knobs = _get(data, "knobs", list, "", path, default=[])
    for i, k in enumerate(knobs):
        if k not in KNOBS:
            raise ConfigError(f"{path}: knobs[{i}]: {k!r} is not one of: {', '.join(KNOBS)}")
    if kind == "cheapest":
        try:
            parse_tolerance(tolerance)
        except ConfigError as e:
            raise ConfigError(f"{path}: tolerance: {e}") from None
        if len(variants) != 1:
            raise ConfigError(f"{path}: variant: a cheapest experiment searches the knobs on top of one "
                              f"[[variant]]'s settings, got {len(variants)}")
    # A frame is checked against its scene rendered alone: the only
    # reference a sequence has; the cheapest search against the course's
    # image (or, for other scenes, the render at the defaults).
    frames = kind == "frames"
    reference = _get(data, "reference", str, "", path,
                     default={"frames": "alone", "cheapest": "course", "convergence": "converged",
                              "stability": "robust"}.get(kind),
                     required=kind == "images")
    max_spp = _get(data, "max_spp", int, "", path, default=0)
    factor = _get(data, "factor", int, "", path, default=16)
    beyond = float(_get(data, "beyond", (int, float), "", path, default=4))
    if kind == "convergence":
        if reference != "converged":
            raise ConfigError(f"{path}: reference: a convergence experiment measures each render against a "
                              f"converged image of rtlab's own: expected \"converged\", got {reference!r}")
        for key, value, least in (("max_spp", max_spp, 0), ("factor", factor, 1), ("beyond", beyond, 1)):
            if value < least:
                raise ConfigError(f"{path}: {key}: must be at least {least}, got {value}")
    elif reference == "converged":
        raise ConfigError(f"{path}: reference: \"converged\" is a convergence experiment's (kind = \"convergence\")")
    if (kind == "stability") != (reference == "robust"):
        raise ConfigError(f"{path}: reference: a stability experiment holds each method to the robust one "
                          f"(naive / watertight / scaled) and only it: \"robust\", got {reference!r}")
    if kind == "cheapest" and reference != "course":
        raise ConfigError(f"{path}: reference: a cheapest experiment compares with the course's image (other "
                          f"scenes: the render at the defaults): expected \"course\", got {reference!r}")
    if frames and reference != "alone":
        raise ConfigError(f"{path}: reference: a frames experiment checks each frame against its scene rendered "
                          f"alone: expected \"alone\", got {reference!r}")
    if kind in ("images", "cheapest") and reference != "course" and not (reference.startswith("variant:")
                                                                           and reference[8:] in names):
        raise ConfigError(f"{path}: reference: expected \"course\" or \"variant:NAME\" with NAME one of {names}, "
                          f"got {reference!r}")
    own_reference = _get(data, "own_reference", str, "", path, default="")
    if own_reference and not (own_reference.startswith("variant:") and own_reference[8:] in names):
        raise ConfigError(f"{path}: own_reference: expected \"variant:NAME\" with NAME one of {names}, "
                          f"got {own_reference!r}")
    if reference == "course" and (own or generated) and not own_reference and kind == "images":
        raise ConfigError(f"{path}: reference: \"course\" needs course references, but scenes or generated lists "
                          f"other scenes (give own_reference)")
    baseline = _get(data, "baseline", str, "", path, default=names[0])
    if baseline not in names:
        raise ConfigError(f"{path}: baseline: {baseline!r} is not a variant (valid: {', '.join(names)})")
    return Config(path, _get(data, "name", str, "", path, required=True),
                  _get(data, "title", str, "", path, default=""), course, own, variants, reps, reference, baseline,
                  _get(data, "notes", str, "", path, default=""), homework, generated, own_reference, columns, layout,
                  kind, tolerance, search, knobs, max_spp=max_spp, factor=factor, beyond=beyond)


def course_dir(override=None, homework="hw1"):
    """A homework's course folder: override, its environment variable, or
    ../shared/scenes/course/HW beside the checkout."""
    d = override or os.environ.get(COURSES[homework])
    return Path(d) if d else ROOT.parent / "shared" / "scenes" / "course" / homework


def generate(args, log=print, folder=None):
    """Runs experiments/generate.py with args (a string) into folder
    (default build/generated), unless its scene is there already; returns
    the scene's path."""
    folder = folder or GENERATED
    argv = [sys.executable, str(ROOT / "experiments" / "generate.py"), *shlex.split(args), "-o", str(folder)]
    name = subprocess.run(argv + ["--name-only"], capture_output=True, text=True, check=True).stdout.strip()
    path = folder / name
    if not path.exists():
        log(f"generating {args} -> {path}")
        subprocess.run(argv, capture_output=True, text=True, check=True)
    return path


def scene_list(config, course_override=None, log=print):
    """[(label, scene path, reference folder or None)] in config order."""
    out = []
    cdir = course_dir(course_override, config.course)
    for entry in config.course_scenes:
        hw, _, s = entry.rpartition(":")
        hw = hw or config.course
        if hw not in COURSES:
            raise ConfigError(f"{config.path}: course_scenes: {entry}: '{hw}' is not one of {', '.join(COURSES)}")
        d = cdir if hw == config.course else course_dir(None, hw)
        p = d / s
        if not p.exists():
            raise ConfigError(f"{config.path}: course_scenes: {entry}: not found under {d} "
                              f"(set {COURSES[hw]}" + (" or --course-scenes)" if hw == config.course else ")"))
        label = s.removesuffix(".json") if hw == config.course else f"{hw}/{s.removesuffix('.json')}"
        out.append((label, p, d / "ref" / Path(s).parent))
    for s in config.scenes:
        p = OWN_SCENES / s
        if not p.exists():
            raise ConfigError(f"{config.path}: scenes: {s}: not found under {OWN_SCENES}")
        out.append((s.removesuffix(".json"), p, None))
    for g in config.generated:
        try:
            p = generate(g, log)
        except subprocess.CalledProcessError as e:
            raise ConfigError(f"{config.path}: generated: {g!r}: {e.stderr.strip().splitlines()[-1:]}") from None
        out.append((p.stem, p, None))
    return out


def sequence_list(config, log=print):
    """[(label, [frame paths in order])] of a frames experiment: each
    generated entry written into a folder of its own (so that two frame
    counts of one mesh do not mix), each scenes entry a glob under
    experiments/scenes."""
    out = []
    for pattern in config.scenes:
        paths = sorted(OWN_SCENES.glob(pattern))
        if not paths:
            raise ConfigError(f"{config.path}: scenes: {pattern}: no scene matches under {OWN_SCENES}")
        out.append((pattern, paths))
    for g in config.generated:
        folder = GENERATED / "sequences" / re.sub(r"[^A-Za-z0-9]+", "-", g).strip("-")
        try:
            generate(g, log, folder)
        except subprocess.CalledProcessError as e:
            raise ConfigError(f"{config.path}: generated: {g!r}: {e.stderr.strip().splitlines()[-1:]}") from None
        out.append((g, sorted(folder.glob("*.json"))))
    return out
