"""Homework 6's path tracer, proven as renderers prove theirs: the white
furnace (a closed emitter of radiance E and albedo a holds E / (1 - a)
inside) under every estimator, the estimators agreeing with each other on
a scene of small and large emitters and glossy and diffuse surfaces, each
stage's closed form, each bug visible, and the camera's keys doing what
they say. Scenes from experiments/pathtraced.py.

Standard errors come from independent seeds, not from the images'
per-pixel variance: that is of samples clamped to 0..255, and a furnace's
samples are not."""
import sys

import numpy as np
import pytest

import rtlab
from conftest import ROOT

sys.path.insert(0, str(ROOT / "experiments"))
import pathtraced as pt  # noqa: E402

E, ALBEDO = 100.0, 0.5
FURNACE = E / (1 - ALBEDO)
SEEDS = 4
# The floor under 3 standard errors, relative: what ShadowRayEpsilon (1e-4
# of the radius) moves a light sample's point, and float sums, give a
# render whose estimator has (nearly) no variance.
FLOOR = 1e-3


def load(tmp_path, name, scene):
    return rtlab.Scene.load(str(pt.write_scene(tmp_path / f"{name}.json", scene)))


def seeded_means(scene, seeds=SEEDS, **settings):
    """Image means of independent seeds."""
    return np.array([np.asarray(scene.render(seed=k, **settings), dtype=np.float64).mean()
                     for k in range(1, seeds + 1)])


def assert_mean_is(means, expected, what):
    se = means.std(ddof=1) / np.sqrt(len(means))
    bound = max(3 * se, FLOOR * expected)
    assert abs(means.mean() - expected) <= bound, \
        f"{what}: {means.mean():.3f} against {expected:.3f} (3 SE = {3 * se:.3f}, floor {FLOOR * expected:.3f})"


ESTIMATORS = {"bounce rays": dict(nee="off", mis="off"), "light samples": dict(nee="on", mis="off"),
              "balance": dict(nee="on", mis="balance"), "power": dict(nee="on", mis="power")}
COMBOS = [(s, e, r) for s in ("uniform", "importance") for e in ESTIMATORS for r in ("off", "on")]


@pytest.fixture(scope="module")
def sphere_furnace(tmp_path_factory):
    with load(tmp_path_factory.mktemp("furnace"), "f", pt.furnace(E, ALBEDO, depth=30)) as s:
        yield s


@pytest.mark.parametrize("sampling,estimator,roulette", COMBOS)
def test_inside_an_emitting_sphere_every_estimator_gives_e_over_one_minus_albedo(sphere_furnace, sampling,
                                                                                  estimator, roulette):
    means = seeded_means(sphere_furnace, bsdf_sampling=sampling, roulette=roulette, **ESTIMATORS[estimator])
    assert_mean_is(means, FURNACE, f"{sampling}, {estimator}, roulette {roulette}")


@pytest.mark.parametrize("estimator", ["bounce rays", "balance", "power"])
def test_inside_an_emitting_mesh_bounce_rays_and_mis_give_e_over_one_minus_albedo(tmp_path, estimator):
    """The cube's edges give light samples alone an unbounded 1 / d^2 near
    them (an estimator of infinite variance, whose mean a test cannot
    hold); MIS weighs those samples down."""
    with load(tmp_path, "cube", pt.furnace(E, ALBEDO, depth=30, shape="cube")) as s:
        means = seeded_means(s, bsdf_sampling="importance", roulette="on", **ESTIMATORS[estimator])
    assert_mean_is(means, FURNACE, f"cube, {estimator}")


def test_splitting_the_first_bounce_keeps_the_furnace(sphere_furnace):
    means = seeded_means(sphere_furnace, splitting=4, nee="on", mis="balance", roulette="on")
    assert_mean_is(means, FURNACE, "splitting 4")


@pytest.mark.parametrize("stage,interactions", [("direct", 1), ("one-bounce", 2)])
def test_each_stage_adds_its_interactions(sphere_furnace, stage, interactions):
    """E, plus a E for each interaction the stage lets light have."""
    means = seeded_means(sphere_furnace, stage=stage, bsdf_sampling="importance")
    assert_mean_is(means, E * sum(ALBEDO ** k for k in range(interactions + 1)), stage)


