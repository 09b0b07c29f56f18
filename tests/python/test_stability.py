"""The stability study: its measures, and what it finds on a few of the
adversarial scenes (the whole table is `make stability`)."""
import numpy as np
import pytest

from rtlab import stability


@pytest.fixture(scope="module")
def scenes(tmp_path_factory):
    folder = tmp_path_factory.mktemp("stability")
    stability.generate(folder)
    return folder


@pytest.fixture(scope="module")
def rows(scenes):
    ms = stability.methods(["bvh-sah"], ["none"], ["mt", "watertight"], ["fixed", "scaled"])
    return stability.run(scenes, ms, threads=2, only=["closed-grid", "axis-boxes", "scale-1e5", "scale-1e-4",
                                                      "translated-1e5", "stretched-1000", "ellipsoid-1000"],
                         log=lambda s: None)


def pick(rows, scene, tri_test, offset):
    return next(r for r in rows if r["scene"] == scene and r["tri_test"] == tri_test and r["offset"] == offset)


def test_green_pixels_inside_the_mask_are_not_cracks():
    img = np.zeros((2, 2, 3), np.float32)
    img[..., 1] = 1.0
    img[0, 0] = (1.0, 0, 0)  # the red inside seen through a crack
    img[1, 1] = (0, 0, 1.0)  # the background seen through two
    mask = np.array([[True, True], [False, True]])
    assert stability.cracks(img, mask) == 2


def test_acne_is_lit_gone_dark_and_leaks_are_dark_gone_lit():
    ref = np.array([[[0.5, 0.5, 0.5], [0.5, 0.5, 0.5], [0, 0, 0], [0, 0, 1]]], np.float32)
    img = np.array([[[0.0, 0.0, 0.0], [0.5, 0.5, 0.5], [0.3, 0.3, 0.3], [0, 0, 1]]], np.float32)
    acne, leaks = stability.lighting(img, ref)
    assert acne == 50.0 and leaks == 100.0  # the background pixel counts as neither


def test_nan_and_infinite_pixels_are_counted():
    img = np.zeros((1, 3, 3), np.float32)
    img[0, 0, 2], img[0, 1, 0] = np.nan, np.inf
    assert stability.nonfinite(img) == 2


def test_mask_written_by_the_generator_reads_back(scenes):
    mask = stability.read_mask(scenes / "axis-boxes.mask.pgm")
    assert mask.shape == (129, 129) and mask[64, 64] and not mask[0, 0]


def test_watertight_leaves_no_crack_where_moller_trumbore_leaks(rows):
    for scene in ("closed-grid", "axis-boxes"):
        assert pick(rows, scene, "watertight", "fixed")["cracks"] == 0
    assert pick(rows, "closed-grid", "mt", "fixed")["cracks"] > 100


def test_scaled_offset_removes_the_acne_of_a_far_scene(rows):
    assert pick(rows, "scale-1e5", "mt", "fixed")["acne_pct"] > 10
    assert pick(rows, "scale-1e5", "mt", "scaled")["acne_pct"] < 0.5


def test_fixed_epsilon_leaks_light_in_a_tiny_scene(rows):
    assert pick(rows, "scale-1e-4", "mt", "fixed")["leaks_pct"] > 30


def test_watertight_and_scaled_offset_light_the_room_alike_at_every_scale(rows):
    for scene in ("scale-1e-4", "scale-1e5"):
        r = pick(rows, scene, "watertight", "scaled")
        assert r["acne_pct"] < 0.1 and r["leaks_pct"] < 0.1


def test_a_small_room_moved_1e5_away_defeats_both_offsets(rows):
    # Ulps of 0.008 there: the fixed epsilon is under the hit point's error
    # (acne), and the scaled offset's 256 ulps, 2 units, overshoot a room of
    # unit objects (shadow rays start past their occluders: leaks).
    assert pick(rows, "translated-1e5", "mt", "fixed")["acne_pct"] > 3
    assert pick(rows, "translated-1e5", "watertight", "scaled")["leaks_pct"] > 30


def test_a_1000_to_1_stretch_and_ellipsoid_are_handled(rows):
    for tri_test in ("mt", "watertight"):
        r = pick(rows, "stretched-1000", tri_test, "scaled")
        assert r["acne_pct"] < 0.5 and r["leaks_pct"] < 0.5
        assert pick(rows, "ellipsoid-1000", tri_test, "fixed")["off_pct"] < 0.1


def test_no_method_crashes_or_makes_nan_pixels(rows):
    assert all(r["crashed"] == 0 and not r["error"] and r["nan"] == 0 for r in rows)


