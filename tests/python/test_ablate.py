"""End to end: a small ablation on rtlab's own scenes, locally and on an
in-process Dask cluster."""
import json

import pytest

from rtlab import ablate, config, frames

from conftest import ROOT

CONFIG = """
name = "tiny"
title = "tiny ablation"
scenes = ["demo_small.json"]
repetitions = 2
reference = "variant:naive"
baseline = "naive"
[[variant]]
name = "naive"
accel = "naive"
[[variant]]
name = "bvh-sah"
accel = "bvh-sah"
threads = 1
[[variant]]
name = "cull all"
accel = "bvh-sah"
cull = "all"
[[variant]]
name = "embree"
accel = "embree"
gate_pct = 0.5
optional = true
"""


@pytest.fixture
def conf_path(tmp_path):
    p = tmp_path / "tiny.toml"
    p.write_text(CONFIG)
    return p


def test_ablation_times_every_variant_and_writes_results(conf_path, tmp_path):
    out = tmp_path / "out"
    status = ablate.main([str(conf_path), "--out", str(out), "--quiet"])
    rows = json.loads((out / "results.json").read_text())["rows"]
    by = {r["variant"]: r for r in rows}
    assert by["naive"]["identical_to_reference"] and by["bvh-sah"]["identical_to_reference"]
    assert all(len(r["render_ms"]) == 2 for r in rows)
    # Culling every ray changes the demo (open torus shadows): flagged.
    assert not by["cull all"]["gate_ok"]
    assert status == 2
    table = (out / "table.md").read_text()
    assert "| demo_small |" in table and "⚠" in table
    csv = (out / "results.csv").read_text().splitlines()
    assert csv[0].startswith("scene,variant,settings,threads,build_ms")
    assert len(csv) == 1 + len(rows)
    meta = json.loads((out / "results.json").read_text())["machine"]
    assert meta["cpu"] and "stats=" in meta["build"] and meta["git_revision"]
    assert (out / "images" / "bvh-sah" / "demo_small.png").exists()


def test_dask_cluster_gives_the_local_results(conf_path):
    distributed = pytest.importorskip("distributed")
    conf = config.load(conf_path)
    local = ablate.run(conf, ablate.local_runner, log=lambda *a: None)
    with distributed.LocalCluster(processes=False, n_workers=1, threads_per_worker=1,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        remote = ablate.run(config.load(conf_path), ablate.dask_runner(client), log=lambda *a: None)
    timing = ("render_ms", "render_ms_median", "build_ms")
    strip = lambda rows: [{**{k: v for k, v in r.items() if k not in timing},
                           "stats": {k: v for k, v in r["stats"].items() if k != "accel.build_ms"}} for r in rows]
    assert strip(remote) == strip(local)


FRAMES = """
name = "anim"
kind = "frames"
generated = ["orbit --frames 3 --triangles 300"]
repetitions = 1
[[variant]]
name = "bvh-sah"
accel = "bvh-sah"
[[variant]]
name = "auto"
accel = "auto"
"""


def test_a_frames_experiment_times_each_sequence_in_one_run_and_alone(tmp_path, monkeypatch):
    monkeypatch.setattr(config, "GENERATED", tmp_path / "generated")
    (tmp_path / "anim.toml").write_text(FRAMES)
    out = tmp_path / "out"
    assert ablate.main([str(tmp_path / "anim.toml"), "--out", str(out), "--quiet"]) == 0
    rows = json.loads((out / "results.json").read_text())["rows"]
    assert [r["variant"] for r in rows] == ["bvh-sah", "auto"]
    for r in rows:
        assert r["frames"] == 3 and r["reused"] == 2 and r["identical_frames"] == 3 and r["gate_ok"]
        assert len(r["sequence_ms"]) == len(r["alone_ms"]) == 1 and r["build_ms"] > 0
    csv = (out / "results.csv").read_text().splitlines()
    assert "sequence_ms_median" in csv[0] and "alone_ms_median" in csv[0] and len(csv) == 3
    assert "| orbit --frames 3 --triangles 300 | bvh-sah | 3 |" in (out / "table.md").read_text()


POLICIES = """
name = "policies"
kind = "frames"
generated = ["deform --frames 3 --triangles 900"]
repetitions = 1
[[variant]]
name = "full"
accel = "bvh-sah"
rebuild = "full"
[[variant]]
name = "changed"
accel = "bvh-sah"
rebuild = "changed"
[[variant]]
name = "refit"
accel = "bvh-sah"
rebuild = "refit"
"""


def test_a_frames_experiment_of_the_rebuild_policies_counts_the_trees_each_kept(tmp_path, monkeypatch):
    monkeypatch.setattr(config, "GENERATED", tmp_path / "generated")
    (tmp_path / "policies.toml").write_text(POLICIES)
    out = tmp_path / "out"
    assert ablate.main([str(tmp_path / "policies.toml"), "--out", str(out), "--quiet"]) == 0
    rows = {r["variant"]: r for r in json.loads((out / "results.json").read_text())["rows"]}
    trees = {v: (r["trees_kept"], r["trees_rebuilt"], r["trees_refitted"]) for v, r in rows.items()}
    # Two meshes: the static one kept from frame 2 on, the moving one rebuilt or refitted.
    assert trees == {"full": (0, 0, 0), "changed": (2, 4, 0), "refit": (2, 2, 2)}
    assert all(r["identical_frames"] == 3 and r["gate_ok"] for r in rows.values())
    assert "| 2/4/0 |" in (out / "table.md").read_text()


def test_a_frame_that_differs_from_its_scene_alone_fails_the_frames_experiment(tmp_path, monkeypatch):
    # A sequence frame whose image is not its scene's alone must be caught:
    # here the sequence's renders are made to differ.
    monkeypatch.setattr(config, "GENERATED", tmp_path / "generated")
    real = frames._frames_in_one_run

    def spoiled(paths, settings):
        images, *rest = real(paths, settings)
        images[1][0] = images[1][0].copy()
        images[1][0][0, 0] ^= 255
        return (images, *rest)

    monkeypatch.setattr(frames, "_frames_in_one_run", spoiled)
    (tmp_path / "anim.toml").write_text(FRAMES)
    out = tmp_path / "out"
    assert ablate.main([str(tmp_path / "anim.toml"), "--out", str(out), "--quiet"]) == 2
    rows = json.loads((out / "results.json").read_text())["rows"]
    assert all(r["identical_frames"] == 2 and not r["gate_ok"] for r in rows)
    assert "⚠ frames differ" in (out / "table.md").read_text()


CHEAPEST = """
name = "cheap"
kind = "cheapest"
scenes = ["demo_small.json"]
tolerance = "mae=255,px8=100"
repetitions = 1
[[variant]]
name = "base"
accel = "bvh-sah"
threads = 1
"""


def test_a_cheapest_experiment_reports_each_scenes_choice_and_every_setting_tried(tmp_path):
    (tmp_path / "cheap.toml").write_text(CHEAPEST)
    out = tmp_path / "out"
    assert ablate.main([str(tmp_path / "cheap.toml"), "--out", str(out), "--quiet"]) == 0
    [row] = json.loads((out / "results.json").read_text())["rows"]
    assert row["scene"] == "demo_small" and row["gate_ok"] and row["reference"] == "defaults"
    assert "scale=0.25" in row["variant"] and len(row["tried"]) > 10
    csv = (out / "results.csv").read_text().splitlines()
    assert len(csv) == 1 + len(row["tried"]) and sum(line.split(",")[-4] == "True" for line in csv[1:]) == 1
    assert "| demo_small † |" in (out / "table.md").read_text()
