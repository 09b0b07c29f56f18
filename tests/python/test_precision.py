"""precision double: the same core compiled with rtl_real = double
(librtlab_double), reached through the precision setting."""
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import rtlab
import rtlab.compare
from rtlab import config

from conftest import ROOT

DEMO = ROOT / "experiments" / "scenes" / "demo_small.json"
BUILD = Path(os.environ.get("RTLAB_BUILD_DIR", ROOT / "build"))


def render(path, **settings):
    with rtlab.Scene.load(path) as s:
        return rtlab.compare.to_bytes(s.render(accel="bvh-sah", **settings))


def test_float_is_the_default_precision_and_changes_no_byte():
    assert np.array_equal(render(DEMO, precision="float"), render(DEMO))


def test_double_renders_the_demo_as_float_does_but_for_rounding():
    single, double = render(DEMO), render(DEMO, precision="double")
    d = rtlab.compare.diff(double, single)
    assert d["mae"] < 0.5 and d["pct_off"] < 1.0


def test_double_builds_its_own_structure_with_double_boxes():
    with rtlab.Scene.load(DEMO) as s:
        s.commit(accel="bvh-sah")
        single = s.stats()
        s.commit(accel="bvh-sah", precision="double")
        double = s.stats()
    assert double["accel.nodes"] == single["accel.nodes"]
    assert double["accel.bytes"] > 1.5 * single["accel.bytes"]  # 56-byte nodes against 32


def test_a_structure_with_float_kernels_is_refused_in_double_by_name():
    float_only = [a for a in ("bvh-wide", "embree") if a in rtlab.accelerators()]
    if not float_only:
        pytest.skip("neither bvh-wide nor embree is built in")
    with rtlab.Scene.load(DEMO) as s, pytest.raises(rtlab.RtlabError,
                                                    match=f"precision double: accel '{float_only[0]}' runs in float"):
        s.render(accel=float_only[0], precision="double")


def test_auto_in_double_picks_a_structure_the_double_core_has():
    with rtlab.Scene.load(DEMO) as s:
        s.commit(accel="auto", precision="double")
        assert "bvh-wide" not in s.accel_note and s.accel_note.startswith("auto chose")


def test_a_sequence_in_double_reuses_its_structure(tmp_path):
    frames = tmp_path / "orbit"
    subprocess.run([sys.executable, str(ROOT / "experiments" / "generate.py"), "orbit", "--frames", "2",
                    "--triangles", "300", "-o", str(frames)], check=True, capture_output=True)
    first, second = sorted(frames.glob("*-f*.json"))
    with rtlab.Scene.load(first) as a:
        a.render(accel="bvh-sah", precision="double")
        with rtlab.Scene.load_next(a, second) as b:
            img = rtlab.compare.to_bytes(b.render(accel="bvh-sah", precision="double"))
            assert b.reused
    assert np.array_equal(img, render(second, precision="double"))


def test_the_double_library_exports_no_name_of_the_float_one():
    lib = next(BUILD.glob("librtlab_double.so*"), None)
    if lib is None:
        pytest.skip(f"no librtlab_double.so under {BUILD}")
    names = subprocess.run(["nm", "-D", "--defined-only", str(lib)], capture_output=True, text=True).stdout.split()
    assert not [n for n in names if n.startswith("rtl_")]
    assert "rtld_render" in names


def course_scenes():
    out = []
    for hw in ("hw1", "hw2"):
        d = config.course_dir(None, hw)
        out += [(d, p) for p in sorted(d.rglob("*.json")) if "ref" not in p.relative_to(d).parts]
    return out


@pytest.mark.parametrize("scene", [p for _, p in course_scenes()] or [None],
                         ids=lambda p: "absent" if p is None else f"{p.parent.name}/{p.stem}")
def test_double_matches_float_and_each_course_reference_within_the_conformance_gate(scene):
    if scene is None:
        pytest.skip("course scenes not found (../shared/scenes/course or $RTLAB_COURSE_SCENES)")
    root = next(d for d, p in course_scenes() if p == scene)
    with rtlab.Scene.load(scene) as s:
        for cam in s.cameras:
            ref = rtlab.compare.read_image(root / "ref" / scene.relative_to(root).parent / cam.image_name)
            single = rtlab.compare.to_bytes(s.render(cam.index, accel="bvh-sah"))
            double = rtlab.compare.to_bytes(s.render(cam.index, accel="bvh-sah", precision="double"))
            for against in (ref, single):
                d = rtlab.compare.diff(double, against)
                assert d["mae"] <= 1.0 and d["pct_off"] <= 1.0, (cam.image_name, d)


@pytest.mark.parametrize("accel", ["mesh-aabb", "bvh-median", "bvh-sah", "bvh-lbvh", "bvh-sbvh", "grid", "kdtree"])
def test_every_structure_of_the_double_core_renders_naives_image(accel):
    with rtlab.Scene.load(DEMO) as s:
        want = rtlab.compare.to_bytes(s.render(accel="naive", precision="double"))
        assert np.array_equal(rtlab.compare.to_bytes(s.render(accel=accel, precision="double")), want)


def hw3_scenes():
    d = config.course_dir(None, "hw3")
    return sorted(p for p in d.rglob("*.json") if "ref" not in p.relative_to(d).parts)


@pytest.mark.parametrize("scene", hw3_scenes() or [None], ids=lambda p: "absent" if p is None else p.stem)
def test_double_renders_each_hw3_scene_within_the_noise_gate_of_float(scene):
    """Few samples, half size: double draws float's random numbers, so it is
    held to float's render of the same seed, within the two seeds' noise."""
    if scene is None:
        pytest.skip("HW3 course scenes not found (../shared/scenes/course/hw3 or $RTLAB_COURSE_SCENES_HW3)")
    few = {"accel": "bvh-sah", "spp": "4", "scale": "0.5"}
    with rtlab.Scene.load(scene) as s:
        single = rtlab.compare.to_bytes(s.render(**few))
        double = [rtlab.compare.to_bytes(s.render(**few, precision="double", seed=k)) for k in (1, 2)]
    g = rtlab.compare.noise_gate(double[0], double[1], single)
    assert g["passed"], g["why"]
