"""The markdown ablation table."""
from rtlab.table import long_markdown, markdown


def row(scene, variant, ms, gate=True, mae=0.0):
    return {"scene": scene, "variant": variant, "render_ms": ms, "build_ms": 1.0, "mae": mae, "pct_off": 0.0,
            "psnr": float("inf") if mae == 0 else 40.0, "gate_ok": gate}


def test_table_has_a_time_column_per_variant_and_speed_ups():
    t = markdown([row("bunny", "a", [100, 90, 110]), row("bunny", "b", [10, 11, 9])], ["a", "b"], "a", "course")
    lines = t.splitlines()
    assert lines[0] == "| scene | a ms | b ms | speed-up b | a error | b error |"
    assert lines[2].startswith("| bunny | 100.0 (90.0–110.0) | 10.0 (9.0–11.0) | 10.00× |")
    assert "0.00 / 0.00 % / ∞" in lines[2]


def test_a_variant_that_fails_its_gate_is_flagged_not_silently_timed():
    t = markdown([row("s", "a", [10]), row("s", "b", [5], gate=False, mae=3.0)], ["a", "b"], "a", "variant:a")
    assert "5.0 (5.0–5.0) ⚠" in t
    assert "⚠ image differs from the reference beyond its gate" in t and "s / b" in t
    assert "the a render" in t


def test_missing_cells_show_a_dash():
    t = markdown([row("s", "a", [10])], ["a", "b"], "a", "course")
    assert "| s | 10.0 (10.0–10.0) | — | — |" in t


def test_long_table_has_a_row_per_scene_and_variant():
    rows = [dict(row("s", "a", [10]), stats={"accel.bytes": 2**20}), dict(row("s", "b", [5]), stats={"accel.bytes": 0})]
    t = long_markdown(rows, ["a", "b"], "a", "course", ["accel.bytes"])
    lines = t.splitlines()
    assert lines[0] == "| scene | variant | ms | accel.bytes MiB | speed-up | error |"
    assert lines[2].startswith("| s | a | 10.0 (10.0–10.0) | 1.00 | 1.00× |")
    assert lines[3].startswith("| s | b | 5.0 (5.0–5.0) | 0.00 | 2.00× |")
