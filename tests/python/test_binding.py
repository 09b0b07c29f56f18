"""The ctypes binding: a Pythonic surface over librtlab."""
import gc
import json
import re

import numpy as np
import pytest

import rtlab
import rtlab.compare
from rtlab.scene import lib

from conftest import ROOT

DEMO = ROOT / "experiments" / "scenes" / "demo_small.json"


def test_accelerators_lists_the_built_in_structures():
    accels = rtlab.accelerators()
    assert {"naive", "mesh-aabb", "bvh-median", "bvh-sah", "auto"} <= set(accels)
    assert all(isinstance(d, str) and d for d in accels.values())


def test_render_returns_an_image_array_of_the_camera_size():
    with rtlab.Scene.load(DEMO) as scene:
        img = scene.render(accel="bvh-sah", threads=2)
        assert img.shape == (72, 96, 3) and img.dtype == np.float32
        assert scene.last_render_ms > 0
        assert img.max() > 0


def test_render_is_the_same_for_every_structure():
    with rtlab.Scene.load(DEMO) as scene:
        ref = rtlab.compare.to_bytes(scene.render(accel="naive"))
        for accel in ("mesh-aabb", "bvh-median", "bvh-sah"):
            assert np.array_equal(rtlab.compare.to_bytes(scene.render(accel=accel)), ref), accel


def test_camera_is_chosen_by_index_or_id():
    with rtlab.Scene.load(DEMO) as scene:
        assert scene.cameras[0].id == "1"
        assert np.array_equal(scene.render("1", accel="bvh-sah"), scene.render(0, accel="bvh-sah"))
        with pytest.raises(rtlab.RtlabError, match="no camera with _id '9'"):
            scene.render("9")


def test_bad_scene_path_raises_with_the_library_message():
    with pytest.raises(rtlab.RtlabError, match="no_such.json: cannot open") as e:
        rtlab.Scene.load("no_such.json")
    assert e.value.kind == "i/o"


def test_malformed_scene_raises_naming_the_place(tmp_path):
    bad = ROOT / "tests" / "bad" / "vertex_out_of_range.json"
    with pytest.raises(rtlab.RtlabError, match=r"Scene.Objects.Mesh\[0\].Faces._data: vertex index 4") as e:
        rtlab.Scene.load(bad)
    assert e.value.kind == "invalid scene"


def test_unsupported_element_is_listed_and_refused_unless_allowed():
    with rtlab.Scene.load(ROOT / "tests" / "bad" / "unsupported_left_handed.json") as scene:
        assert len(scene.unsupported) == 1 and "Scene.Cameras.Camera.Handedness" in scene.unsupported[0]
        with pytest.raises(rtlab.RtlabError, match="Handedness: not supported") as e:
            scene.render()
        assert e.value.kind == "unsupported"
        assert scene.render(allow_unsupported=True).shape == (16, 16, 3)


def test_instances_setting_renders_the_same_image_flattened():
    with rtlab.Scene.load(DEMO) as scene:
        shared = rtlab.compare.to_bytes(scene.render(accel="bvh-sah", instances="shared"))
        assert np.array_equal(rtlab.compare.to_bytes(scene.render(accel="bvh-sah", instances="flatten")), shared)


def test_invalid_setting_raises_listing_the_valid_values():
    with rtlab.Scene.load(DEMO) as scene:
        with pytest.raises(rtlab.RtlabError, match="unknown accelerator 'octree'"):
            scene.render(accel="octree")
        with pytest.raises(rtlab.RtlabError, match="cull: 'sometimes' is not one of"):
            scene.render(cull="sometimes")
        with pytest.raises(rtlab.RtlabError, match="grid-lambda: '-1' is not a cell density"):
            scene.render(accel="grid", grid_lambda=-1)
        with pytest.raises(rtlab.RtlabError, match="sbvh-budget: '0' is not a share of extra references"):
            scene.render(accel="bvh-sbvh", sbvh_budget=0)
        with pytest.raises(rtlab.RtlabError, match="kd-isect-cost: 'x' is not a cost"):
            scene.render(accel="kdtree", kd_isect_cost="x")


