"""Renders on a Dask cluster (rtlab.distributed): the frames of a
sequence spread over two local worker processes come back as the bytes
a local run writes, also when a worker dies mid-run."""
import hashlib
import os
import signal
import subprocess
import time

import pytest

import rtlab
import rtlab.compare
from rtlab import distributed as rd

from conftest import ROOT, orbit_frames

dask = pytest.importorskip("distributed")


def test_runs_are_consecutive_frames_of_near_equal_size():
    runs = rd.runs_of(range(7), 3)
    assert runs == [[0, 1, 2], [3, 4], [5, 6]]
    assert rd.runs_of(range(2), 5) == [[0], [1]]


@pytest.fixture(scope="module")
def frames(tmp_path_factory):
    return orbit_frames(tmp_path_factory.mktemp("orbit"), 6, 800)


@pytest.fixture(scope="module")
def cluster():
    with dask.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c, \
            dask.Client(c) as client:
        yield client


def local_digests(frames, out, **settings):
    """What one local run writes: each image's sha256."""
    out.mkdir()
    digests = {}
    for scene in rtlab.sequence(frames):
        for cam in scene.cameras:
            scene.render_file(out / cam.image_name, cam.index, **settings)
            digests[cam.image_name] = hashlib.sha256((out / cam.image_name).read_bytes()).hexdigest()
    return digests


def test_a_sequence_on_two_workers_writes_the_local_runs_bytes(frames, cluster, tmp_path):
    want = local_digests(frames, tmp_path / "local", accel="bvh-sah")
    got = rd.render_frames(frames, cluster, out_dir=tmp_path / "remote", accel="bvh-sah")
    assert [os.path.basename(p) for p, _ in got] == list(want)
    assert {os.path.basename(p): d for p, d in got} == want


def test_images_come_back_when_no_folder_is_given(frames, cluster):
    got = rd.render_frames(frames[:2], cluster, accel="bvh-sah")
    with rtlab.Scene.load(frames[1]) as s:
        want = rtlab.compare.to_bytes(s.render(accel="bvh-sah"))
    assert got[1][0] == frames[1].with_suffix(".png").name and (got[1][1] == want).all()


def test_a_worker_killed_mid_run_has_its_frames_rendered_again_the_same(frames, cluster, tmp_path):
    settings = {"accel": "bvh-sah", "spp": 24}
    want = local_digests(frames, tmp_path / "local", **settings)
    pids = cluster.run(os.getpid)
    futures = [cluster.submit(rd.render_run, run, str(tmp_path / "remote"), settings, pure=False)
               for run in rd.runs_of([str(f) for f in frames], 2)]
    (tmp_path / "remote").mkdir()
    deadline = time.time() + 30
    while time.time() < deadline and len([w for w, t in cluster.processing().items() if t]) < 2:
        time.sleep(0.05)
    victim = next(w for w, t in cluster.processing().items() if t)
    os.kill(pids[victim], signal.SIGKILL)
    got = [item for answer in cluster.gather(futures) for item in answer]
    assert {os.path.basename(p): d for p, d in got} == want
    assert pids[victim] not in cluster.run(os.getpid).values()  # it did die


SAMPLED = ROOT / "experiments" / "scenes" / "demo_sampled.json"


@pytest.mark.parametrize("precision", ["float", "double"])
def test_a_region_is_that_part_of_the_whole_image(precision):
    with rtlab.Scene.load(SAMPLED) as s:
        whole = s.render(spp=3, precision=precision)
        part = s.render_region(5, 7, 123, 61, spp=3, precision=precision)  # not on tile or block edges
        assert part.shape == (54, 118, 3)
        assert (part == whole[7:61, 5:123]).all()
        assert (part.samples == whole.samples[7:61, 5:123]).all()


@pytest.mark.parametrize("region, settings, why", [
    ((0, 0, 400, 10), {}, "outside the camera's image"),
    ((10, 10, 10, 20), {}, "empty"),
    ((0, 0, 10, 10), {"scale": 0.5}, "scale below 1"),
    ((0, 0, 10, 10), {"adaptive": 1.0}, "adaptive sampling"),
])
def test_a_region_that_cannot_be_a_part_is_refused_by_name(region, settings, why):
    with rtlab.Scene.load(SAMPLED) as s:
        with pytest.raises(rtlab.RtlabError, match=why):
            s.render_region(*region, **settings)


def test_one_sampled_frame_in_bands_on_two_workers_is_the_local_image(cluster):
    with rtlab.Scene.load(SAMPLED) as s:
        want = rtlab.compare.to_bytes(s.render(spp=4))
    got = rd.render_tiles(SAMPLED, cluster, bands=5, spp=4)
    assert got.shape == want.shape and (got == want).all()


def test_bands_put_together_carry_the_local_samples_and_variance(cluster):
    with rtlab.Scene.load(SAMPLED) as s:
        want = s.render(spp=4)
        rgb, samples, variance = rd.render_bands(SAMPLED, cluster, bands=3, spp=4)
        assert (rgb == want).all() and (samples == want.samples).all() and (variance == want.variance).all()


def test_the_cli_hands_a_sequence_and_a_single_frame_to_the_cluster(frames, cluster, tmp_path, rtlab_exe):
    address = cluster.scheduler.address
    run = lambda *args: subprocess.run([rtlab_exe, *args], capture_output=True, text=True, check=True)
    run("--quiet", "--accel", "bvh-sah", "--spp", "2", "-o", str(tmp_path / "local"), *map(str, frames[:3]))
    out = run("--dask", address, "--accel", "bvh-sah", "--spp", "2", "-o", str(tmp_path / "remote"),
              *map(str, frames[:3])).stdout
    assert out.count("sha256=") == 3
    for f in (tmp_path / "local").iterdir():
        assert f.read_bytes() == (tmp_path / "remote" / f.name).read_bytes()
    run("--quiet", "--spp", "2", "-o", str(tmp_path / "one-local"), str(SAMPLED))
    run("--dask", address, "--spp", "2", "-o", str(tmp_path / "one-remote"), str(SAMPLED))
    name = "demo_sampled.png"  # one writer, one set of chunks: the same file
    assert (tmp_path / "one-local" / name).read_bytes() == (tmp_path / "one-remote" / name).read_bytes()


def test_the_cli_refuses_dask_with_what_it_cannot_pass_on(frames, rtlab_exe):
    r = subprocess.run([rtlab_exe, "--dask", "tcp://127.0.0.1:1", "--video", "v.mp4", str(frames[0])],
                       capture_output=True, text=True)
    assert r.returncode == 1 and "--dask: not with --video" in r.stderr
