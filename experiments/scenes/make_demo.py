#!/usr/bin/env python3
"""Writes demo.json, demo_small.json and torus.ply: rtlab's own showcase scene.

One of each thing the renderer models: a Blinn-Phong floor plane, a loose
triangle, a flat mesh, a smooth PLY torus, and mirror, conductor and
dielectric spheres, lit by two point lights. Run it again after changing
it; the outputs are committed so `make demo` needs no Python.
"""
import json
import math
import struct
from pathlib import Path

HERE = Path(__file__).resolve().parent


def torus(R=0.45, r=0.16, nu=32, nv=16):
    verts = []
    for i in range(nu):
        u = 2 * math.pi * i / nu
        for j in range(nv):
            v = 2 * math.pi * j / nv
            verts.append(((R + r * math.cos(v)) * math.cos(u), r * math.sin(v), (R + r * math.cos(v)) * math.sin(u)))
    quads = []
    for i in range(nu):
        for j in range(nv):
            a, b = i * nv + j, ((i + 1) % nu) * nv + j
            c, d = ((i + 1) % nu) * nv + (j + 1) % nv, i * nv + (j + 1) % nv
            quads.append((a, d, c, b))  # outward winding
    return verts, quads


def write_ply(path, verts, faces):
    header = ("ply\nformat binary_little_endian 1.0\ncomment rtlab demo torus\n"
              f"element vertex {len(verts)}\nproperty float x\nproperty float y\nproperty float z\n"
              f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n")
    with open(path, "wb") as f:
        f.write(header.encode())
        for v in verts:
            f.write(struct.pack("<3f", *v))
        for face in faces:  # quads: the reader fan-triangulates them
            f.write(struct.pack("<B4i", 4, *face))


def nums(*xs):
    return " ".join(f"{x:g}" for x in xs)


def scene():
    vertices = [(0, -1, 0),                       # 1 floor point
                (-1.6, 0, -1.2), (1.6, 0, -1.2),  # 2 3 sphere centres (mirror, conductor)
                (0, -0.3, 0.6),                   # 4 glass sphere
                (-3, -1, -3), (3, -1, -3), (0, 2.5, -3.2),   # 5 6 7 back triangle
                (1.6, -1, 0.6), (2.4, -1, 0.6), (2.4, -1, 1.4), (1.6, -1, 1.4),  # box base 8-11
                (1.6, -0.2, 0.6), (2.4, -0.2, 0.6), (2.4, -0.2, 1.4), (1.6, -0.2, 1.4)]  # box top 12-15
    box = [8, 12, 13, 8, 13, 9, 9, 13, 14, 9, 14, 10, 10, 14, 15, 10, 15, 11, 11, 15, 12, 11, 12, 8,
           12, 15, 14, 12, 14, 13]
    mat = lambda i, **kw: {"_id": str(i), **kw}
    return {"Scene": {
        "MaxRecursionDepth": "6", "BackgroundColor": "30 40 60",
        "ShadowRayEpsilon": "1e-3", "IntersectionTestEpsilon": "1e-6",
        "Cameras": {"Camera": {"_id": "1", "_type": "lookAt", "Position": "0 1.2 5", "GazePoint": "0 -0.2 0",
                               "Up": "0 1 0", "FovY": "45", "NearDistance": "1",
                               "ImageResolution": "480 360", "ImageName": "demo.png"}},
        "Lights": {"AmbientLight": "20 20 20",
                   "PointLight": [{"_id": "1", "Position": "-2 4 3", "Intensity": "9000 9000 9000"},
                                  {"_id": "2", "Position": "3 3 -1", "Intensity": "4000 3600 3000"}]},
        "Materials": {"Material": [
            mat(1, AmbientReflectance="1 1 1", DiffuseReflectance="0.5 0.5 0.45", SpecularReflectance="0 0 0"),
            mat(2, _type="mirror", AmbientReflectance="0 0 0", DiffuseReflectance="0.05 0.05 0.05",
                SpecularReflectance="0.3 0.3 0.3", PhongExponent="200", MirrorReflectance="0.9 0.9 0.9"),
            mat(3, _type="conductor", AmbientReflectance="0 0 0", DiffuseReflectance="0 0 0",
                SpecularReflectance="0 0 0", MirrorReflectance="1 0.86 0.57",
                RefractionIndex="0.370", AbsorptionIndex="2.820"),
            mat(4, _type="dielectric", AmbientReflectance="0 0 0", DiffuseReflectance="0 0 0",
                SpecularReflectance="0 0 0", MirrorReflectance="1 1 1", RefractionIndex="1.5",
                AbsorptionCoefficient="0.3 0.1 0.02"),
            mat(5, AmbientReflectance="0.3 0.1 0.1", DiffuseReflectance="0.8 0.2 0.2",
                SpecularReflectance="1 1 1", PhongExponent="50"),
            mat(6, AmbientReflectance="0.1 0.2 0.3", DiffuseReflectance="0.2 0.4 0.8",
                SpecularReflectance="0.5 0.5 0.5", PhongExponent="20"),
        ]},
        "VertexData": {"_data": " ".join(nums(*v) for v in vertices), "_type": "xyz"},
        "Objects": {
            "Mesh": [{"_id": "1", "Material": "6", "Faces": {"_data": nums(*box), "_type": "triangle"}},
                     {"_id": "2", "Material": "5", "_shadingMode": "smooth",
                      "Faces": {"_plyFile": "torus.ply"}}],
            "Triangle": {"_id": "1", "Material": "6", "Indices": "5 6 7"},
            "Sphere": [{"_id": "1", "Material": "2", "Center": "2", "Radius": "0.6"},
                       {"_id": "2", "Material": "3", "Center": "3", "Radius": "0.6"},
                       {"_id": "3", "Material": "4", "Center": "4", "Radius": "0.7"}],
            "Plane": {"_id": "1", "Material": "1", "Point": "1", "Normal": "0 1 0"},
        }}}


if __name__ == "__main__":
    verts, quads = torus()
    # Lift the torus beside the box and tilt it towards the camera.
    t = math.radians(60)
    verts = [(x - 1.5, y * math.cos(t) - z * math.sin(t) - 0.45, y * math.sin(t) + z * math.cos(t) + 1.1)
             for x, y, z in verts]
    write_ply(HERE / "torus.ply", verts, quads)
    (HERE / "demo.json").write_text(json.dumps(scene(), indent=2) + "\n")
    # The same scene small, for tests that render it with every structure.
    small = scene()
    small["Scene"]["Cameras"]["Camera"].update(ImageResolution="96 72", ImageName="demo_small.png")
    (HERE / "demo_small.json").write_text(json.dumps(small, indent=2) + "\n")