def test_structure_parameters_change_the_structure_not_the_image():
    # (The demo's torus has nothing for spatial splits to cut, so only the
    # image is checked for the budget; the C tests show what it changes.)
    with rtlab.Scene.load(DEMO) as scene:
        ref = rtlab.compare.to_bytes(scene.render(accel="bvh-sah"))
        for accel, key, values, changes in (("kdtree", "kd_isect_cost", (2, 500), True),
                                            ("grid", "grid_lambda", (1, 16), True),
                                            ("bvh-sbvh", "sbvh_budget", (0.1, 2), False)):
            nodes = set()
            for v in values:
                scene.commit(accel=accel, **{key: v})
                nodes.add(scene.stats()["accel.nodes"])
                assert np.array_equal(rtlab.compare.to_bytes(scene.render(accel=accel, **{key: v})), ref)
            assert len(nodes) == 2 or not changes, (accel, nodes)


def test_closed_scene_refuses_work_instead_of_crashing():
    scene = rtlab.Scene.load(DEMO)
    scene.close()
    scene.close()  # twice is harmless
    assert scene.closed
    with pytest.raises(rtlab.RtlabError, match="closed"):
        scene.render()


def test_image_buffer_is_the_library_buffer_and_outlives_the_scene():
    with rtlab.Scene.load(DEMO) as scene:
        img = scene.render(accel="bvh-sah")
    # The scene is gone; the image's own C buffer is still alive and ours.
    assert not img.flags.owndata
    total = float(img.sum())
    gc.collect()
    assert float(img.sum()) == total


def test_image_is_freed_with_its_last_view(monkeypatch):
    released = []
    real = lib.rtl_image_release

    def spy(handle):
        released.append(handle)
        real(handle)

    monkeypatch.setattr(lib, "rtl_image_release", spy)
    with rtlab.Scene.load(DEMO) as scene:
        img = scene.render(accel="bvh-sah")
        view = img[10:20]
        del img
        assert not released
        del view
        assert len(released) == 1


def test_stats_report_the_structure_and_the_render():
    with rtlab.Scene.load(DEMO) as scene:
        scene.render(accel="bvh-sah", stats=True)
        stats = scene.stats()
    assert stats["render.rays.primary"] == 96 * 72
    assert stats["accel.nodes"] > 0 and stats["accel.sah_cost"] > 0


def test_bench_reports_throughput_and_hits():
    with rtlab.Scene.load(DEMO) as scene:
        a = scene.bench(seconds=0.01, accel="bvh-sah")
        b = scene.bench(seconds=0.01, accel="bvh-median")
    assert a["primary_rays"] == 96 * 72 and a["primary_mrays"] > 0
    assert (a["hits"], a["checksum"]) == (b["hits"], b["checksum"])


def test_bench_packets_find_what_single_rays_find():
    if "bvh-wide" not in rtlab.accelerators():
        pytest.skip("bvh-wide is not built in (not x86-64)")
    with rtlab.Scene.load(DEMO) as scene:
        one = scene.bench(seconds=0, accel="bvh-wide")
        sixteen = scene.bench(seconds=0, accel="bvh-wide", packet="16")
    assert one["occluded"] > 0
    assert [one[k] for k in ("hits", "checksum", "occluded")] == [sixteen[k] for k in ("hits", "checksum", "occluded")]


def test_auto_explains_its_choice():
    with rtlab.Scene.load(DEMO) as scene:
        scene.commit(accel="auto")
        assert re.match(r"auto chose bvh-(wide|sah): 1038 bounded primitives", scene.accel_note)


def test_version_and_build_info():
    assert rtlab.version().count(".") == 2
    assert "stats=" in rtlab.build_info()


def _sampled_scene(tmp_path):
    scene_json = {"Scene": {
        "Cameras": {"Camera": {"_id": "1", "Position": "0 0 2", "Gaze": "0 0 -1", "Up": "0 1 0",
                               "NearPlane": "-1 1 -1 1", "NearDistance": "1", "ImageResolution": "12 12",
                               "NumSamples": "9", "ApertureSize": "0.2", "FocusDistance": "2",
                               "ImageName": "s.png"}},
        "Lights": {"AmbientLight": "10 10 10",
                   "AreaLight": {"Position": "0 2 1", "Normal": "0 -1 0", "Size": "1", "Radiance": "800 800 800"}},
        "Materials": {"Material": {"_id": "1", "DiffuseReflectance": "1 1 1"}},
        "VertexData": {"_data": "0 0 0 -3 -1 -3 3 -1 -3 0 -1 3"},
        "Objects": {"Sphere": {"Material": "1", "Center": "1", "Radius": "0.5", "MotionBlur": "0.3 0 0"},
                    "Triangle": {"Material": "1", "Indices": "2 4 3"}}}}
    path = tmp_path / "s.json"
    path.write_text(json.dumps(scene_json))
    return path


