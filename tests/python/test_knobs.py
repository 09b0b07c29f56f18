"""The settings that trade accuracy for speed (max-depth, fast-math,
scale): at their defaults they change nothing, and each, when set,
changes what it should and nothing else."""
import numpy as np
import pytest

import rtlab
import rtlab.compare

from conftest import ROOT

DEMO = ROOT / "experiments" / "scenes" / "demo_small.json"  # mirror, conductor, glass; depth 6


def render(**settings):
    with rtlab.Scene.load(DEMO) as s:
        img = rtlab.compare.to_bytes(s.render(accel="bvh-sah", **settings))
        return img, s.stats()


@pytest.fixture(scope="module")
def plain():
    return render()[0]


def test_the_knobs_at_their_defaults_change_no_byte(plain):
    img, _ = render(max_depth="scene", fast_math="off", scale="1")
    assert np.array_equal(img, plain)


def test_a_depth_cap_at_or_above_the_scenes_own_changes_nothing(plain):
    assert np.array_equal(render(max_depth=6)[0], plain) and np.array_equal(render(max_depth=50)[0], plain)


def test_depth_one_loses_the_reflections_of_reflections(plain):
    img, stats = render(max_depth=1, stats=True)
    _, full = render(stats=True)
    assert not np.array_equal(img, plain)
    # One bounce: every secondary ray is a camera ray's own reflection or
    # refraction, so there are fewer of them than at depth 6.
    secondary = lambda s: s["render.rays.reflection"] + s["render.rays.refraction"]
    assert 0 < secondary(stats) < secondary(full)


def test_depth_zero_shades_with_no_reflection_or_refraction_at_all():
    _, stats = render(max_depth=0, stats=True)
    assert stats["render.rays.reflection"] == 0 and stats["render.rays.refraction"] == 0


def test_fast_math_changes_the_shading_a_little_but_not_what_the_camera_rays_hit(plain):
    img, stats = render(fast_math="on", stats=True)
    _, exact = render(stats=True)
    assert not np.array_equal(img, plain)
    assert rtlab.compare.diff(img, plain)["mae"] < 0.5
    assert stats["render.rays.primary"] == exact["render.rays.primary"]
    assert np.array_equal(render(stage="hit", fast_math="on")[0], render(stage="hit")[0])


def test_half_scale_traces_a_quarter_of_the_pixels_and_returns_the_cameras_size(plain):
    img, stats = render(scale=0.5, stats=True)
    h, w = plain.shape[:2]
    assert img.shape == plain.shape
    assert stats["render.rays.primary"] == round(w * 0.5) * round(h * 0.5)
    assert 0 < rtlab.compare.diff(img, plain)["mae"] < 20


@pytest.mark.parametrize("key, value, message", [
    ("max_depth", "-1", "max-depth: '-1' is not 'scene' or a depth"),
    ("fast_math", "yes", "fast-math: 'yes' is not one of: off, on"),
    ("scale", "0", "scale: '0' is not a resolution scale"),
    ("scale", "2", "scale: '2' is not a resolution scale"),
])
def test_a_bad_knob_value_is_refused_by_name(key, value, message):
    with rtlab.Scene.load(DEMO) as s, pytest.raises(rtlab.RtlabError, match=message):
        s.render(**{key: value})
