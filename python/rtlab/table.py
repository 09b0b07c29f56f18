"""The markdown ablation table: one row per scene, a time column per
variant, speed-ups against the baseline, the image error beside, and a
mark on every variant whose image failed its gate."""
import math
import statistics


def _ms(row):
    t = row["render_ms"]
    return f"{statistics.median(t):.1f} ({min(t):.1f}–{max(t):.1f})"


def _err(row):
    psnr = "∞" if math.isinf(row["psnr"]) else f"{row['psnr']:.1f}"
    return f"{row['mae']:.2f} / {row['pct_off']:.2f} % / {psnr}"


def _column(row, name):
    """A build_ms or statistics column of a row, formatted; bytes in MiB."""
    value = row["build_ms"] if name == "build_ms" else row["stats"].get(name)
    if value is None:
        return "—"
    if name.endswith("bytes"):
        return f"{value / 2**20:.2f}"
    return f"{value:.1f}" if name.endswith("_ms") else f"{value:.2f}" if name.endswith("per_ray") else f"{value:g}"


def _mark(row, name, flagged):
    """" ⚠" for a row that failed its gate (named in flagged), else ""."""
    if row["gate_ok"]:
        return ""
    flagged.append(name)
    return " ⚠"


def _label(name):
    return {"build_ms": "build ms"}.get(name, name.replace("_", " ") + (" MiB" if name.endswith("bytes") else ""))


def _footer(reference, own_reference, baseline, others, flagged):
    ref = "the course reference image" if reference == "course" else f"the {reference[8:]} render"
    if reference == "course" and own_reference:
        ref += f" (other scenes: the {own_reference[8:]} render)"
    speed = f" Speed-up: {baseline} time ÷ variant time." if others else ""
    lines = ["", f"Render phase in ms: median (min–max). Error against {ref}: MAE (0–255) / % of pixels off by "
                 f"more than 8 / PSNR dB.{speed}"]
    if flagged:
        lines.append("⚠ image differs from the reference beyond its gate, so its time is not comparable: "
                     + ", ".join(flagged) + ".")
    return lines


def long_markdown(rows, variants, baseline, reference, columns=(), own_reference=""):
    """The same cells, one row per scene and variant: for many variants
    with several columns each, where the wide table would not fit."""
    by = {(r["scene"], r["variant"]): r for r in rows}
    head = ["scene", "variant", "ms"] + [_label(c) for c in columns] + [f"speed-up", "error"]
    lines = ["| " + " | ".join(head) + " |", "|---|---|" + "---:|" * (len(head) - 3) + "---|"]
    flagged = []
    for s in dict.fromkeys(r["scene"] for r in rows):
        base = by.get((s, baseline))
        for v in variants:
            r = by.get((s, v))
            if r is None:
                continue
            mark = _mark(r, f"{s} / {v}", flagged)
            ok = base and statistics.median(r["render_ms"]) > 0
            speed = f"{statistics.median(base['render_ms']) / statistics.median(r['render_ms']):.2f}×" if ok else "—"
            lines.append("| " + " | ".join([s, v, _ms(r) + mark] + [_column(r, c) for c in columns] +
                                           [speed, _err(r)]) + " |")
    return "\n".join(lines + _footer(reference, own_reference, baseline, variants, flagged)) + "\n"


def markdown(rows, variants, baseline, reference, columns=(), own_reference=""):
    """rows: dicts with scene, variant, render_ms (list), build_ms, mae,
    pct_off, psnr, gate_ok, stats; variants: names in column order;
    columns: build_ms or statistics names shown per variant after the
    times (e.g. accel.bytes)."""
    by = {(r["scene"], r["variant"]): r for r in rows}
    scenes = list(dict.fromkeys(r["scene"] for r in rows))
    others = [v for v in variants if v != baseline]
    head = ["scene"] + [f"{v} ms" for v in variants] + [f"{v} {_label(c)}" for c in columns for v in variants] + \
           [f"speed-up {v}" for v in others] + [f"{v} error" for v in variants]
    lines = ["| " + " | ".join(head) + " |", "|---|" + "---:|" * (len(head) - 1)]
    flagged = []
    for s in scenes:
        cells = [s]
        for v in variants:
            r = by.get((s, v))
            if r is None:
                cells.append("—")
                continue
            mark = _mark(r, f"{s} / {v}", flagged)
            cells.append(_ms(r) + mark)
        cells += [_column(by[(s, v)], c) if (s, v) in by else "—" for c in columns for v in variants]
        base = by.get((s, baseline))
        for v in others:
            r = by.get((s, v))
            ok = base and r and statistics.median(r["render_ms"]) > 0
            cells.append(f"{statistics.median(base['render_ms']) / statistics.median(r['render_ms']):.2f}×"
                         if ok else "—")
        cells += [_err(by[(s, v)]) if (s, v) in by else "—" for v in variants]
        lines.append("| " + " | ".join(cells) + " |")
    lines += _footer(reference, own_reference, baseline, others, flagged)
    return "\n".join(lines) + "\n"