def test_sampling_settings_reach_the_render_and_seed_alone_decides_it(tmp_path):
    with rtlab.Scene.load(_sampled_scene(tmp_path)) as scene:
        assert scene.cameras[0].samples == 9
        a, b = scene.render(threads=1), scene.render(threads=2, accel="bvh-sah")
        assert (a == b).all()
        assert not (scene.render(seed=5) == a).all()
        assert not (scene.render(spp=4) == a).all()
        assert (scene.render(motion="lerp", accel="bvh-sah") == a).all()
        assert not (scene.render(sampler="sobol") == a).all()
        assert (scene.render(sampler="sobol", threads=1) == scene.render(sampler="sobol", threads=2)).all()
        with pytest.raises(rtlab.RtlabError, match="spp: '0' is not 'scene' or 1..1048576"):
            scene.render(spp=0)


def test_a_sampled_render_carries_each_pixels_samples_and_variance(tmp_path):
    with rtlab.Scene.load(_sampled_scene(tmp_path)) as scene:
        img = scene.render(spp=16)
        assert isinstance(img, rtlab.Image) and img.render_ms > 0
        assert img.samples.shape == (12, 12) and (img.samples == 16).all()
        assert img.variance.shape == (12, 12, 3) and (img.variance >= 0).all() and img.variance.max() > 0
        one = scene.render(spp=1)
        assert one.samples is None and one.variance is None


def test_variance_is_that_of_the_mean_and_falls_with_the_samples(tmp_path):
    with rtlab.Scene.load(_sampled_scene(tmp_path)) as scene:
        few, many = scene.render(spp=16, sampler="independent"), scene.render(spp=256, sampler="independent")
        # The variance of a mean falls as 1/n: 16 times the samples, about a
        # sixteenth of the variance (summed over the image, noisy pixels).
        ratio = float(few.variance.sum() / many.variance.sum())
        assert 10 < ratio < 25


def test_adaptive_sampling_through_python_records_fewer_samples(tmp_path):
    with rtlab.Scene.load(_sampled_scene(tmp_path)) as scene:
        img = scene.render(spp=64, adaptive=2.0, adaptive_min=8)
        assert img.samples.min() == 8 and img.samples.max() <= 64 and img.samples.mean() < 64
        again = scene.render(spp=64, adaptive=2.0, adaptive_min=8, threads=1)
        assert (again == img).all() and (again.samples == img.samples).all()
        heat, top = scene.heatmap("spp", spp=64, adaptive=2.0, adaptive_min=8)
        assert top == img.samples.max() and heat.shape[0] == 12


SLIT = ROOT / "experiments" / "scenes" / "adaptive_slit.json"  # a floor lit through a slit: 5 % of the light


def _unlit_at_the_minimum(img, band, minimum):
    return int(((img.samples == minimum) & band & (np.asarray(img)[..., 0] < 6)).sum())


def test_adaptive_sampling_looks_at_neighbours_so_pixels_that_missed_the_light_sample_on():
    with rtlab.Scene.load(SLIT) as scene:
        band = np.asarray(scene.render(spp=256))[..., 0] > 20
        alone = scene.render(spp=64, adaptive=1, adaptive_min=16, adaptive_window=0, sampler="sobol")
        around = scene.render(spp=64, adaptive=1, adaptive_min=16, sampler="sobol")
        # Alone, a pixel whose 16 light samples all missed the slit's light
        # has no variance and stops, unlit; its neighbours see the light.
        assert _unlit_at_the_minimum(alone, band, 16) > band.sum() / 10
        assert _unlit_at_the_minimum(around, band, 16) == 0
