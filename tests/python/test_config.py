"""Experiment configs: what is accepted, and errors that name the key."""
import pytest

from rtlab import config

from conftest import ROOT

GOOD = """
name = "t"
scenes = ["demo_small.json"]
reference = "variant:a"
[[variant]]
name = "a"
accel = "naive"
[[variant]]
name = "b"
accel = "bvh-sah"
"""


def write(tmp_path, text):
    p = tmp_path / "c.toml"
    p.write_text(text)
    return p


def test_good_config_is_read_with_defaults(tmp_path):
    c = config.load(write(tmp_path, GOOD))
    assert c.name == "t" and c.repetitions == 3 and c.baseline == "a"
    assert [v.settings for v in c.variants] == [{"accel": "naive"}, {"accel": "bvh-sah"}]


def test_every_milestone_config_in_experiments_is_valid():
    names = {p.stem for p in (ROOT / "experiments").glob("*.toml")}
    assert {"hw1", "hw2-threads", "hw2-culling", "hw2-mesh-aabb", "hw2-bvh"} <= names
    for p in (ROOT / "experiments").glob("*.toml"):
        c = config.load(p)
        assert c.name == p.stem


@pytest.mark.parametrize("edit, key", [
    (lambda t: t.replace('name = "t"\n', ""), "name: missing required key"),
    (lambda t: t.replace('reference = "variant:a"', 'reference = "variant:z"'), "reference: expected"),
    (lambda t: t.replace('accel = "naive"', 'accel = "naive"\nspeed = 3'), "variant[0].speed: unknown key"),
    (lambda t: t.replace('name = "t"', 'name = "t"\nrepetitions = 0'), "repetitions: must be at least 1"),
    (lambda t: t.replace('scenes = ["demo_small.json"]', "scenes = 3"), "scenes: expected list"),
    (lambda t: t.replace('name = "b"', 'name = "a"'), "variant: names must be unique"),
    (lambda t: t.replace('reference = "variant:a"', 'reference = "course"'), "reference: \"course\" needs"),
    (lambda t: t.replace('name = "t"', 'name = "t"\nbaseline = "c"'), "baseline: 'c' is not a variant"),
    (lambda t: t.replace('accel = "naive"', "accel = true"), "variant[0].accel: expected a string"),
])
def test_malformed_config_names_the_key(tmp_path, edit, key):
    with pytest.raises(config.ConfigError) as e:
        config.load(write(tmp_path, edit(GOOD)))
    assert "c.toml: " + key in str(e.value)


def test_invalid_toml_names_the_file_and_line(tmp_path):
    with pytest.raises(config.ConfigError, match=r"c.toml: .*line 2"):
        config.load(write(tmp_path, 'name = "t"\nrepetitions = = 3\n'))


def test_missing_scene_is_reported_with_its_folder(tmp_path):
    c = config.load(write(tmp_path, GOOD.replace("demo_small.json", "nowhere.json")))
    with pytest.raises(config.ConfigError, match="scenes: nowhere.json: not found under"):
        config.scene_list(c)
