"""Contact sheets of the milestone stages, and the results reader the
notebooks use."""
import json

import numpy as np
import pytest

from rtlab import compare, config, milestones, results

from conftest import ROOT

SMALL = ROOT / "experiments" / "scenes" / "demo_small.json"


def test_sheet_has_one_labelled_tile_per_stage_and_bug():
    sheet = milestones.contact_sheet(SMALL, ["hit", "ambient", "smooth"], ["no-shadow-epsilon"], columns=2)
    tile_h, tile_w = 72 + milestones.LABEL_H, 96
    assert sheet.shape == (2 * tile_h, 2 * tile_w, 3)
    # The hit tile is white where the scene is hit; its label strip is dark grey with white text.
    assert (sheet[tile_h - 60, 10] == 255).all()
    strip = sheet[72:tile_h, :tile_w]
    assert (strip == 255).any() or not milestones.Path(milestones.FONT).exists()


def test_milestone_config_in_experiments_is_valid():
    c = milestones.load(ROOT / "experiments" / "milestones" / "demo.toml")
    # Homeworks 1 and 2's stages, up to smooth: the demo has nothing sampled.
    assert c["stages"] == milestones.stages()[:milestones.stages().index("smooth") + 1] and c["scene"].exists()


def test_hw3_sheet_shows_every_hw3_stage_and_bug_on_a_hw3_scene():
    c = milestones.load(ROOT / "experiments" / "milestones" / "hw3.toml")
    hw3 = milestones.stages()[milestones.stages().index("smooth") + 1:milestones.stages().index("glossy") + 1]
    assert set(hw3) <= {st for st, _ in c["tiles"]}
    assert {"bug:time-per-ray", "bug:correlated-samples", "bug:area-light-no-cosine"} <= {st for st, _ in c["tiles"]}
    assert all(p.parent.name in ("hw3", "ramazan_tokay") for _, p in c["tiles"])


def test_hw4_sheet_shows_every_hw4_stage_and_bug_on_our_textured_scene():
    c = milestones.load(ROOT / "experiments" / "milestones" / "hw4.toml")
    assert c["stages"] == milestones.stages()[milestones.stages().index("glossy"):milestones.stages().index("bump") + 1]
    assert c["bugs"] == ["texture-v-flip", "no-degamma", "bump-object-space"] and c["scene"].exists()


def test_hw5_sheet_shows_every_hw5_stage_and_bug_on_our_hdr_scene():
    c = milestones.load(ROOT / "experiments" / "milestones" / "hw5.toml")
    assert c["stages"] == milestones.stages()[milestones.stages().index("bump"):milestones.stages().index("tonemap") + 1]
    assert c["bugs"] == ["spot-full-angle", "no-tonemap-gamma", "env-flip-u"] and c["scene"].exists()


def test_hw6_sheet_shows_every_hw6_stage_and_bug_on_our_path_traced_scene():
    c = milestones.load(ROOT / "experiments" / "milestones" / "hw6.toml")
    assert c["stages"] == milestones.stages()[milestones.stages().index("tonemap"):]
    assert c["bugs"] == ["pdf-missing-cos", "mis-double-count", "rr-no-reweight"] and c["scene"].exists()


def test_a_tile_of_an_unknown_stage_is_refused_by_name(tmp_path):
    p = tmp_path / "m.toml"
    p.write_text('name = "m"\ntiles = [["blurry", "hw3:spheres_dof.json"]]\n')
    with pytest.raises(config.ConfigError, match=r"m.toml: tiles\[0\]: 'blurry' is not one of"):
        milestones.load(p)


def test_malformed_milestone_config_names_the_key(tmp_path):
    p = tmp_path / "m.toml"
    p.write_text('name = "m"\nscene = "demo_small.json"\nstages = ["hit", "texture"]\n')
    with pytest.raises(config.ConfigError, match=r"m.toml: stages\[1\]: 'texture' is not one of: hit"):
        milestones.load(p)


def test_milestones_command_writes_the_sheet(tmp_path):
    p = tmp_path / "m.toml"
    p.write_text('name = "m"\nscene = "demo_small.json"\nstages = ["hit", "smooth"]\ncolumns = 2\n')
    out = tmp_path / "sheet.png"
    assert milestones.main([str(p), "--out", str(out)]) == 0
    assert compare.read_image(out).shape == (72 + milestones.LABEL_H, 192, 3)


def test_results_are_found_by_experiment_name(tmp_path):
    for name in ("a", "b"):
        (tmp_path / name).mkdir()
        (tmp_path / name / "results.json").write_text(json.dumps({"experiment": name, "rows": []}))
    assert list(results.load(tmp_path)) == ["a", "b"]


def test_pareto_front_keeps_only_unbeaten_points():
    pts = [(10, 5.0), (20, 1.0), (15, 6.0), (40, 1.0), (5, 9.0), (30, 0.5)]
    assert results.pareto_front(pts) == [(5, 9.0), (10, 5.0), (20, 1.0), (30, 0.5)]
