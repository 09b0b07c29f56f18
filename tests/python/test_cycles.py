"""Homework 6's path tracer against an independent one: our Cornell box
(a LightMesh ceiling light, diffuse walls, a mirror and a glass sphere)
rendered by Blender's Cycles at 1024 samples (experiments/cycles.py says
how the scene maps), and by rtlab with two seeds, held to HW3's noise
gate. Skips by name where Debian's `blender` is not installed."""
import shutil
import sys

import numpy as np
import pytest

import rtlab
from conftest import ROOT
from rtlab import compare

sys.path.insert(0, str(ROOT / "experiments"))
import cycles  # noqa: E402
import pathtraced as pt  # noqa: E402

RES, SPP, CYCLES_SAMPLES = 64, 256, 1024

pytestmark = pytest.mark.skipif(shutil.which("blender") is None,
                                reason="Blender (Debian's blender) is not installed: no Cycles to compare with")


@pytest.fixture(scope="module")
def cornell(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("cycles")
    scene = pt.cornell(res=(RES, RES), spp=SPP)
    ref = cycles.render(scene, tmp / "cycles.exr", RES, CYCLES_SAMPLES, seed=1)
    with rtlab.Scene.load(str(pt.write_scene(tmp / "cornell.json", scene))) as s:
        yield s, compare.to_bytes(ref)


def gate(scene, ref, **settings):
    a, b = (compare.to_bytes(np.asarray(scene.render(seed=k, **settings))) for k in (1, 2))
    return compare.noise_gate(a, b, ref)


def test_rtlab_matches_cycles_within_the_noise_gate(cornell):
    scene, ref = cornell
    g = gate(scene, ref)
    assert g["passed"], g["why"]


def test_the_gate_against_cycles_sees_a_wrong_estimator(cornell):
    """The check can fail: light counted twice is outside it."""
    scene, ref = cornell
    g = gate(scene, ref, bug="mis-double-count")
    assert not g["passed"], g
