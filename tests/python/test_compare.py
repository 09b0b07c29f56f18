"""Image comparison (OpenImageIO) and the PNG-exact 8-bit conversion."""
import numpy as np

from rtlab import compare


def test_identical_images_have_zero_error():
    a = np.random.default_rng(1).integers(0, 256, (20, 30, 3), dtype=np.uint8)
    d = compare.diff(a, a.copy())
    assert d["mae"] == 0 and d["pct_off"] == 0 and d["identical"] and d["psnr"] == float("inf")


def test_one_changed_pixel_is_counted():
    a = np.zeros((10, 10, 3), np.uint8)
    b = a.copy()
    b[3, 4] = (0, 90, 0)
    d = compare.diff(a, b)
    assert d["pct_off"] == 1.0  # 1 pixel of 100
    assert abs(d["mae"] - 90 / 300) < 1e-6
    assert not d["identical"] and d["psnr"] < 100


def test_a_difference_of_eight_is_not_off():
    a = np.full((10, 10, 3), 100, np.uint8)
    b = a.copy()
    b[0, 0, 0] = 108
    assert compare.diff(a, b)["pct_off"] == 0
    b[0, 0, 0] = 109
    assert compare.diff(a, b)["pct_off"] == 1.0


def test_to_bytes_clamps_and_truncates_like_the_png_writer():
    v = np.array([-5, np.nan, 0.49, 0.99, 1.5, 254.49, 254.99, 255, 1e9], dtype=np.float32)
    assert compare.to_bytes(v).tolist() == [0, 0, 0, 0, 1, 254, 254, 255, 255]


def test_written_and_read_images_round_trip(tmp_path):
    a = np.random.default_rng(2).integers(0, 256, (7, 9, 3), dtype=np.uint8)
    compare.write_image(tmp_path / "a.png", a)
    assert np.array_equal(compare.read_image(tmp_path / "a.png"), a)