def test_a_scene_that_fails_to_load_is_an_error_not_a_crash(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{")
    r = stability.render_methods(bad, [stability.ROBUST])[0]
    assert "error" in r and "bad.json" in r["error"]


def test_table_has_a_row_per_method_and_per_cell(rows):
    table = stability.markdown(rows)
    assert table.count("| bvh-sah | none |") == 4 and "flicker %" in table
    assert table.count("| closed-grid | bvh-sah / none /") == 4


def test_renders_are_saved_as_pngs_when_asked(scenes, tmp_path):
    ms = stability.methods(["bvh-sah"], ["none"], ["watertight"], ["scaled"])
    stability.run(scenes, ms, threads=2, only=["axis-boxes"], log=lambda s: None, image_dir=tmp_path)
    assert (tmp_path / "axis-boxes" / "bvh-sah-none-watertight-scaled-float.png").stat().st_size > 0


def test_only_watertight_makes_naive_and_a_hierarchy_agree_on_slivers(scenes):
    # Moller-Trumbore reports hits off near-degenerate triangles, which
    # naive shows and a BVH's box tests hide (docs/stability.md).
    ms = stability.methods(["naive", "bvh-sah"], ["none"], ["mt", "watertight"], ["fixed"])
    rows = stability.run(scenes, ms, threads=2, only=["degenerate"], log=lambda s: None)
    cracks = {(r["accel"], r["tri_test"]): r["cracks"] for r in rows}
    assert cracks[("naive", "mt")] != cracks[("bvh-sah", "mt")]
    assert cracks[("naive", "watertight")] == cracks[("bvh-sah", "watertight")] == 0


def test_flicker_is_the_minority_colour_of_the_overlap():
    img = np.zeros((1, 4, 3), np.float32)
    img[0, :3, 1] = 1.0  # three green
    img[0, 3, 0] = 1.0   # one red
    assert stability.flicker(img, np.ones((1, 4), bool)) == 25.0


def test_moller_trumbore_holds_one_tie_rule_on_exact_coplanar_overlaps(scenes):
    # Both triangles get the same t from MT on z = 0, so the lower id wins
    # throughout; the watertight test's sheared t rounds per triangle.
    ms = stability.methods(["bvh-sah"], ["none"], ["mt", "watertight"], ["fixed"])
    rows = stability.run(scenes, ms, threads=2, only=["coplanar"], log=lambda s: None)
    flicker = {r["tri_test"]: r["flicker_pct"] for r in rows}
    assert flicker["mt"] == 0.0 and flicker["watertight"] > 5.0


def test_figure_tiles_name_their_scene_test_and_offset():
    assert stability.figure_label("closed-grid", "bvh-sah-none-mt-fixed") == "closed-grid: MT, fixed"
    assert stability.figure_label("scale-1e5", "bvh-sah-none-watertight-scaled") == "scale-1e5: watertight, scaled"


@pytest.fixture(scope="module")
def structure_rows(scenes):
    ms = stability.methods(["naive", "bvh-sah", "bvh-sbvh", "grid", "kdtree"], ["none"], ["mt"], ["fixed"])
    rows = stability.run(scenes, ms, threads=2, only=["teapot-stadium", "flat-axis", "thin-diagonal"],
                         log=lambda s: None)
    return {(r["scene"], r["accel"]): r for r in rows}


def test_every_structure_finds_naives_hits_on_its_adversarial_scenes(structure_rows):
    for (scene, accel), r in structure_rows.items():
        assert r["naive_px"] == 0, (scene, accel)


def test_a_teapot_in_a_stadium_puts_the_grid_at_naives_cost(structure_rows):
    grid, sah = structure_rows[("teapot-stadium", "grid")], structure_rows[("teapot-stadium", "bvh-sah")]
    assert grid["tests_per_ray"] > 100 * sah["tests_per_ray"]


def test_spatial_splits_cut_the_tests_on_long_thin_triangles(structure_rows):
    sbvh, sah = structure_rows[("thin-diagonal", "bvh-sbvh")], structure_rows[("thin-diagonal", "bvh-sah")]
    assert sbvh["refs_per_prim"] > 1.5 and sbvh["tests_per_ray"] < 0.6 * sah["tests_per_ray"]


def test_flat_axis_aligned_geometry_multiplies_the_kdtrees_references(structure_rows):
    assert structure_rows[("flat-axis", "kdtree")]["refs_per_prim"] > 10


def test_structure_table_lists_time_memory_and_tests(structure_rows):
    table = stability.structures_table(list(structure_rows.values()))
    assert "| teapot-stadium | grid |" in table and "tests/ray" in table and "px ≠ naive" in table


@pytest.fixture(scope="module")
def rows_double(scenes):
    ms = [m for m in stability.methods(["bvh-sah"], ["none"], ["mt", "watertight"], ["fixed", "scaled"],
                                       ["float", "double"])
          if (m["tri_test"], m["offset"]) in (("mt", "fixed"), ("watertight", "scaled"))]
    return stability.run(scenes, ms, threads=2, only=["closed-grid", "scale-1e5", "translated-1e5", "scale-1e-4"],
                         log=lambda s: None)


def pick_p(rows, scene, tri_test, offset, precision):
    return next(r for r in rows if (r["scene"], r["tri_test"], r["offset"], r["precision"]) ==
                (scene, tri_test, offset, precision))


def test_double_removes_what_float_rounding_causes(rows_double):
    assert pick_p(rows_double, "scale-1e5", "mt", "fixed", "float")["acne_pct"] > 10
    assert pick_p(rows_double, "scale-1e5", "mt", "fixed", "double")["acne_pct"] < 0.1
    assert pick_p(rows_double, "translated-1e5", "watertight", "scaled", "float")["leaks_pct"] > 30
    assert pick_p(rows_double, "translated-1e5", "watertight", "scaled", "double")["leaks_pct"] < 0.5
    assert pick_p(rows_double, "closed-grid", "mt", "fixed", "float")["cracks"] > 100
    assert pick_p(rows_double, "closed-grid", "mt", "fixed", "double")["cracks"] == 0


def test_double_does_not_fix_an_epsilon_ten_times_the_room(rows_double):
    for precision in ("float", "double"):
        assert pick_p(rows_double, "scale-1e-4", "mt", "fixed", precision)["leaks_pct"] > 30


def test_double_is_never_run_with_a_structure_of_float_kernels():
    ms = stability.methods(["bvh-wide", "bvh-sah"], ["none"], ["mt"], ["fixed"], ["float", "double"])
    assert {(m["accel"], m["precision"]) for m in ms} == {("bvh-wide", "float"), ("bvh-sah", "float"),
                                                           ("bvh-sah", "double")}
