"""kind = "frames": sequences instead of scenes (an animation's frames):
each sequence x variant rendered in one run, each scene loaded as the next
of the one before, and frame by frame alone, both timed whole; every frame
must be byte-identical to its scene rendered alone."""
import statistics
import time

from . import compare, config as cfg
from .kind import timing_fields, timing_rows
from .scene import Scene, sequence
from .table import frames_markdown


def _frames_in_one_run(paths, settings):
    """Every frame's images, each scene loaded as the next of the one
    before, and what was reused; frames = the sequence's length unless the
    variant sets it, as `rtlab a.json b.json ...` does."""
    settings = {"frames": len(paths), **settings}
    images, reused, saved, builds = [], 0, 0.0, []
    trees = dict.fromkeys(TREE_STATS, 0)
    for scene in sequence(paths):
        scene.commit(**settings)
        builds.append(0.0 if scene.reused else scene.layout_ms + scene.build_ms)
        if not scene.reused:
            stats = scene.stats()
            for k in trees:
                trees[k] += int(stats.get(f"accel.trees_{k}", 0))
        images.append(compare.images(scene, settings))
        reused += scene.reused
        saved += scene.reused_ms
    return images, reused, saved, builds, trees


# What a sequence's frames kept of the frame before's mesh trees (rebuild changed, refit).
TREE_STATS = ("kept", "rebuilt", "refitted")


def _frames_alone(paths, settings):
    images = []
    for path in paths:
        with Scene.load(path) as scene:
            scene.commit(**settings)
            images.append(compare.images(scene, settings))
    return images


def run_frames_cell(paths, settings, repetitions):
    """One sequence x variant: `repetitions` times the whole sequence in one
    run, then frame by frame alone, each timed whole (wall ms, in this
    process: parse, layout, build, render). The last repetition's frames
    are compared with their alone renders. Plain values in and out."""
    with Scene.load(paths[0]) as warm:  # the PLY files into the page cache
        warm.commit(**settings)
    one_ms, alone_ms = [], []
    for _ in range(repetitions):
        t0 = time.perf_counter()
        seq, reused, saved, builds, trees = _frames_in_one_run(paths, settings)
        t1 = time.perf_counter()
        alone = _frames_alone(paths, settings)
        t2 = time.perf_counter()
        one_ms.append((t1 - t0) * 1e3)
        alone_ms.append((t2 - t1) * 1e3)
    frames = [[compare.diff(a, b) for a, b in zip(x, y)] for x, y in zip(seq, alone)]
    diffs = [d for frame in frames for d in frame]
    identical = sum(all(d["identical"] for d in frame) for frame in frames)
    later = builds[1:] or builds
    return {"frames": len(paths), "sequence_ms": one_ms, "alone_ms": alone_ms, "reused": reused, "saved_ms": saved,
            "build_ms": builds[0], "later_build_ms": statistics.median(later),
            **{f"trees_{k}": v for k, v in trees.items()}, "identical_frames": identical, "mae": max(d["mae"] for d in diffs),
            "pct_off": max(d["pct_off"] for d in diffs), "psnr": min(d["psnr"] for d in diffs)}


class Frames:
    name = "frames"
    COUNTS = ("frames", "reused", "later_build_ms", *(f"trees_{k}" for k in TREE_STATS), "identical_frames",
              "saved_pct")
    TIMED = ("sequence_ms", "alone_ms")

    def run(self, conf, runner, course_override, image_dir, log):
        """The rows of a frames experiment: a sequence x variant each."""
        sequences = cfg.sequence_list(conf, log)
        jobs = [(run_frames_cell, [str(p) for p in paths], v.settings, conf.repetitions)
                for _, paths in sequences for v in conf.variants]
        log(f"{conf.name}: {len(sequences)} sequence(s) x {len(conf.variants)} variant(s), {conf.repetitions} timed "
            f"run(s) each way")
        cells = iter(runner(jobs))
        rows = []
        for label, paths in sequences:
            for v in conf.variants:
                c = next(cells)
                one, alone = statistics.median(c["sequence_ms"]), statistics.median(c["alone_ms"])
                rows.append({"scene": label, "variant": v.name, "settings": v.settings, **c,
                             "saved_pct": 100 * (1 - one / alone) if alone > 0 else 0.0,
                             "identical_to_reference": c["identical_frames"] == c["frames"],
                             "gate_ok": c["identical_frames"] == c["frames"]})
                log(f"  {label:32s} {v.name:14s} {c['frames']} frames: one run {one:8.1f} ms, alone {alone:8.1f} ms, "
                    f"{c['identical_frames']} identical" + ("" if rows[-1]["gate_ok"] else "  FRAMES DIFFER"))
        return rows

    def markdown(self, conf, rows):
        return frames_markdown(rows, [v.name for v in conf.variants], conf.repetitions)

    def csv_fields(self, conf, rows):
        return timing_fields(rows, self.TIMED, self.COUNTS)

    def csv_rows(self, conf, rows, meta):
        return timing_rows(rows, meta, self.TIMED, self.COUNTS)


KIND = Frames()
