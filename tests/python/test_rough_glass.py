"""Rough glass blurs what is seen through it: the course's Roughness
perturbs the refracted direction as it does the reflected one
(normalize(t + roughness * ((xi1 - 1/2) u + (xi2 - 1/2) v)), u and v
perpendicular to t, at every interface a ray crosses). On rtlab's own
scene (experiments/scenes/rough_glass.json: a plate of index 1.5 and
roughness 0.1 square before the edge of a white backdrop), the edge's
profile across the image is held to the one an independent numpy model of
the same formula predicts (camera, Snell's law at both faces, the
perturbation at each), and a sharp edge would be far from it."""
import functools
from pathlib import Path

import numpy as np

import rtlab

ROOT = Path(__file__).resolve().parents[2]
SCENE = ROOT / "experiments" / "scenes" / "rough_glass.json"

# The scene's numbers (rough_glass.json).
LEFT, RIGHT, BOTTOM, TOP, NEAR, WIDTH, HEIGHT = -0.2, 0.2, -0.05, 0.05, 2.0, 128, 32
FRONT_Z, BACK_Z, BACKDROP_Z, ETA, ROUGHNESS = -3.0, -3.2, -4.5, 1.5, 0.1


def refract(d, n, eta_ratio):
    """Snell's law for unit rows d travelling against unit normals n."""
    cos_i = -(d * n).sum(axis=1, keepdims=True)
    cos_t = np.sqrt(1.0 - eta_ratio ** 2 * (1.0 - cos_i ** 2))
    return eta_ratio * d + (eta_ratio * cos_i - cos_t) * n


def perturb(t, rng):
    """The course's glossy perturbation of unit rows t; u, v by its usual
    construction (t with its smallest component set to 1, crossed)."""
    tp = t.copy()
    tp[np.arange(len(t)), np.abs(t).argmin(axis=1)] = 1.0
    u = np.cross(t, tp)
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    v = np.cross(t, u)
    xi = rng.random((len(t), 2)) - 0.5
    d = t + ROUGHNESS * (xi[:, :1] * u + xi[:, 1:] * v)
    return d / np.linalg.norm(d, axis=1, keepdims=True)


@functools.lru_cache(maxsize=None)
def predicted_profile(per_column=50000, seed=1):
    """The share of each column's camera rays that reach the white half
    (x < 0) of the backdrop through the plate."""
    rng = np.random.default_rng(seed)
    out = np.empty(WIDTH)
    z = np.array([[0.0, 0.0, 1.0]])
    for i in range(WIDTH):
        jit = rng.random((per_column, 2))
        x = LEFT + (RIGHT - LEFT) * (i + jit[:, 0]) / WIDTH
        y = TOP - (TOP - BOTTOM) * (rng.integers(0, HEIGHT, per_column) + jit[:, 1]) / HEIGHT
        d = np.stack([x, y, np.full(per_column, -NEAR)], axis=1)
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        p = d * (FRONT_Z / d[:, 2:])
        d = perturb(refract(d, z, 1.0 / ETA), rng)
        p = p + d * ((BACK_Z - p[:, 2:]) / d[:, 2:])
        d = perturb(refract(d, z, ETA), rng)
        p = p + d * ((BACKDROP_Z - p[:, 2:]) / d[:, 2:])
        out[i] = (p[:, 0] < 0.0).mean()
    return out


def measured_profile(**settings):
    """rtlab's image of the scene, each column's mean red over the rows,
    over the mean of the first ten columns (all white, seen through the
    plate's Fresnel transmittance)."""
    with rtlab.Scene.load(SCENE) as scene:
        img = np.array(scene.render(**settings))
    col = img[:, :, 0].mean(axis=0)
    return col / col[:10].mean()


def test_what_is_seen_through_rough_glass_is_blurred_as_the_formula_predicts():
    got, want = measured_profile(), predicted_profile()
    # Noise leaves about 0.015 between the two; a roughness 20 % off is 0.055 away.
    assert np.abs(got - want).max() < 0.03, np.round(np.c_[got, want], 3).tolist()


def test_the_edge_blur_is_the_roughness_not_the_pixel():
    # The same plate without its roughness shows the edge within two pixels.
    sharp = measured_profile(stage="dielectric")
    want = predicted_profile()
    assert ((sharp > 0.02) & (sharp < 0.98)).sum() <= 2
    assert np.abs(sharp - want).max() > 0.3
