"""Renders on a Dask cluster (dask.distributed): a sequence's frames spread
over the workers, consecutive frames together so that each worker's run
reuses geometry and structure from frame to frame as one local run does;
or one heavy frame cut into bands of rows that the workers render and the
client puts together.

    from distributed import Client
    import rtlab.distributed
    written = rtlab.distributed.render_frames(paths, Client("tcp://host:8786"), out_dir="/shared/out",
                                              accel="bvh-wide")

    image = rtlab.distributed.render_tiles("/shared/frame.json", client, spp=900)   # H x W x 3 uint8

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
    # A run is a sequence, as the CLI's: each frame keeps what it can of
    # the one before (rebuild changed), levels auto building a tree per mesh.
    settings = {"frames": len(paths), **settings}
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


def render_band(path, camera, y0, y1, settings):
    """On a worker: rows [y0, y1) of the camera's image, as (radiance,
    samples, variance) float32 arrays (the last two None for one sample a
    pixel)."""
    import numpy as np
    import rtlab
    with rtlab.Scene.load(path) as scene:
        width = scene.cameras[scene._camera_index(camera)].width
        img = scene.render_region(0, y0, width, y1, camera, **settings)
        copy = lambda a: None if a is None else np.array(a)  # noqa: E731 (the library's buffer goes with img)
        return np.array(img), copy(img.samples), copy(img.variance)


def render_bands(path, client, camera=0, bands=None, **settings):
    """One frame of the scene at `path` in `bands` bands of rows (default:
    four per worker thread, so that a slow worker holds up less), rendered
    on the cluster and put together: (radiance, samples, variance) as a
    local render gives them, value for value."""
    import numpy as np
    import rtlab
    path = str(Path(path).resolve())
    with rtlab.Scene.load(path) as scene:
        height = scene.cameras[scene._camera_index(camera)].height
    if bands is None:
        bands = 4 * (sum(w.get("nthreads", 1) for w in client.scheduler_info()["workers"].values()) or 1)
    rows = runs_of(range(height), bands)
    futures = [client.submit(render_band, path, camera, r[0], r[-1] + 1, settings, pure=False) for r in rows]
    parts = client.gather(futures)
    joined = [None if parts[0][k] is None else np.concatenate([p[k] for p in parts], axis=0) for k in range(3)]
    return tuple(joined)


def render_tiles(path, client, camera=0, bands=None, **settings):
    """render_bands' image as the H x W x 3 uint8 pixels of the PNG a local
    render writes, byte for byte."""
    import rtlab.compare
    return rtlab.compare.to_bytes(render_bands(path, client, camera, bands, **settings)[0])


def main(argv=None):
    ap = argparse.ArgumentParser(description="render a sequence of scenes, or one scene in bands, on a Dask cluster")
    ap.add_argument("scenes", nargs="+", help="the frames, in order; one scene: its image in bands of rows")
    ap.add_argument("--dask", metavar="ADDRESS", required=True, help="the Dask scheduler's address")
    ap.add_argument("-o", "--output", default=".", help="folder for the images, which every worker must see")
    ap.add_argument("--accel", help="accelerator (default: the library's)")
    ap.add_argument("--setting", action="append", default=[], metavar="NAME=VALUE",
                    help="a render setting (rtlab.h's names), as many as wanted; rtlab --dask passes its own")
    args = ap.parse_args(argv)
    from distributed import Client
    settings = {"accel": args.accel} if args.accel else {}
    for pair in args.setting:
        name, sep, value = pair.partition("=")
        if not sep or not name:
            ap.error(f"--setting: '{pair}' is not NAME=VALUE")
        settings[name] = value
    with Client(args.dask) as client:
        if len(args.scenes) == 1:
            # Each camera in bands, put together and written by the
            # library's writer: the file a local run writes, byte for byte.
            import rtlab
            with rtlab.Scene.load(args.scenes[0]) as scene:
                cameras = scene.cameras
            Path(args.output).mkdir(parents=True, exist_ok=True)
            for cam in cameras:
                target = Path(args.output) / cam.image_name
                rtlab.write_image(target, *render_bands(args.scenes[0], client, cam.index, **settings))
                print(target)
            return 0
        for path, digest in render_frames(args.scenes, client, out_dir=args.output, **settings):
            print(f"{path} sha256={digest}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
