#!/usr/bin/env python3
"""Homework 6's path-traced scenes of our own, in the course's format: the
tests' closed-form and estimator cases and the contact sheet's scenes.

  furnace  a closed box that emits E everywhere and reflects albedo a
           (a normalised diffuse BRDF, kd / pi): the radiance inside is
           E / (1 - a) (the white furnace)
  lamps    a floor and a wall, a glossy and a diffuse sphere, lit by a
           small LightSphere and a large LightMesh panel: where bounce
           rays, light samples and MIS must agree
  cornell  a Cornell box with a LightMesh ceiling light, a mirror sphere
           and a glass sphere (the scene the Cycles comparison converts)

Every scene uses the path tracer (Renderer PathTracing) with normalised
BRDFs, so that its light is physical (a BRDF of albedo kd, not pi kd).

  /usr/bin/python3 experiments/pathtraced.py [-o experiments/scenes/pathtraced]
"""
import argparse
import json
from pathlib import Path

PARAMS = "ImportanceSampling NextEventEstimation MIS_BALANCE RussianRoulette"


def write_scene(path, scene):
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text(json.dumps(scene, indent=1))
    return Path(path)


def camera(position, gaze_point, fovy, res, spp, name, params=PARAMS, min_depth=2, **extra):
    cam = {"_id": "1", "_type": "lookAt", "Position": position, "GazePoint": gaze_point, "Up": "0 1 0",
           "FovY": str(fovy), "NearDistance": "1", "ImageResolution": f"{res[0]} {res[1]}", "ImageName": name,
           "NumSamples": str(spp), "Renderer": "PathTracing", "RendererParams": params,
           "MinRecursionDepth": str(min_depth)}
    cam.update(extra)
    return cam


def diffuse(mid, kd, brdf="1"):
    return {"_id": mid, "_BRDF": brdf, "AmbientReflectance": "0 0 0", "DiffuseReflectance": kd,
            "SpecularReflectance": "0 0 0"}


# The normalised diffuse BRDF: kd / pi (ModifiedBlinnPhong with ks 0), and
# a glossy one of exponent 40.
BRDFS = {"ModifiedBlinnPhong": [{"_id": "1", "Exponent": "1", "_normalized": "true"},
                                {"_id": "2", "Exponent": "40", "_normalized": "true"}]}


def box_faces(first, inward=True):
    """The 12 triangles of the cube whose corners are vertices first ..
    first + 7 (x, y, z each -1 or 1, x fastest), wound so that their
    normals point in (or out)."""
    def v(x, y, z):
        return first + (x > 0) + 2 * (y > 0) + 4 * (z > 0)
    quads = []
    for axis in range(3):
        for side in (-1, 1):
            corners = []
            for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                p = [0, 0, 0]
                p[axis], p[(axis + 1) % 3], p[(axis + 2) % 3] = side, a, b
                corners.append(p)
            # (axis+1, axis+2) counter-clockwise faces +axis; inward on the + side is -axis.
            if (side > 0) == inward:
                corners.reverse()
            quads.append([v(*c) for c in corners])
    return " ".join(f"{q[0]} {q[1]} {q[2]} {q[0]} {q[2]} {q[3]}" for q in quads)


def facing(verts, faces, point):
    """faces ("a b c a b c ...", 1-based into verts, 3 numbers a vertex),
    each triangle wound so that its normal points towards `point`."""
    idx = [int(i) for i in faces.split()]
    out = []
    for t in range(0, len(idx), 3):
        a, b, c = idx[t:t + 3]
        pa, pb, pc = (verts[3 * (i - 1):3 * i] for i in (a, b, c))
        e1 = [pb[k] - pa[k] for k in range(3)]
        e2 = [pc[k] - pa[k] for k in range(3)]
        n = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]]
        if sum(n[k] * (point[k] - pa[k]) for k in range(3)) < 0:
            b, c = c, b
        out += [a, b, c]
    return " ".join(map(str, out))


def cube_vertices(half, centre=(0, 0, 0)):
    out = []
    for i in range(8):
        out += [centre[0] + (half if i & 1 else -half), centre[1] + (half if i & 2 else -half),
                centre[2] + (half if i & 4 else -half)]
    return out


def furnace(emission=100, albedo=0.5, res=(16, 16), spp=16, depth=60, params=PARAMS, min_depth=2, shape="sphere"):
    """A closed LightSphere of radius 1 (or a LightMesh cube of edge 2,
    wound inward) that emits `emission` and reflects `albedo`, seen from
    inside. Inside a sphere, light samples by area give every point the
    same cos cos / d^2 (the classic furnace: no estimator has a heavy
    tail); the cube's edges give light samples near them an unbounded
    1 / d^2, which only MIS tames."""
    verts = cube_vertices(1)
    if shape == "sphere":
        objects = {"LightSphere": {"_id": "1", "Material": "1", "Radiance": f"{emission} {emission} {emission}",
                                   "Center": "1", "Radius": "1"}}
        verts = [0, 0, 0]
    else:
        objects = {"LightMesh": {"_id": "1", "Material": "1", "Radiance": f"{emission} {emission} {emission}",
                                 "Faces": {"_data": box_faces(1)}}}
    return {"Scene": {
        "MaxRecursionDepth": str(depth), "BackgroundColor": "0 0 0", "ShadowRayEpsilon": "1e-4",
        "Cameras": {"Camera": camera("0 0.3 0.2", "0 0 -1", 90, res, spp, "furnace.exr", params, min_depth)},
        "Lights": {"AmbientLight": "0 0 0"}, "BRDFs": BRDFS,
        "Materials": {"Material": diffuse("1", f"{albedo} {albedo} {albedo}")},
        "VertexData": {"_data": " ".join(f"{x:g}" for x in verts), "_type": "xyz"},
        "Objects": objects}}


