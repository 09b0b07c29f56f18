#!/usr/bin/env python3
"""Writes large, valid scenes in the course format, to measure scaling past
the course scenes: a scene JSON plus its mesh as a binary little-endian PLY.

    /usr/bin/python3 experiments/generate.py bumpy-sphere --triangles 1000000 -o build/generated
    /usr/bin/python3 experiments/generate.py terrain --triangles 2000000 -o build/generated
    /usr/bin/python3 experiments/generate.py instances --copies 1000 --triangles 5000 -o build/generated
    /usr/bin/python3 experiments/generate.py instances --copies 400 --motion 3 --spp 4 -o build/generated
    /usr/bin/python3 experiments/generate.py stability --scene thin-diagonal -o build/generated
    /usr/bin/python3 experiments/generate.py orbit --frames 60 --triangles 20000 -o build/generated/orbit
    /usr/bin/python3 experiments/generate.py deform --frames 30 --triangles 60000 [--vary-count] -o build/generated/deform

instances: one bumpy-sphere mesh drawn by --copies MeshInstances on a grid,
each turned, scaled and moved (what instancing is for: flattened, it is
copies x triangles); with --motion L each moves L during the exposure
(MotionBlur, along x or z in turn: the swept boxes overlap where the
instances at time 0 and 1 do not) and the camera takes --spp samples.
stability: one scene of the stability study
(experiments/stability/generate.py, which defines them), for an ablation
to list. orbit: --frames scene files of one bumpy sphere (one PLY they
all read) seen by a camera going once round it, frame k at 360 k / N
degrees: an animation whose geometry never changes. deform: --frames
scene files of a static terrain (one PLY they all read) under a bumpy
sphere whose ripples move, each frame's sphere in its own PLY (as the
course's fluid animation stores its water); with --vary-count the
sphere's triangle count changes from frame to frame too (no refit can
follow it). --name-only prints
the scene's file name (orbit: the first frame's) and writes nothing. Standard library only; 1M triangles take a few seconds.
"""
import argparse
import json
import math
import random
import struct
import sys
from array import array
from pathlib import Path


def scatter_direction(cell):
    # A fixed pseudo-random direction per patch of the sphere (a splash's drops).
    rng = random.Random(hash(cell) & 0xffffffff)
    return [rng.uniform(-1, 1) for _ in range(3)]


