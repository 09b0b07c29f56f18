"""Scenes in sequence (an animation's frames): the next scene takes over
the geometry and structure of the one before when its geometry is the
same, and that never changes an image."""
import json
import re
import subprocess
import sys

import numpy as np
import pytest

import rtlab
import rtlab.compare

from conftest import ROOT, generate, orbit_frames


@pytest.fixture(scope="module")
def frames(tmp_path_factory):
    return orbit_frames(tmp_path_factory.mktemp("orbit"), 3, 800)


def alone(path, accel):
    with rtlab.Scene.load(path) as s:
        return rtlab.compare.to_bytes(s.render(accel=accel))


@pytest.mark.parametrize("accel", ["bvh-sah", "kdtree"])
def test_frames_rendered_in_sequence_match_each_rendered_alone(frames, accel):
    prev, reused = None, []
    for f in frames:
        scene = rtlab.Scene.load_next(prev, f)
        if prev is not None:
            prev.close()
        img = rtlab.compare.to_bytes(scene.render(accel=accel))
        reused.append(scene.reused)
        assert np.array_equal(img, alone(f, accel)), f.name
        prev = scene
    prev.close()
    assert reused == [False, True, True]


def test_a_frame_whose_geometry_changed_is_laid_out_and_built_again(frames, tmp_path):
    data = json.loads(frames[1].read_text())
    data["Scene"]["Objects"]["Sphere"] = {"_id": "1", "Material": "1", "Center": "1", "Radius": "0.3"}
    data["Scene"]["VertexData"]["_data"] = "1.2 0 0"
    moved = tmp_path / frames[1].name
    moved.write_text(json.dumps(data))
    ply = next(frames[0].parent.glob("*.ply"))
    (tmp_path / ply.name).symlink_to(ply)  # the frames' one mesh, beside the changed frame
    with rtlab.Scene.load(frames[0]) as first:
        first.commit(accel="bvh-sah")
        with rtlab.Scene.load_next(first, moved) as scene:
            assert not scene.reused and scene.reused_ms == 0
            assert np.array_equal(rtlab.compare.to_bytes(scene.render(accel="bvh-sah")), alone(moved, "bvh-sah"))
            assert scene.build_ms > 0


def rotated_frames(frames, tmp_path, who):
    """Three frames of frames[0] whose one difference is a Rotation that
    `who` (the camera or the mesh) names: an orbit as HW2 writes it."""
    ply = next(frames[0].parent.glob("*.ply"))
    (tmp_path / ply.name).symlink_to(ply)
    paths = []
    for k, angle in enumerate((0, 20, 40)):
        data = json.loads(frames[0].read_text())
        data["Scene"]["Transformations"] = {"Rotation": {"_id": "1", "_data": f"{angle} 0 1 0"}}
        target = data["Scene"]["Cameras"]["Camera"] if who == "camera" else data["Scene"]["Objects"]["Mesh"]
        target["Transformations"] = "r1"
        paths.append(tmp_path / f"rot-{who}-{k}.json")
        paths[-1].write_text(json.dumps(data))
    return paths


@pytest.mark.parametrize("who, reuse", [("camera", True), ("mesh", False)])
def test_a_transformation_only_the_camera_names_keeps_the_geometry(frames, tmp_path, who, reuse):
    seen = [(scene.reused, rtlab.compare.to_bytes(scene.render(accel="bvh-sah")))
            for scene in rtlab.sequence(rotated_frames(frames, tmp_path, who))]
    assert [r for r, _ in seen] == [False, reuse, reuse]
    paths = sorted(tmp_path.glob(f"rot-{who}-*.json"))
    assert all(np.array_equal(img, alone(p, "bvh-sah")) for (_, img), p in zip(seen, paths))
    assert not np.array_equal(seen[0][1], seen[1][1])  # the rotation does move something


def test_the_predecessor_keeps_working_without_its_structure(frames):
    with rtlab.Scene.load(frames[0]) as first:
        want = rtlab.compare.to_bytes(first.render(accel="bvh-sah"))
        with rtlab.Scene.load_next(first, frames[1]) as second:
            assert second.reused and second.reused_ms > 0
        assert np.array_equal(rtlab.compare.to_bytes(first.render(accel="bvh-sah")), want)


def test_a_mesh_file_changed_between_frames_is_read_again(frames, tmp_path):
    # The frames read one PLY; rewritten (another mesh, same name) between
    # two frames, the second must see the new file, not the cached one.
    for f in frames[:2]:
        (tmp_path / f.name).write_text(f.read_text())
    ply = next(frames[0].parent.glob("*.ply"))
    (tmp_path / ply.name).write_bytes(ply.read_bytes())
    with rtlab.Scene.load_next(None, tmp_path / frames[0].name) as first:
        first.render(accel="bvh-sah")
        subprocess.run([sys.executable, str(ROOT / "experiments" / "generate.py"), "bumpy-sphere", "--triangles", "300",
                        "-o", str(tmp_path)], check=True, capture_output=True)
        (tmp_path / next(p.name for p in tmp_path.glob("bumpy-sphere-*.ply"))).replace(tmp_path / ply.name)
        with rtlab.Scene.load_next(first, tmp_path / frames[1].name) as second:
            assert not second.reused and second.ply_saved_ms == 0
            assert second.primitive_count != first.primitive_count
            assert np.array_equal(rtlab.compare.to_bytes(second.render(accel="bvh-sah")),
                                  alone(tmp_path / frames[1].name, "bvh-sah"))


