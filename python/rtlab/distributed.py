"""Renders on a Dask cluster (dask.distributed): a sequence's frames spread
over the workers, consecutive frames together so that each worker's run
reuses geometry and structure from frame to frame as one local run does.

    from distributed import Client
    import rtlab.distributed
    written = rtlab.distributed.render_frames(paths, Client("tcp://host:8786"), out_dir="/shared/out",
                                              accel="bvh-wide")

    python3 -m rtlab.distributed --dask tcp://host:8786 -o /shared/out frame*.json

Over the network go the scenes' paths and the settings, and back each
image's path and digest: the workers read the scenes and write the images
where the paths say, so both must be on storage every worker sees. With
out_dir=None the images come back instead, as uint8 arrays. A frame's
pixels depend on its scene and settings alone (the sampler is a function
of seed, pixel, sample and dimension), so they are the bytes of a local
run, on any worker, and also when Dask re-runs the part of a worker that
died.
"""
import argparse
import hashlib
import sys
from pathlib import Path


def runs_of(paths, parts):
    """paths cut into at most `parts` runs of consecutive frames, of sizes
    that differ by at most one."""
    paths, parts = list(paths), max(1, min(parts, len(paths)))
    size, extra = divmod(len(paths), parts)
    out, at = [], 0
    for k in range(parts):
        n = size + (k < extra)
        out.append(paths[at:at + n])
        at += n
    return [r for r in out if r]


def render_run(paths, out_dir, settings):
    """On a worker: the frames in order as one sequence. Returns, per
    camera of each frame, (image path, sha256 of its file) when out_dir is
    given, else (image name, uint8 array)."""
    import rtlab
    import rtlab.compare
    done = []
    for scene in rtlab.sequence(paths):
        for cam in scene.cameras:
            if out_dir is None:
                done.append((cam.image_name, rtlab.compare.to_bytes(scene.render(cam.index, **settings))))
                continue
            target = Path(out_dir) / cam.image_name
            scene.render_file(target, cam.index, **settings)
            done.append((str(target), hashlib.sha256(target.read_bytes()).hexdigest()))
    return done


def render_frames(paths, client, out_dir=None, parts=None, **settings):
    """Renders the scenes `paths` (an animation's frames, in order) on the
    cluster of `client`, in `parts` runs of consecutive frames (default:
    one per worker thread), with render settings as Scene.render takes
    them. Returns render_run's answers of every run, in frame order."""
    paths = [str(Path(p).resolve()) for p in paths]
    if out_dir is not None:
        Path(out_dir).mkdir(parents=True, exist_ok=True)
        out_dir = str(Path(out_dir).resolve())
    if parts is None:
        parts = sum(w.get("nthreads", 1) for w in client.scheduler_info()["workers"].values()) or 1
    futures = [client.submit(render_run, run, out_dir, settings, pure=False) for run in runs_of(paths, parts)]
    return [item for answer in client.gather(futures) for item in answer]


def main(argv=None):
    ap = argparse.ArgumentParser(description="render a sequence of scenes on a Dask cluster")
    ap.add_argument("scenes", nargs="+", help="the frames, in order")
    ap.add_argument("--dask", metavar="ADDRESS", required=True, help="the Dask scheduler's address")
    ap.add_argument("-o", "--output", default=".", help="folder for the images, which every worker must see")
    ap.add_argument("--accel", help="accelerator (default: the library's)")
    args = ap.parse_args(argv)
    from distributed import Client
    settings = {"accel": args.accel} if args.accel else {}
    with Client(args.dask) as client:
        for path, digest in render_frames(args.scenes, client, out_dir=args.output, **settings):
            print(f"{path} sha256={digest}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