def frames_markdown(rows, variants, repetitions):
    """A frames experiment: per sequence and variant, the whole sequence
    in one run against its frames rendered alone, and whether every frame
    came out the same."""
    by = {(r["scene"], r["variant"]): r for r in rows}
    lines = ["| sequence | variant | frames | one run ms | each alone ms | saved | build ms, frame 1 | later frames | "
             "reused | mesh trees kept / rebuilt / refitted | frames identical |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    flagged = []
    for s in dict.fromkeys(r["scene"] for r in rows):
        for v in variants:
            r = by.get((s, v))
            if r is None:
                continue
            mark = _mark(r, f"{s} / {v}", flagged)
            trees = "/".join(str(r.get(f"trees_{k}", 0)) for k in ("kept", "rebuilt", "refitted"))
            lines.append(f"| {s} | {v} | {r['frames']} | {_range(r['sequence_ms'])} | {_range(r['alone_ms'])} | "
                         f"{r['saved_pct']:.0f} % | {r['build_ms']:.1f} | {r.get('later_build_ms', 0):.1f} | "
                         f"{r['reused']} | {trees} | {r['identical_frames']}{mark} |")
    lines += ["", f"Wall ms of the whole sequence in one process (parse, layout, build, render; no image writes, no "
                  f"process starts), median (min–max) of {repetitions}. One run: each scene loaded as the next of "
                  f"the one before, which takes over its geometry and structure when they are the same (frames = "
                  f"the sequence's length, as the CLI sets it). Alone: each frame loaded, built and rendered on its "
                  f"own. Reused: frames that took over the structure. Build ms: layout and build of the first frame, and the "
                  f"median of the later frames' (0 where reused). Mesh trees: over the run, those kept from the "
                  f"frame before, built, and refitted (rebuild changed or refit; 0/0/0 where a structure keeps no "
                  f"trees or every frame took over the whole). Frames identical: byte for byte to alone."]
    if flagged:
        lines.append("⚠ frames differ from their scene rendered alone: " + ", ".join(flagged) + ".")
    return "\n".join(lines) + "\n"


def _range(times):
    return f"{statistics.median(times):.0f} ({min(times):.0f}–{max(times):.0f})"


def cheapest_markdown(rows, tolerance, base):
    """A cheapest experiment: per scene, the setting the search chose and
    what it saves against the defaults."""
    lines = ["| scene | defaults ms | cheapest within tolerance | ms | speed-up | MAE | px8 % | tried |",
             "|---|---:|---|---:|---:|---:|---:|---:|"]
    own = False
    for r in rows:
        speed = f"{r['default_ms'] / r['render_ms_median']:.2f}×" if r["gate_ok"] and r["render_ms_median"] > 0 else "—"
        mark = "" if r["reference"] == "course" else " †"
        own |= bool(mark)
        lines.append(f"| {r['scene']}{mark} | {r['default_ms']:.1f} | {r['variant']} | {r['render_ms_median']:.1f} | "
                     f"{speed} | {r['mae']:.3f} | {r['pct_off']:.3f} | {len(r['tried'])} |")
    settings = ", ".join(f"{k} {v}" for k, v in base.items()) or "the defaults"
    lines += ["", f"Render ms over the scene's cameras, median; on top of {settings}. Error of the chosen setting "
                  f"against the course's reference image, the worst camera: MAE (0–255), % of pixels off by more "
                  f"than 8; tolerance {tolerance}. The chosen setting is the fastest within tolerance, or among "
                  f"those within 3 % of it the one that changes the fewest knobs; \"defaults\" means no knob "
                  f"pays. Tried: settings measured."]
    if own:
        lines.append("† no course image: compared with the scene rendered at the defaults.")
    return "\n".join(lines) + "\n"
