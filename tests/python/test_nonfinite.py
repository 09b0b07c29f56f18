"""NaN and infinite samples: counted per render (Image.nonfinite, the
render.nonfinite_samples statistic, the ablation's nonfinite column, which
fails the gate), never left to turn a pixel black or white unseen; and the
degenerate inputs that could make them (a zero-area triangle under smooth
shading, vertex normals that sum to zero) make none under any structure."""
from pathlib import Path

import numpy as np
import pytest

import rtlab

SCENES = Path(__file__).resolve().parents[2] / "experiments" / "scenes"
STRUCTURES = [a for a in rtlab.accelerators() if a != "auto"]


def test_light_that_sums_past_a_float_is_counted_as_nonfinite_samples():
    with rtlab.Scene.load(SCENES / "overflow_lights.json") as s:
        img = s.render(accel="bvh-sah")
    assert img.nonfinite > 0 and np.isfinite(img).all()


def test_the_statistics_give_a_renders_nonfinite_samples():
    with rtlab.Scene.load(SCENES / "overflow_lights.json") as s:
        img = s.render(accel="bvh-sah", stats=True)
        assert s.stats()["render.nonfinite_samples"] == img.nonfinite > 0


@pytest.mark.parametrize("scene", ["degenerate_smooth.json", "zero_normal.json"])
@pytest.mark.parametrize("accel", STRUCTURES)
def test_a_degenerate_mesh_makes_no_nonfinite_sample(scene, accel):
    with rtlab.Scene.load(SCENES / scene) as s:
        for fast in ("off", "on"):
            img = s.render(accel=accel, fast_math=fast)
            assert img.nonfinite == 0 and np.isfinite(img).all() and img.max() > 0
