"""rtlab.cheapest: the fastest knob setting whose images stay within a
tolerance of the reference."""
import pytest

from rtlab import cheapest, config

from conftest import ROOT

DEMO = ROOT / "experiments" / "scenes" / "demo_small.json"  # no course image: against the defaults
# One thread: a 96x72 render is shorter than two threads' start-up on a busy machine.
BASE = {"accel": "bvh-sah", "threads": 1}
QUIET = {"log": lambda *a: None}


def test_the_tolerance_is_read_key_by_key_and_a_missing_key_is_unbounded():
    assert config.parse_tolerance("mae=0.5,px8=0.2") == {"mae": 0.5, "px8": 0.2}
    assert config.parse_tolerance("px8=1") == {"mae": float("inf"), "px8": 1.0}


@pytest.mark.parametrize("text, message", [("rmse=1", "'rmse' is not one of: mae, px8"),
                                           ("mae=lots", "mae: 'lots' is not a number"),
                                           ("px8=-1", "px8: must be at least 0")])
def test_a_bad_tolerance_is_refused_by_name(text, message):
    with pytest.raises(config.ConfigError, match=message):
        config.parse_tolerance(text)


def test_with_no_error_allowed_the_choice_renders_the_reference_exactly():
    chosen, default, rows, reference = cheapest.search(DEMO, BASE, config.parse_tolerance("mae=0,px8=0"), repetitions=1,
                                                       **QUIET)
    assert reference == "defaults" and default["mae"] == 0
    assert chosen["mae"] == 0 and chosen["px8"] == 0
    assert any(not r["within"] for r in rows)  # something cheaper was tried and refused


def test_with_any_error_allowed_the_choice_traces_the_fewest_pixels():
    chosen, _, _, _ = cheapest.search(DEMO, BASE, config.parse_tolerance("mae=255,px8=100"),
                                      repetitions=1, knobs=["scale", "fast_math"], **QUIET)
    assert chosen["knobs"]["scale"] == "0.25"


def test_a_small_search_measures_every_combination():
    _, _, rows, _ = cheapest.search(DEMO, BASE, None, repetitions=1, knobs=["scale", "fast_math"],
                                    **QUIET)
    assert sorted(r["label"] for r in rows) == sorted(
        cheapest.label({**cheapest.DEFAULTS, "scale": s, "fast_math": f})
        for s in ("1", "0.75", "0.5", "0.25") for f in ("off", "on"))


def test_an_unknown_knob_is_refused_by_name():
    with pytest.raises(cheapest.RtlabError, match="knobs: 'speed' is not one of: scale, max_depth"):
        cheapest.search(DEMO, {}, None, repetitions=1, knobs=["speed"], **QUIET)


def test_the_command_prints_the_choice_and_writes_results_like_the_ablations(tmp_path, capsys):
    assert cheapest.main([str(DEMO), "--knobs", "scale", "--threads", "1", "--repetitions", "1",
                          "--out", str(tmp_path), "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "cheapest within tolerance:" in out and "| setting | ms |" in out
    csv = (tmp_path / "results.csv").read_text().splitlines()
    assert csv[0].startswith("scene,variant,settings,threads,build_ms,render_ms_median")
    assert len(csv) == 1 + 4 and sum(line.split(",")[-4] == "True" for line in csv[1:]) == 1


def test_a_choice_no_faster_when_timed_again_in_turn_gives_way_to_the_defaults(monkeypatch):
    # The search found scale 0.25 fastest; timed again against the defaults
    # (here: equally fast), it has not earned its error.
    monkeypatch.setattr(cheapest.Search, "_once", lambda self, knobs: 10.0)
    chosen, default, _, _ = cheapest.search(DEMO, BASE, config.parse_tolerance("mae=255,px8=100"), repetitions=1,
                                            knobs=["scale"], **QUIET)
    assert chosen is default and chosen["confirmed_ms"] == 10.0


SAMPLED = ROOT / "experiments" / "scenes" / "demo_sampled.json"  # 16 samples, an area light


def test_the_sampling_knobs_are_offered_only_where_the_scene_samples():
    from rtlab import Scene
    with Scene.load(DEMO) as plain, Scene.load(SAMPLED) as sampled:
        one, many = cheapest.knob_values(plain), cheapest.knob_values(sampled)
    for k in ("spp", "sampler", "adaptive", "light_samples"):
        assert one[k] == [cheapest.DEFAULTS[k]], k
    assert many["spp"] == ["scene", "8", "4", "2", "1"] and many["light_samples"] == ["1", "2", "4"]
    assert "sobol" in many["sampler"] and "1" in many["adaptive"]


def test_on_a_sampled_scene_a_loose_tolerance_takes_the_fewest_samples():
    chosen, default, _, _ = cheapest.search(SAMPLED, BASE, config.parse_tolerance("mae=255,px8=100"), repetitions=1,
                                            knobs=["spp"], **QUIET)
    assert chosen["knobs"]["spp"] == "1" and timed_faster(chosen, default)


def test_on_a_sampled_scene_no_error_allowed_keeps_every_sample():
    chosen, _, rows, _ = cheapest.search(SAMPLED, BASE, config.parse_tolerance("mae=0,px8=0"), repetitions=1,
                                         knobs=["spp"], **QUIET)
    assert chosen["knobs"]["spp"] == "scene" and all(not r["within"] for r in rows if r["knobs"]["spp"] != "scene")


def timed_faster(chosen, default):
    return cheapest.timed_ms(chosen) < cheapest.timed_ms(default)
