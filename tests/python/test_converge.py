"""rtlab.converge: error against a converged image, falling with the samples."""
import math

import pytest

from rtlab import converge

from conftest import ROOT

SAMPLED = ROOT / "experiments" / "scenes" / "demo_sampled.json"


def test_sample_counts_go_up_by_four_to_the_largest():
    assert converge.sample_counts(100, 400) == [1, 4, 16, 64, 256, 400]
    assert converge.sample_counts(16, 64) == [1, 4, 16, 64]


def test_slope_of_an_inverse_square_root_is_minus_one_half():
    counts = [1, 4, 16, 64]
    assert converge.slope(counts, [1 / math.sqrt(n) for n in counts]) == pytest.approx(-0.5)


@pytest.fixture(scope="module")
def measured(tmp_path_factory):
    return converge.run(SAMPLED, max_spp=16, factor=4, settings={"accel": "bvh-sah"},
                        cache_dir=tmp_path_factory.mktemp("converged"), log=lambda *_: None)


def test_every_sampler_converges_towards_the_converged_image(measured):
    rows, slopes, info = measured
    assert set(slopes) == set(converge.SAMPLERS) and info["converged_spp"] == 64
    for name, s in slopes.items():
        errors = [r["rmse"] for r in rows if r["sampler"] == name]
        assert errors[-1] < errors[0], name
        assert s < -0.2, (name, s)


def test_independent_samples_converge_at_about_one_over_root_n(measured):
    assert -0.8 < measured[1]["independent"] < -0.3


def test_the_converged_image_is_cached(tmp_path):
    kw = dict(max_spp=1, factor=2, samplers=["stratified"], settings={"accel": "bvh-sah"}, cache_dir=tmp_path,
              log=lambda *_: None)
    converge.run(SAMPLED, **kw)
    assert len(list(tmp_path.glob("demo_sampled-*-spp32.npy"))) == 1