def test_sequence_yields_each_frame_reusing_the_one_before(frames):
    accel = "bvh-wide" if "bvh-wide" in rtlab.accelerators() else "bvh-sah"
    seen = [(scene.reused, rtlab.compare.to_bytes(scene.render(accel=accel))) for scene in rtlab.sequence(frames)]
    assert [r for r, _ in seen] == [False, True, True]
    assert all(np.array_equal(img, alone(f, accel)) for (_, img), f in zip(seen, frames))


DEMO = ROOT / "experiments" / "scenes" / "demo_small.json"


def test_a_light_sweep_reuses_the_geometry_and_changes_only_the_light(tmp_path):
    steps = [{"Scene.Lights.PointLight.0.Intensity": f"{i} {i} {i}"} for i in (0, 4000, 20000)]
    seen = [(scene.reused, rtlab.compare.to_bytes(scene.render(accel="bvh-sah")))
            for _, scene in rtlab.sweep(DEMO, steps, workdir=tmp_path)]
    assert [r for r, _ in seen] == [False, True, True]
    means = [img.mean() for _, img in seen]
    assert means[0] < means[1] < means[2]
    # Each step is the scene file it wrote, rendered alone.
    for (_, img), path in zip(seen, sorted(tmp_path.glob("*-sweep-*.json"))):
        assert np.array_equal(img, alone(path, "bvh-sah"))


def test_a_sweep_key_that_is_not_in_the_scene_is_refused_by_name(tmp_path):
    with pytest.raises(rtlab.RtlabError, match=r"sweep step 0\): Scene.Cameras.Camera.Nowhere.X: no 'Nowhere'"):
        list(rtlab.sweep(DEMO, [{"Scene.Cameras.Camera.Nowhere.X": "1"}], workdir=tmp_path))


def test_auto_weighs_its_build_against_every_frame_it_will_serve(frames, tmp_path):
    # An 8x8 image traces 128 rays: too few to repay a better tree over
    # 780 triangles, unless a thousand frames reuse it.
    data = json.loads(frames[0].read_text())
    data["Scene"]["Cameras"]["Camera"]["ImageResolution"] = "8 8"
    small = tmp_path / frames[0].name
    small.write_text(json.dumps(data))
    (tmp_path / next(frames[0].parent.glob("*.ply")).name).symlink_to(next(frames[0].parent.glob("*.ply")))
    with rtlab.Scene.load(small) as s:
        s.commit(accel="auto")
        assert s.accel_note.startswith("auto chose bvh-lbvh")
        s.commit(accel="auto", frames=1000)
        assert re.match(r"auto chose bvh-(wide|sah): \d+ bounded primitives for about 128000 rays", s.accel_note)


def test_the_next_scene_has_the_structure_but_not_the_render_statistics_of_the_one_before(frames):
    with rtlab.Scene.load(frames[0]) as first:
        first.render(accel="bvh-sah", stats=True)
        assert "render.prim_tests" in first.stats()
        with rtlab.Scene.load_next(first, frames[1]) as second:
            stats = second.stats()
            assert second.reused and stats["accel.nodes"] > 0 and "render.prim_tests" not in stats
        assert first.stats() == {}


def test_a_mesh_file_unchanged_between_frames_is_copied_and_the_read_it_saved_is_counted(frames):
    with rtlab.Scene.load_next(None, frames[0]) as first:
        assert first.ply_saved_ms == 0
        with rtlab.Scene.load_next(first, frames[1]) as second:
            assert second.ply_saved_ms > 0


def deform_frames(tmp_path, *extra):
    generate(tmp_path, "deform", "--frames", "3", "--triangles", "1500", *extra)
    return sorted(tmp_path.glob("deform-*-f*.json"))


def meshes_read(path):
    return [m["Faces"]["_plyFile"] for m in json.loads(path.read_text())["Scene"]["Objects"]["Mesh"]]


def test_deform_frames_share_the_static_mesh_and_move_the_other(tmp_path):
    frames = deform_frames(tmp_path)
    static, moving = zip(*(meshes_read(f) for f in frames))
    assert len(set(static)) == 1 and len(set(moving)) == 3
    plies = [(tmp_path / m).read_bytes() for m in moving]
    assert len(set(plies)) == 3 and len({len(p) for p in plies}) == 1  # moved, same size
    seen = [(scene.primitive_count, rtlab.compare.to_bytes(scene.render(accel="bvh-sah")))
            for scene in rtlab.sequence(frames)]
    assert len({n for n, _ in seen}) == 1
    assert all(np.array_equal(img, alone(f, "bvh-sah")) for (_, img), f in zip(seen, frames))
    assert not np.array_equal(seen[0][1], seen[1][1])


def test_deform_vary_count_changes_the_moving_mesh_triangle_count(tmp_path):
    counts = []
    for f in deform_frames(tmp_path, "--vary-count"):
        with rtlab.Scene.load(f) as s:
            counts.append(s.primitive_count)
    assert len(set(counts)) == 3