def lamps(res=(48, 32), spp=64, depth=3, params=PARAMS, min_depth=2):
    """A floor and a back wall, a glossy and a diffuse sphere, a small
    LightSphere and a large LightMesh panel."""
    verts = [-4, 0, 3, 4, 0, 3, 4, 0, -3, -4, 0, -3,   # floor 1-4
             -4, 4, -3, 4, 4, -3,                        # wall top 5-6
             -3.5, 3, -1, -1.5, 3, -1, -1.5, 3, 1, -3.5, 3, 1]  # panel 7-10, facing down
    materials = [diffuse("1", "0.6 0.6 0.6"), diffuse("2", "0.7 0.3 0.2"),
                 dict(diffuse("3", "0.1 0.2 0.4", brdf="2"), SpecularReflectance="0.6 0.6 0.6", PhongExponent="40")]
    return {"Scene": {
        "MaxRecursionDepth": str(depth), "BackgroundColor": "0 0 0", "ShadowRayEpsilon": "1e-4",
        "Cameras": {"Camera": camera("0 2 8", "0 1 0", 40, res, spp, "lamps.exr", params, min_depth)},
        "Lights": {"AmbientLight": "0 0 0"}, "BRDFs": BRDFS, "Materials": {"Material": materials},
        "VertexData": {"_data": " ".join(f"{x:g}" for x in verts) + " 1 0.8 0 -1 0.8 0 2.2 1.2 0.5",
                       "_type": "xyz"},
        "Objects": {
            "Mesh": [{"_id": "1", "Material": "1", "Faces": {"_data": facing(verts, "1 2 3 1 3 4 4 3 6 4 6 5",
                                                                                (0, 1, 0))}}],
            "Sphere": [{"_id": "2", "Material": "3", "Center": "11", "Radius": "0.8"},
                       {"_id": "3", "Material": "2", "Center": "12", "Radius": "0.8"}],
            "LightMesh": {"_id": "4", "Radiance": "600 600 550", "Faces": {"_data": facing(verts, "7 10 9 7 9 8",
                                                                                          (-2.5, 0, 0))}},
            "LightSphere": {"_id": "5", "Radiance": "40000 36000 30000", "Center": "13", "Radius": "0.12"}}}}


def cornell(res=(64, 64), spp=64, depth=8, params=PARAMS, min_depth=3):
    """A Cornell box (edge 2, open at the front): white, red and green
    walls, a LightMesh ceiling light, a mirror sphere and a glass one."""
    verts = cube_vertices(1, (0, 1, 0)) + [-0.3, 1.99, -0.3, 0.3, 1.99, -0.3, 0.3, 1.99, 0.3, -0.3, 1.99, 0.3,
                                           -0.45, 0.4, -0.3, 0.45, 0.4, 0.25]
    # Corners: 1 (-1,0,-1) 2 (1,0,-1) 3 (-1,2,-1) 4 (1,2,-1) 5 (-1,0,1) 6 (1,0,1) 7 (-1,2,1) 8 (1,2,1).
    inside = (0, 1, 0)
    white = facing(verts, "1 2 6 1 6 5  3 7 8 3 8 4  1 3 4 1 4 2", inside)  # floor, ceiling, back
    red, green = facing(verts, "1 5 7 1 7 3", inside), facing(verts, "2 4 8 2 8 6", inside)
    materials = [diffuse("1", "0.73 0.73 0.73"), diffuse("2", "0.65 0.05 0.05"), diffuse("3", "0.12 0.45 0.15"),
                 {"_id": "4", "_type": "mirror", "AmbientReflectance": "0 0 0", "DiffuseReflectance": "0 0 0",
                  "SpecularReflectance": "0 0 0", "MirrorReflectance": "0.9 0.9 0.9"},
                 {"_id": "5", "_type": "dielectric", "AmbientReflectance": "0 0 0", "DiffuseReflectance": "0 0 0",
                  "SpecularReflectance": "0 0 0", "AbsorptionCoefficient": "0 0 0", "RefractionIndex": "1.5"}]
    return {"Scene": {
        "MaxRecursionDepth": str(depth), "BackgroundColor": "0 0 0", "ShadowRayEpsilon": "1e-4",
        "Cameras": {"Camera": camera("0 1 3.9", "0 1 0", 38, res, spp, "cornell.exr", params, min_depth)},
        "Lights": {"AmbientLight": "0 0 0"}, "BRDFs": BRDFS, "Materials": {"Material": materials},
        "VertexData": {"_data": " ".join(f"{x:g}" for x in verts), "_type": "xyz"},
        "Objects": {
            "Mesh": [{"_id": "1", "Material": "1", "Faces": {"_data": white}},
                     {"_id": "2", "Material": "2", "Faces": {"_data": red}},
                     {"_id": "3", "Material": "3", "Faces": {"_data": green}}],
            "Sphere": [{"_id": "4", "Material": "4", "Center": "13", "Radius": "0.4"},
                       {"_id": "5", "Material": "5", "Center": "14", "Radius": "0.4"}],
            "LightMesh": {"_id": "6", "Radiance": "3000 3000 3000",
                          "Faces": {"_data": facing(verts, "9 10 11 9 11 12", inside)}}}}}


SCENES = {"furnace": furnace, "lamps": lamps, "cornell": cornell}
FULL = {"furnace": {}, "lamps": {"res": (240, 160), "spp": 64}, "cornell": {"res": (200, 200), "spp": 64}}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-o", "--out", default=str(Path(__file__).parent / "scenes" / "pathtraced"))
    args = ap.parse_args()
    for name, make in SCENES.items():
        print(write_scene(Path(args.out) / f"{name}.json", make(**FULL[name])))


if __name__ == "__main__":
    main()