def bumpy_sphere(triangles, phase=0.0, scatter=0.0):
    # A UV sphere of nu x nv quads whose radius ripples (the ripples moved
    # along by phase); 2 nu (nv - 1) triangles. scatter: each of 8 x 8
    # patches moved that far along a direction of its own, the triangles
    # between them stretched (a refitted tree's boxes then grow apart).
    nv = max(4, int(math.sqrt(triangles / 4)))
    nu = max(4, triangles // (2 * (nv - 1)))
    xyz = array("f")
    for j in range(nv + 1):
        th = math.pi * j / nv
        for i in range(nu):
            ph = 2 * math.pi * i / nu
            r = (1 + 0.05 * math.sin(9 * th + phase) * math.cos(11 * ph)
                 + 0.02 * math.sin(31 * ph + 17 * th + 2 * phase))
            d = scatter_direction((8 * j // (nv + 1), 8 * i // nu)) if scatter else (0, 0, 0)
            xyz.extend((r * math.sin(th) * math.cos(ph) + scatter * d[0], r * math.cos(th) + scatter * d[1],
                        r * math.sin(th) * math.sin(ph) + scatter * d[2]))
    faces = array("i")
    for j in range(nv):
        for i in range(nu):
            a, b = j * nu + i, j * nu + (i + 1) % nu
            c, d = a + nu, b + nu
            if j > 0:
                faces.extend((a, b, c))
            if j < nv - 1:
                faces.extend((b, d, c))
    camera = {"Position": "0 0.3 3.2", "GazePoint": "0 0 0"}
    return xyz, faces, camera


def terrain(triangles):
    # An n x n height field of summed sines; 2 (n - 1)^2 triangles.
    n = max(3, int(math.sqrt(triangles / 2)) + 1)
    xyz = array("f")
    for j in range(n):
        for i in range(n):
            x, z = 4 * i / (n - 1) - 2, 4 * j / (n - 1) - 2
            h = sum(0.3 / k * math.sin(k * 1.7 * x + k * k) * math.cos(k * 1.3 * z - k) for k in range(1, 7))
            xyz.extend((x, h, z))
    faces = array("i")
    for j in range(n - 1):
        for i in range(n - 1):
            a = j * n + i
            faces.extend((a, a + n, a + 1, a + 1, a + n, a + n + 1))
    camera = {"Position": "0 2.2 3.6", "GazePoint": "0 -0.2 0"}
    return xyz, faces, camera


def write_ply(path, xyz, faces):
    with open(path, "wb") as f:
        f.write((f"ply\nformat binary_little_endian 1.0\ncomment rtlab experiments/generate.py\n"
                 f"element vertex {len(xyz) // 3}\nproperty float x\nproperty float y\nproperty float z\n"
                 f"element face {len(faces) // 3}\nproperty list uchar int vertex_indices\nend_header\n").encode())
        if sys.byteorder != "little":
            xyz.byteswap()
            faces.byteswap()
        xyz.tofile(f)
        record = struct.Struct("<B3i")
        buf = bytearray(record.size * (len(faces) // 3))
        for t in range(len(faces) // 3):
            record.pack_into(buf, t * record.size, 3, faces[3 * t], faces[3 * t + 1], faces[3 * t + 2])
        f.write(buf)


def scene_json(name, ply, camera, smooth):
    return {"Scene": {
        "MaxRecursionDepth": "2", "BackgroundColor": "20 30 50",
        "ShadowRayEpsilon": "1e-4", "IntersectionTestEpsilon": "1e-6",
        "Cameras": {"Camera": {"_id": "1", "_type": "lookAt", **camera, "Up": "0 1 0", "FovY": "40",
                               "NearDistance": "1", "ImageResolution": "1024 768", "ImageName": name + ".png"}},
        "Lights": {"AmbientLight": "20 20 20",
                   "PointLight": {"_id": "1", "Position": "3 5 4", "Intensity": "30000 30000 30000"}},
        "Materials": {"Material": {"_id": "1", "AmbientReflectance": "1 1 1", "DiffuseReflectance": "0.6 0.55 0.5",
                                   "SpecularReflectance": "0.3 0.3 0.3", "PhongExponent": "20"}},
        "VertexData": {"_data": "0 0 0", "_type": "xyz"},
        "Objects": {"Mesh": {"_id": "1", "Material": "1", "_shadingMode": "smooth" if smooth else "flat",
                             "Faces": {"_plyFile": ply}}}}}


def instanced(scene, copies, motion=0.0, spp=1):
    """Draws the scene's mesh again as `copies` MeshInstances on a square
    grid in x-z, each turned about y, scaled and moved; a floor under them;
    the camera over the field."""
    side = math.ceil(math.sqrt(copies))
    xf = {"Rotation": [], "Scaling": [], "Translation": []}
    instances = []
    for k in range(copies):
        i, j = k % side, k // side
        scale = 0.6 + 0.4 * ((k * 7) % 11) / 10
        xf["Rotation"].append({"_id": str(k + 1), "_data": f"{(k * 37) % 360} 0 1 0"})
        xf["Scaling"].append({"_id": str(k + 1), "_data": f"{scale:g} {scale:g} {scale:g}"})
        xf["Translation"].append({"_id": str(k + 1), "_data": f"{2.5 * (i - side / 2):g} 0 {-2.5 * j:g}"})
        instances.append({"_id": str(k + 2), "_baseMeshId": "1", "Transformations": f"r{k + 1} s{k + 1} t{k + 1}"})
        if motion:
            instances[-1]["MotionBlur"] = f"{motion:g} 0 0" if k % 2 else f"0 0 {motion:g}"
    sc = scene["Scene"]
    sc["Transformations"] = xf
    sc["Objects"]["MeshInstance"] = instances
    sc["VertexData"]["_data"] = "0 -1 0"
    sc["Objects"]["Plane"] = {"_id": "1", "Material": "1", "Point": "1", "Normal": "0 1 0"}
    far = 2.5 * side
    cam = sc["Cameras"]["Camera"]
    cam.update({"Position": f"0 {0.45 * far:g} {0.35 * far + 3:g}", "GazePoint": f"0 0 {-0.45 * far:g}",
                "ImageResolution": "640 480"})
    if spp > 1:
        cam["NumSamples"] = str(spp)
    sc["Lights"]["PointLight"]["Position"] = f"{far:g} {far:g} {far:g}"
    sc["Lights"]["PointLight"]["Intensity"] = f"{3000 * far * far:g} {3000 * far * far:g} {3000 * far * far:g}"
    return scene


def stability_scene(name, out):
    """Writes the stability study's scene `name` into out."""
    import importlib.util
    spec = importlib.util.spec_from_file_location("stability_generate",
                                                  Path(__file__).resolve().parent / "stability" / "generate.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    if name not in mod.SCENES:
        sys.exit(f"generate.py: --scene: '{name}' is not one of: {', '.join(mod.SCENES)}")
    out.mkdir(parents=True, exist_ok=True)
    mod.SCENES[name](out)


def frames_named(args, base, xyz, faces):
    """The name of frame k of a sequence whose frames all read base.ply,
    as a function of k, having written base.ply; or, with --name-only,
    None, having printed frame 0's scene file name."""
    frame = lambda k: f"{base}-f{k:04d}"
    if args.name_only:
        print(frame(0) + ".json")
        return None
    args.output.mkdir(parents=True, exist_ok=True)
    write_ply(args.output / (base + ".ply"), xyz, faces)
    return frame


def orbit(args):
    """Writes orbit-T.ply and orbit-T-fKKKK.json for K < frames."""
    xyz, faces, _ = bumpy_sphere(args.triangles or 20000)
    base = f"orbit-{len(faces) // 3}"
    frame = frames_named(args, base, xyz, faces)
    if frame is None:
        return
    for k in range(args.frames):
        a = 2 * math.pi * k / args.frames
        camera = {"Position": f"{3.2 * math.sin(a):.6f} 0.6 {3.2 * math.cos(a):.6f}", "GazePoint": "0 0 0"}
        scene = scene_json(frame(k), base + ".ply", camera, True)
        scene["Scene"]["Cameras"]["Camera"]["ImageResolution"] = "320 240"
        (args.output / (frame(k) + ".json")).write_text(json.dumps(scene, indent=2) + "\n")
    print(args.output / (frame(0) + ".json"))


def deform(args):
    """Writes deform-S-M[-vary].ply (the static mesh, a terrain of about
    2/3 of --triangles) and, per frame K, deform-...-fKKKK.ply (the moving
    mesh: a bumpy sphere of about 1/3, its ripples moved along; with
    --vary-count also its size, so that its triangle count changes from
    frame to frame) and deform-...-fKKKK.json, which reads both."""
    total = args.triangles or 60000
    ground, ground_faces, _ = terrain(2 * total // 3)
    for k in range(1, len(ground), 3):
        ground[k] -= 1.4  # under the sphere
    sizes = [total // 3 * (4 + k % 3) // 4 if args.vary_count else total // 3 for k in range(args.frames)]
    base = (f"deform-{len(ground_faces) // 3}-{sizes[0]}" + ("-vary" if args.vary_count else "") +
            (f"-scatter{args.scatter:g}" if args.scatter else ""))
    frame = frames_named(args, base, ground, ground_faces)
    if frame is None:
        return
    for k in range(args.frames):
        xyz, faces, _ = bumpy_sphere(sizes[k], phase=2 * math.pi * k / args.frames,
                                     scatter=args.scatter * k / max(1, args.frames - 1))
        write_ply(args.output / (frame(k) + ".ply"), xyz, faces)
        scene = scene_json(frame(k), base + ".ply", {"Position": "0 1.2 4.2", "GazePoint": "0 -0.3 0"}, True)
        sc = scene["Scene"]
        sc["Cameras"]["Camera"]["ImageResolution"] = "320 240"
        sc["Materials"]["Material"] = [sc["Materials"]["Material"],
                                       {"_id": "2", "AmbientReflectance": "1 1 1", "DiffuseReflectance": "0.2 0.35 0.6",
                                        "SpecularReflectance": "0.6 0.6 0.6", "PhongExponent": "60"}]
        sc["Objects"]["Mesh"] = [sc["Objects"]["Mesh"], {"_id": "2", "Material": "2", "_shadingMode": "smooth",
                                                          "Faces": {"_plyFile": frame(k) + ".ply"}}]
        (args.output / (frame(k) + ".json")).write_text(json.dumps(scene, indent=2) + "\n")
    print(args.output / (frame(0) + ".json"))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("kind", choices=["bumpy-sphere", "terrain", "instances", "stability", "orbit", "deform"])
    ap.add_argument("--frames", type=int, default=60, help="orbit, deform: frames (scene files)")
    ap.add_argument("--vary-count", action="store_true", help="deform: the moving mesh's triangle count changes")
    ap.add_argument("--scatter", type=float, default=0.0,
                    help="deform: patches of the moving mesh fly apart, this far by the last frame")
    ap.add_argument("--scene", help="stability: the scene's name (experiments/stability/generate.py)")
    ap.add_argument("--triangles", type=int, help="of the mesh (default 1000000; instances: 5000)")
    ap.add_argument("--copies", type=int, default=1000, help="instances: MeshInstances of the mesh")
    ap.add_argument("--flat", action="store_true", help="flat shading (default smooth)")
    ap.add_argument("--motion", type=float, default=0.0, help="instances: how far each moves in the exposure")
    ap.add_argument("--spp", type=int, default=1, help="instances: the camera's NumSamples")
    ap.add_argument("--name-only", action="store_true", help="print the scene's file name, write nothing")
    ap.add_argument("-o", "--output", type=Path, default=Path("."))
    args = ap.parse_args()
    if args.kind == "stability":
        if not args.scene:
            ap.error("stability needs --scene NAME")
        if not args.name_only:
            stability_scene(args.scene, args.output)
        print(f"{args.scene}.json" if args.name_only else args.output / f"{args.scene}.json")
        return
    if args.kind in ("orbit", "deform") and args.frames < 1:
        ap.error("--frames: must be at least 1")
    if args.kind == "orbit":
        return orbit(args)
    if args.kind == "deform":
        return deform(args)
    triangles = args.triangles or (5000 if args.kind == "instances" else 1_000_000)
    xyz, faces, camera = (terrain if args.kind == "terrain" else bumpy_sphere)(triangles)
    name = f"{args.kind}-{len(faces) // 3}" + (f"x{args.copies}" if args.kind == "instances" else "")
    if args.kind == "instances" and args.motion:
        name += f"-motion{args.motion:g}-spp{args.spp}"
    if args.name_only:
        print(name + ".json")
        return
    args.output.mkdir(parents=True, exist_ok=True)
    write_ply(args.output / (name + ".ply"), xyz, faces)
    scene = scene_json(name, name + ".ply", camera, not args.flat)
    if args.kind == "instances":
        scene = instanced(scene, args.copies, args.motion, args.spp)
    (args.output / (name + ".json")).write_text(json.dumps(scene, indent=2) + "\n")
    print(args.output / (name + ".json"))


if __name__ == "__main__":
    main()
