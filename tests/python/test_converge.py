"""rtlab.converge: error against a converged image, falling with the samples."""
import json
import math

import pytest

from rtlab import converge

from conftest import ROOT

SAMPLED = ROOT / "experiments" / "scenes" / "demo_sampled.json"


def test_sample_counts_go_up_by_four_to_the_largest_through_the_scenes_own():
    assert converge.sample_counts(100, 400) == [1, 4, 16, 64, 100, 256, 400]
    assert converge.sample_counts(900, 900) == [1, 4, 16, 64, 256, 900]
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


CONVERGENCE = """
name = "conv"
scenes = ["demo_sampled.json"]
kind = "convergence"
max_spp = 4
factor = 2
repetitions = 1
[[variant]]
name = "stratified"
sampler = "stratified"
[[variant]]
name = "sobol, adaptive"
sampler = "sobol"
adaptive = 3
adaptive_min = 2
"""


def test_a_convergence_experiment_writes_each_variants_error_at_each_count(tmp_path):
    from rtlab import ablate
    (tmp_path / "conv.toml").write_text(CONVERGENCE)
    out = tmp_path / "out"
    assert ablate.main([str(tmp_path / "conv.toml"), "--out", str(out), "--quiet"]) == 0
    rows = json.loads((out / "results.json").read_text())["rows"]
    assert [(r["variant"], r["spp"]) for r in rows] == [("stratified", 1), ("stratified", 4),
                                                         ("sobol, adaptive", 1), ("sobol, adaptive", 4)]
    assert all(r["rmse"] > 0 and r["converged_spp"] == 32 and r["reference_rmse"] is None for r in rows)
    assert rows[3]["mean_spp"] < 4 and rows[1]["mean_spp"] == 4
    header = (out / "results.csv").read_text().splitlines()[0].split(",")
    assert header[:6] == ["scene", "variant", "spp", "mean_spp", "render_ms", "rmse"]
    assert "| demo_sampled | sobol, adaptive |" in (out / "table.md").read_text()


def test_adaptive_at_equal_error_finds_a_target_no_worse_than_uniform(tmp_path):
    r = converge.adaptive_at_equal_error(SAMPLED, sampler="sobol", cap=4, adaptive_min=4, factor=2, steps=1,
                                         settings={"accel": "bvh-sah"}, cache_dir=tmp_path, log=lambda *_: None)
    assert r["own_spp"] == 16 and r["cap_spp"] == 64 and len(r["tried"]) >= 2
    assert r["target"] is not None and r["adaptive_rmse"] <= r["uniform_rmse"] and r["adaptive_mae"] <= r["uniform_mae"]
    # The search keeps the largest target that reached uniform's error.
    assert all(t[2] > r["uniform_rmse"] or t[3] > r["uniform_mae"] for t in r["tried"] if t[0] > r["target"])
