"""Renders from several Python threads at once, as a Dask worker with more
than one thread makes them: the library releases the GIL for a render
(ctypes does, for every call), and four scenes rendered together give the
bytes each gives alone."""
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

import rtlab

SCENES = Path(__file__).resolve().parents[2] / "experiments" / "scenes"
JOBS = [("demo_small.json", {"accel": "bvh-sah"}), ("demo_sampled.json", {"accel": "bvh-median", "spp": "4"}),
        ("adaptive_slit.json", {"accel": "grid", "spp": "2"}), ("degenerate_smooth.json", {"accel": "kdtree"})]


def render(job):
    name, settings = job
    with rtlab.Scene.load(SCENES / name) as s:
        return np.array(s.render(threads=2, **settings))


def test_four_scenes_rendered_from_four_threads_give_the_images_each_gives_alone():
    alone = [render(j) for j in JOBS]
    with ThreadPoolExecutor(len(JOBS)) as pool:
        for _ in range(3):
            together = list(pool.map(render, JOBS))
            assert all(np.array_equal(a, b) for a, b in zip(alone, together))


def test_a_render_lets_other_python_threads_run():
    started, done, out = threading.Event(), threading.Event(), {}

    def work():
        with rtlab.Scene.load(SCENES / "demo.json") as s:
            started.set()
            out["t0"] = time.perf_counter()
            s.render(accel="bvh-sah", threads=1)
            out["t1"] = time.perf_counter()
        done.set()

    t = threading.Thread(target=work)
    t.start()
    started.wait()
    ticks = []
    while not done.is_set():
        ticks.append(time.perf_counter())
    t.join()
    # Held, the GIL would stop this loop for the call but a switch
    # interval or two at its ends: one gap of most of the call.
    t0, t1 = out["t0"], out["t1"]
    inside = [t0] + [x for x in ticks if t0 < x < t1] + [t1]
    longest = max(b - a for a, b in zip(inside, inside[1:]))
    assert t1 - t0 > 0.05 and longest < 0.5 * (t1 - t0)