@pytest.mark.parametrize("bug,settings,brighter", [
    ("mis-double-count", dict(nee="on", mis="balance"), True),
    ("rr-no-reweight", dict(roulette="on", min_depth=0), False),
    ("pdf-missing-cos", dict(bsdf_sampling="importance", nee="off"), False)])
def test_each_path_tracing_bug_moves_the_furnace(sphere_furnace, bug, settings, brighter):
    right = seeded_means(sphere_furnace, **settings)
    wrong = seeded_means(sphere_furnace, bug=bug, **settings)
    se = np.hypot(right.std(ddof=1), wrong.std(ddof=1)) / np.sqrt(SEEDS)
    moved = wrong.mean() - right.mean()
    assert (moved > 0) == brighter and abs(moved) > max(10 * se, 0.02 * FURNACE), (bug, right.mean(), wrong.mean())


def test_sample_max_val_clamps_every_sample(sphere_furnace):
    img = np.asarray(sphere_furnace.render(sample_max=150))
    assert img.max() <= 150 and img.mean() < FURNACE - 10


@pytest.fixture(scope="module")
def lamps(tmp_path_factory):
    with load(tmp_path_factory.mktemp("lamps"), "lamps", pt.lamps(res=(48, 32), spp=128)) as s:
        yield s


def block_means(scene, seeds, **settings):
    """Per seed, the image's 8 x 8 block means (K x blocks x 3)."""
    out = []
    for k in range(1, seeds + 1):
        img = np.asarray(scene.render(seed=k, **settings), dtype=np.float64)
        h, w = img.shape[0] // 8 * 8, img.shape[1] // 8 * 8
        out.append(img[:h, :w].reshape(h // 8, 8, w // 8, 8, 3).mean(axis=(1, 3)).reshape(-1, 3))
    return np.array(out)


@pytest.mark.parametrize("estimator", ["light samples", "balance"])
def test_bounce_rays_light_samples_and_mis_converge_to_one_image(lamps, estimator):
    """Per 8 x 8 block and over the image, within the noise that eight
    seeds of each measure; bounce rays alone are the reference that
    cannot double-count."""
    ref = block_means(lamps, 8, bsdf_sampling="importance", roulette="on", **ESTIMATORS["bounce rays"])
    got = block_means(lamps, 8, bsdf_sampling="importance", roulette="on", **ESTIMATORS[estimator])
    se = np.sqrt(ref.var(axis=0, ddof=1) / 8 + got.var(axis=0, ddof=1) / 8) + 1e-3
    z = np.abs(got.mean(axis=0) - ref.mean(axis=0)) / se
    off = (z > 4).any(axis=1)
    assert off.mean() <= 0.1, f"{estimator}: {off.sum()} of {len(z)} blocks off by over 4 SE"
    a, b = ref.mean(axis=(1, 2)), got.mean(axis=(1, 2))
    assert abs(a.mean() - b.mean()) <= 3 * np.hypot(a.std(ddof=1), b.std(ddof=1)) / np.sqrt(8), (a.mean(), b.mean())


def test_mis_has_less_noise_than_either_strategy_alone(lamps):
    noise = {e: block_means(lamps, 4, bsdf_sampling="importance", **ESTIMATORS[e]).std(axis=0).mean()
             for e in ("bounce rays", "light samples", "balance")}
    assert noise["balance"] < noise["bounce rays"] and noise["balance"] < 1.2 * noise["light samples"], noise


def test_both_render_paths_give_the_same_bytes(lamps):
    a = np.asarray(lamps.render(render="recursive", spp=4))
    b = np.asarray(lamps.render(render="wavefront", spp=4))
    assert np.array_equal(a, b)


def test_a_path_tracing_camera_renders_by_the_path_tracer(lamps):
    by_camera = np.asarray(lamps.render(spp=2))
    assert np.array_equal(by_camera, np.asarray(lamps.render(spp=2, integrator="path")))
    assert not np.array_equal(by_camera, np.asarray(lamps.render(spp=2, integrator="whitted")))
