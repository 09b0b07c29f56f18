#!/usr/bin/env python3
"""Writes the adversarial scenes of the stability study (docs/stability.md)
into a folder, with manifest.json saying what each one measures:

    /usr/bin/python3 experiments/stability/generate.py -o build/stability/scenes

Each scene aims at one known failure of ray tracers:

  closed-grid       a closed box whose front is a fine, tilted grid; every
                    camera ray passes through a grid vertex, an edge or a
                    diagonal to within rounding (cracks)
  closed-sphere     a closed UV sphere, pole towards the camera, where 128
                    triangles meet under the centre pixel (cracks)
  axis-boxes        four boxes meeting on the camera's axis, seen face on:
                    zero direction components, rays lying in box faces,
                    shared edges between meshes (cracks)
  degenerate        the closed grid with zero-area, collinear and sliver
                    triangles added, smooth shaded (cracks, NaN)
  *-eps             the four above again with the course's
                    IntersectionTestEpsilon of 1e-6 (they have 0)
  grazing           a camera a hair above a floor plane and mesh, spheres
                    lit from low down (acne, NaN)
  coplanar          two meshes overlapping in the plane z = 0 (flicker)
  scale-1e-4,
  scale-1e5         one lit room at two extreme scales with the course's
                    fixed epsilons; judged against the room at scale 1
                    (acne, light leaks)
  translated-1e5    the room at scale 1, a second box drawn as a
                    MeshInstance, everything (camera and light too) moved
                    1e5 away by Transformations (acne, leaks)
  stretched-1000    the same room with its meshes written 1000 times
                    narrower in x and stretched back by a Scaling 1000 1 1:
                    a condition number of 1000 (acne, leaks); both judged
                    against the untransformed room, transformed-ref
  ellipsoid-1000    a sphere scaled 1000:1:1 into a long thin ellipsoid on
                    a floor, lit from low down (NaN, agreement)
  inside-glass      the camera inside a dielectric sphere (NaN, agreement)
  total-internal    a glass block seen at grazing angles: total internal
                    reflection chains (NaN, agreement)
  mixed-magnitudes  a floor 2e6 wide, a sphere 1e-3 across, a tower 1e5 away
                    (acne, leaks, against the floor as a Plane)

and three that aim at the acceleration structures (agreement, and the
time each structure takes):

  teapot-stadium    a dense mesh in a room 1000 times its size (the
                    uniform grid's failure)
  flat-axis         axis-aligned flat geometry with rays travelling inside
                    its planes (the kd-tree's split planes and the grid's
                    cell walls)
  thin-diagonal     2,304 long thin triangles side by side along a box's
                    diagonal (what spatial splits fix)

The crack scenes colour the closed surface's visible part green and its
hidden part red, and record the pixels whose rays must hit the green part
(computed here in double precision, with a margin) as a PGM mask: a crack
is a masked pixel that is not green. Standard library only.
"""
import argparse
import json
import math
import struct
import sys
from pathlib import Path

GREEN = {"AmbientReflectance": "0 1 0", "DiffuseReflectance": "0 0 0", "SpecularReflectance": "0 0 0"}
RED = {"AmbientReflectance": "1 0 0", "DiffuseReflectance": "0 0 0", "SpecularReflectance": "0 0 0"}


def f32(x):
    """x rounded to float, as the renderer holds it."""
    return struct.unpack("f", struct.pack("f", x))[0]


def num(x):
    # Enough digits that strtof reads back exactly the float meant.
    return repr(f32(x)) if x == x else "nan"


def vec(*xs):
    return " ".join(num(x) for x in xs)


class Scene:
    """A scene under construction: vertices, materials and objects."""

    def __init__(self, name, shadow_eps="1e-3", isect_eps="1e-6", max_depth=6):
        self.name = name
        self.params = {"MaxRecursionDepth": str(max_depth), "BackgroundColor": "0 0 255",
                       "ShadowRayEpsilon": shadow_eps, "IntersectionTestEpsilon": isect_eps}
        self.vertices, self.materials, self.cameras = [], [], []
        self.meshes, self.spheres, self.planes = [], [], []
        self.ambient, self.lights = "0 0 0", []

    def vertex(self, p):
        self.vertices.append(p)
        return len(self.vertices)  # 1-based, as the format counts

    def material(self, **keys):
        self.materials.append(dict(keys))
        return str(len(self.materials))

    def mesh(self, material, faces, smooth=False):
        self.meshes.append((material, faces, smooth))

    def camera(self, position, gaze, up, near_plane, width, height, near=1.0):
        self.cameras.append({"_id": str(len(self.cameras) + 1), "Position": vec(*position), "Gaze": vec(*gaze),
                             "Up": vec(*up), "NearPlane": vec(*near_plane), "NearDistance": num(near),
                             "ImageResolution": f"{width} {height}", "ImageName": f"{self.name}.exr"})

    def json(self):
        objects = {}
        if self.meshes:
            objects["Mesh"] = [{"_id": str(i + 1), "Material": m, "_shadingMode": "smooth" if smooth else "flat",
                                "Faces": {"_data": " ".join(str(i) for f in faces for i in f)}}
                               for i, (m, faces, smooth) in enumerate(self.meshes)]
        if self.spheres:
            objects["Sphere"] = [{"_id": str(i + 1), "Material": m, "Center": str(c), "Radius": num(r)}
                                 for i, (m, c, r) in enumerate(self.spheres)]
        if self.planes:
            objects["Plane"] = [{"_id": str(i + 1), "Material": m, "Point": str(p), "Normal": vec(*n)}
                                for i, (m, p, n) in enumerate(self.planes)]
        lights = {"AmbientLight": self.ambient}
        if self.lights:
            lights["PointLight"] = [{"_id": str(i + 1), "Position": vec(*p), "Intensity": vec(*e)}
                                    for i, (p, e) in enumerate(self.lights)]
        materials = [dict({"_id": str(i + 1)}, **m) for i, m in enumerate(self.materials)]
        return {"Scene": dict(self.params, Cameras={"Camera": self.cameras}, Lights=lights,
                              Materials={"Material": materials},
                              VertexData={"_data": " ".join(vec(*v) for v in self.vertices)},
                              Objects=objects)}


def pixel_dir(i, j, width, height, half_w, half_h, dist=1.0):
    """The direction of pixel (i, j)'s ray of a camera looking down -z,
    computed in float as rtl_camera_ray does (i, j may lie off the image)."""
    l, r, b, t = f32(-half_w), f32(half_w), f32(-half_h), f32(half_h)
    sv = f32(t - f32(f32(f32(t - b) * f32(j + 0.5)) / height))
    su = f32(l + f32(f32(f32(r - l) * f32(i + 0.5)) / width))
    return su, sv, -dist


def pixel_rays(width, height, half_w, half_h, dist=1.0):
    """(i, j, direction) of every pixel-centre ray."""
    for j in range(height):
        for i in range(width):
            yield i, j, pixel_dir(i, j, width, height, half_w, half_h, dist)


def write_mask(path, width, height, inside):
    """A binary PGM: 255 where inside(i, j)."""
    data = bytes(255 if inside(i, j) else 0 for j in range(height) for i in range(width))
    path.write_bytes(f"P5\n{width} {height}\n255\n".encode() + data)


# ---- crack scenes ------------------------------------------------------------

def closed_box(sc, front, back_mat, grid_pts, z_back):
    """Closes a front grid (rows of vertex ids, top row first, in a plane
    facing +z) into a prism reaching z_back behind it: the sides are fans from
    the back corners onto every boundary vertex, so no edge is a T-junction."""
    rows, cols = len(grid_pts), len(grid_pts[0])
    corners = {}
    for key, (rr, cc) in {"tl": (0, 0), "tr": (0, cols - 1), "bl": (rows - 1, 0), "br": (rows - 1, cols - 1)}.items():
        x, y, z = sc.vertices[grid_pts[rr][cc] - 1]
        corners[key] = sc.vertex((x, y, z + z_back))
    top = [grid_pts[0][c] for c in range(cols)]
    bottom = [grid_pts[rows - 1][c] for c in range(cols)]
    left = [grid_pts[r][0] for r in range(rows)]
    right = [grid_pts[r][cols - 1] for r in range(rows)]
    faces = []
    for edge, a, b in ((top, "tl", "tr"), (bottom, "bl", "br"), (left, "tl", "bl"), (right, "tr", "br")):
        faces += [(edge[k], corners[b], edge[k + 1]) for k in range(len(edge) - 1)]
        faces.append((edge[0], corners[a], corners[b]))
    faces += [(corners["tl"], corners["br"], corners["bl"]), (corners["tl"], corners["tr"], corners["br"])]
    # The box is convex: turn every face to point away from its centre.
    pts = [sc.vertices[i - 1] for row in (grid_pts[0], grid_pts[-1]) for i in (row[0], row[-1])]
    centre = [sum(p[k] for p in pts) / 4 for k in range(2)] + [z_back / 2]
    faces = [f if outward(sc, f, centre) else f[::-1] for f in faces]
    sc.mesh(back_mat, faces)
    sc.mesh(front, grid_faces(grid_pts))


def outward(sc, face, centre):
    a, b, c = (sc.vertices[i - 1] for i in face)
    e1, e2 = [b[k] - a[k] for k in range(3)], [c[k] - a[k] for k in range(3)]
    n = (e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0])
    return sum(n[k] * (a[k] - centre[k]) for k in range(3)) >= 0


def grid_faces(pts):
    """Two triangles per cell, counter-clockwise seen from the camera (rows
    run down the image, so the top-left vertex is pts[r][c])."""
    faces = []
    for r in range(len(pts) - 1):
        for c in range(len(pts[0]) - 1):
            a, b, cc, d = pts[r + 1][c], pts[r + 1][c + 1], pts[r][c + 1], pts[r][c]
            faces += [(a, b, cc), (a, cc, d)]
    return faces


def crack_scene(name, eps):
    """Crack scenes test the triangle test itself, so by default without
    the course's widening of edges (IntersectionTestEpsilon 0); the -eps
    copies keep the course's 1e-6."""
    return Scene(name + ("-eps" if eps != "0" else ""), isect_eps=eps)


def closed_grid(out, size=128, degenerate=False, eps="0"):
    """The front grid's vertices sit where every second pixel ray meets z = 0,
    so the rays of the pixels between pass through edge and diagonal midpoints."""
    sc = crack_scene("degenerate" if degenerate else "closed-grid", eps)
    name = sc.name
    # The grid lies in a tilted plane; vertex (i, j) is where the ray of
    # pixel (2i, 2j) meets it, in double, rounded to float: the rays pass
    # through the vertices, and between them through edge and diagonal
    # midpoints, to within rounding, the worst case for a triangle test.
    eye = (0.37, -0.21, 4.3)
    sc.camera(eye, (0, 0, -1), (0, 1, 0), (-1, 1, -1, 1), size, size)
    normal, anchor = (0.3, 0.2, 1.0), (0.0, 0.0, 0.0)
    eye32 = tuple(f32(x) for x in eye)

    def on_plane(i, j):
        d = pixel_dir(i, j, size, size, 1.0, 1.0)
        t = sum(n * (a - e) for n, a, e in zip(normal, anchor, eye32)) / sum(n * x for n, x in zip(normal, d))
        return tuple(e + t * x for e, x in zip(eye32, d))

    # One grid line per 2 pixels, and lines beyond each border so that the
    # grid fills the picture.
    pts = [[sc.vertex(on_plane(i, j)) for i in range(-2, size + 3, 2)] for j in range(-2, size + 3, 2)]
    sc.ambient = "255 255 255"
    if degenerate:
        # Lit as well, so that shading meets the degenerate normals; the
        # ambient term keeps each side's colour dominant where acne darkens it.
        green = sc.material(AmbientReflectance="0 0.2 0", DiffuseReflectance="0 1 0", SpecularReflectance="0 0 0")
        red = sc.material(AmbientReflectance="0.2 0 0", DiffuseReflectance="1 0 0", SpecularReflectance="0 0 0")
        sc.lights.append(((0.3, 0.2, 3.0), (4000, 4000, 4000)))
    else:
        green, red = sc.material(**GREEN), sc.material(**RED)
    closed_box(sc, green, red, pts, -1.0)
    if degenerate:
        front = sc.meshes.pop()
        faces = list(front[1])
        for r in range(0, len(pts) - 1, 3):
            for c in range(0, len(pts[0]) - 1, 3):
                a, cc = pts[r + 1][c], pts[r][c + 1]
                pa, pc = sc.vertices[a - 1], sc.vertices[cc - 1]
                mid = tuple((u + v) / 2 for u, v in zip(pa, pc))
                sliver = sc.vertex((mid[0] + 1e-6, mid[1] + 1e-6, 0.0))
                faces += [(a, cc, a), (a, sc.vertex(mid), cc), (a, sliver, cc)]
        sc.mesh(green, faces, smooth=True)
    write_scene(out, sc)
    write_mask(out / f"{name}.mask.pgm", size, size, lambda i, j: True)
    return entry(sc, "cracks", mask=f"{name}.mask.pgm")


def closed_sphere(out, size=129, nu=128, nv=64, eps="0"):
    sc = crack_scene("closed-sphere", eps)
    sc.ambient = "255 255 255"
    green, red = sc.material(**GREEN), sc.material(**RED)
    dist, radius = 3.0, 1.0
    half = 0.4
    sc.camera((0, 0, dist), (0, 0, -1), (0, 1, 0), (-half, half, -half, half), size, size)
    # Pole on +z (towards the camera); ring j at polar angle pi j / nv.
    ids = {}
    for j in range(nv + 1):
        th = math.pi * j / nv
        for i in range(1 if j in (0, nv) else nu):
            ph = 2 * math.pi * i / nu
            ids[(j, i)] = sc.vertex((radius * math.sin(th) * math.cos(ph), radius * math.sin(th) * math.sin(ph),
                                     radius * math.cos(th)))

    def v(j, i):
        return ids[(j, 0)] if j in (0, nv) else ids[(j, i % nu)]

    front, back = [], []
    for j in range(nv):
        for i in range(nu):
            a, b, c, d = v(j, i), v(j, i + 1), v(j + 1, i + 1), v(j + 1, i)
            faces = front if j < nv // 2 else back
            if j > 0:
                faces.append((a, d, b))
            if j < nv - 1:
                faces.append((b, d, c))
    sc.mesh(green, front)
    sc.mesh(red, back)
    write_scene(out, sc)
    # Must hit: rays meeting the inscribed sphere, with a pixel's margin.
    r_in = radius * math.cos(math.pi / nv) * math.cos(math.pi / nu) - 2 * (2 * half / size) * dist
    dirs = {(i, j): d for i, j, d in pixel_rays(size, size, half, half)}

    def inside(i, j):
        # The squared distance from the centre to the ray: |c - o|^2 less
        # the square of its projection on the unit direction.
        dx, dy, dz = dirs[(i, j)]
        along = -dist * dz / math.sqrt(dx * dx + dy * dy + dz * dz)
        return dist * dist - along * along < r_in * r_in

    write_mask(out / f"{sc.name}.mask.pgm", size, size, inside)
    return entry(sc, "cracks", mask=f"{sc.name}.mask.pgm")


def axis_boxes(out, size=129, eps="0"):
    """Four unit boxes around the z axis, camera on the axis: the centre
    column and row have exactly zero x or y direction, lie in the planes
    where the boxes touch, and meet the front on edges two meshes share."""
    sc = crack_scene("axis-boxes", eps)
    sc.ambient = "255 255 255"
    green, red = sc.material(**GREEN), sc.material(**RED)
    half = 0.3
    sc.camera((0, 0, 5), (0, 0, -1), (0, 1, 0), (-half, half, -half, half), size, size)
    for x0 in (-1.0, 0.0):
        for y0 in (-1.0, 0.0):
            c = {}
            for dx in (0, 1):
                for dy in (0, 1):
                    for dz in (0, 1):
                        c[(dx, dy, dz)] = sc.vertex((x0 + dx, y0 + dy, -dz))
            # front (z = 0, facing +z) apart, in green
            sc.mesh(green, [(c[(0, 0, 0)], c[(1, 0, 0)], c[(1, 1, 0)]), (c[(0, 0, 0)], c[(1, 1, 0)], c[(0, 1, 0)])])
            rest = [(c[(0, 0, 1)], c[(1, 1, 1)], c[(1, 0, 1)]), (c[(0, 0, 1)], c[(0, 1, 1)], c[(1, 1, 1)]),
                    (c[(0, 0, 0)], c[(0, 1, 1)], c[(0, 0, 1)]), (c[(0, 0, 0)], c[(0, 1, 0)], c[(0, 1, 1)]),
                    (c[(1, 0, 0)], c[(1, 0, 1)], c[(1, 1, 1)]), (c[(1, 0, 0)], c[(1, 1, 1)], c[(1, 1, 0)]),
                    (c[(0, 0, 0)], c[(0, 0, 1)], c[(1, 0, 1)]), (c[(0, 0, 0)], c[(1, 0, 1)], c[(1, 0, 0)]),
                    (c[(0, 1, 0)], c[(1, 1, 1)], c[(0, 1, 1)]), (c[(0, 1, 0)], c[(1, 1, 0)], c[(1, 1, 1)])]
            sc.mesh(red, rest)
    write_scene(out, sc)
    dirs = {(i, j): d for i, j, d in pixel_rays(size, size, half, half)}
    margin = 2 * (2 * half / size) * 5

    def inside(i, j):
        dx, dy, dz = dirs[(i, j)]
        x, y = 5 * dx / -dz, 5 * dy / -dz
        return abs(x) < 1 - margin and abs(y) < 1 - margin

    write_mask(out / f"{sc.name}.mask.pgm", size, size, inside)
    return entry(sc, "cracks", mask=f"{sc.name}.mask.pgm")


# ---- lighting scenes -----------------------------------------------------------

def lit(sc, r, g, b):
    return sc.material(AmbientReflectance="0 0 0", DiffuseReflectance=f"{r} {g} {b}", SpecularReflectance="0 0 0")


def room(sc, s):
    """A floor, a sphere, a box and a thin slab at scale s, lit by one light
    whose intensity grows with s^2 so that the picture does not change."""
    floor, sph, box = lit(sc, 0.8, 0.8, 0.8), lit(sc, 0.9, 0.3, 0.2), lit(sc, 0.2, 0.5, 0.9)
    f = [sc.vertex((x * s, 0.0, z * s)) for x, z in ((-4, 4), (4, 4), (4, -4), (-4, -4))]
    sc.mesh(floor, [(f[0], f[1], f[2]), (f[0], f[2], f[3])])
    sc.spheres.append((sph, sc.vertex((-0.8 * s, 0.6 * s, 0.0)), 0.6 * s))
    c = {(dx, dy, dz): sc.vertex(((0.4 + 0.9 * dx) * s, 0.9 * dy * s, (-0.3 + 0.9 * dz) * s))
         for dx in (0, 1) for dy in (0, 1) for dz in (0, 1)}
    sc.mesh(box, box_faces(c))
    # A slab 0.002 thick standing on the floor: thinner than the fixed
    # ShadowRayEpsilon at scale 1e-4 makes it.
    t = {(dx, dy, dz): sc.vertex(((-0.2 + 0.8 * dx) * s, (0.0 + 0.5 * dy) * s, (1.0 + 0.002 * dz) * s))
         for dx in (0, 1) for dy in (0, 1) for dz in (0, 1)}
    sc.mesh(box, box_faces(t))
    sc.lights.append(((1.5 * s, 3.0 * s, 2.5 * s), (6000 * s * s,) * 3))
    sc.camera((0.0, 1.6 * s, 4.5 * s), (0, -0.3, -1), (0, 1, 0), (-0.5, 0.5, -0.375, 0.375), 160, 120)


def box_faces(c):
    """The 12 outward triangles of a box with corners c[(dx, dy, dz)]."""
    q = [((0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)), ((1, 0, 0), (0, 0, 0), (0, 1, 0), (1, 1, 0)),
         ((0, 0, 0), (0, 0, 1), (0, 1, 1), (0, 1, 0)), ((1, 0, 1), (1, 0, 0), (1, 1, 0), (1, 1, 1)),
         ((0, 1, 1), (1, 1, 1), (1, 1, 0), (0, 1, 0)), ((0, 0, 0), (1, 0, 0), (1, 0, 1), (0, 0, 1))]
    faces = []
    for a, b, cc, d in q:
        faces += [(c[a], c[b], c[cc]), (c[a], c[cc], c[d])]
    return faces


def scaled_rooms(out):
    entries = []
    for label, s in (("scale-1", 1.0), ("scale-1e-4", 1e-4), ("scale-1e5", 1e5)):
        sc = Scene(label)
        room(sc, s)
        write_scene(out, sc)
        if label != "scale-1":
            entries.append(entry(sc, "lighting", reference="scale-1"))
    return entries


def room_with_instance(tweak):
    """The room at scale 1, its box (mesh 2) drawn again by a MeshInstance
    1.6 units to the left; tweak(sc, js) transforms the scene's JSON."""
    sc = Scene("room")
    room(sc, 1.0)
    js = sc.json()
    js["Scene"]["Transformations"] = {"Translation": [{"_id": "2", "_data": "-1.6 0 -0.8"}]}
    js["Scene"]["Objects"]["MeshInstance"] = {"_id": "9", "_baseMeshId": "2", "Transformations": "t2"}
    tweak(sc, js)
    return js


def transformed_rooms(out):
    def far(sc, js):
        scene = js["Scene"]
        scene["Transformations"]["Translation"].append({"_id": "1", "_data": "1e5 1e5 1e5"})
        for kind in ("Mesh", "Sphere"):
            for o in scene["Objects"][kind]:
                o["Transformations"] = "t1"
        for c in scene["Cameras"]["Camera"]:
            c["Transformations"] = "t1"
        for light in scene["Lights"]["PointLight"]:
            light["Transformations"] = "t1"

    def stretched(sc, js):
        scene = js["Scene"]
        scene["Transformations"]["Scaling"] = {"_id": "1", "_data": "1000 1 1"}
        used = {int(i) for m in scene["Objects"]["Mesh"] for i in m["Faces"]["_data"].split()}
        xyz = [float(v) for v in scene["VertexData"]["_data"].split()]
        for i in used:
            xyz[3 * (i - 1)] /= 1000.0
        scene["VertexData"]["_data"] = " ".join(num(v) for v in xyz)
        for m in scene["Objects"]["Mesh"]:
            m["Transformations"] = "s1"

    entries = []
    for name, tweak in (("transformed-ref", lambda sc, js: None), ("translated-1e5", far), ("stretched-1000", stretched)):
        js = room_with_instance(tweak)
        for c in js["Scene"]["Cameras"]["Camera"]:
            c["ImageName"] = f"{name}.exr"
        (out / f"{name}.json").write_text(json.dumps(js, indent=1) + "\n")
        if name != "transformed-ref":
            entries.append({"scene": f"{name}.json", "image": f"{name}.exr", "kind": "lighting", "triangles": 36,
                            "reference": "transformed-ref.json"})
    return entries


def ellipsoid_1000(out):
    sc = Scene("ellipsoid-1000")
    floor, sph = lit(sc, 0.8, 0.8, 0.8), lit(sc, 0.9, 0.5, 0.2)
    sc.planes.append((floor, sc.vertex((0, 0, 0)), (0, 1, 0)))
    sc.spheres.append((sph, sc.vertex((0, 0.0012, 0)), 0.001))
    sc.lights.append(((-0.5, 0.25, 1.0), (300, 300, 300)))
    sc.camera((0.0, 0.4, 2.0), (0, -0.2, -1), (0, 1, 0), (-0.5, 0.5, -0.375, 0.375), 160, 120)
    js = sc.json()
    js["Scene"]["Transformations"] = {"Scaling": {"_id": "1", "_data": "1000 1 1"}}
    js["Scene"]["Objects"]["Sphere"][0]["Transformations"] = "s1"
    (out / f"{sc.name}.json").write_text(json.dumps(js, indent=1) + "\n")
    return entry(sc, "agreement")


def grazing(out):
    sc = Scene("grazing")
    floor, sph = lit(sc, 0.8, 0.8, 0.8), lit(sc, 0.9, 0.9, 0.3)
    sc.planes.append((floor, sc.vertex((0, 0, 0)), (0, 1, 0)))
    m = [sc.vertex((x, 0.001, z)) for x, z in ((2, 2), (6, 2), (6, -40), (2, -40))]
    sc.mesh(floor, [(m[0], m[1], m[2]), (m[0], m[2], m[3])])
    for k in range(5):
        sc.spheres.append((sph, sc.vertex((-1.5 + 0.8 * k, 0.3, -3.0 - 4.0 * k)), 0.3))
    sc.lights.append(((-3, 0.35, 2), (3000, 3000, 3000)))
    sc.camera((0, 0.01, 4), (0, -0.002, -1), (0, 1, 0), (-0.6, 0.6, -0.2, 0.2), 240, 80)
    write_scene(out, sc)
    return entry(sc, "lighting")


def coplanar(out):
    sc = Scene("coplanar")
    sc.ambient = "255 255 255"
    a, b = sc.material(**GREEN), sc.material(**RED)
    p = [sc.vertex((x, y, 0)) for x, y in ((-1, -1), (0.5, -1), (0.5, 0.5), (-1, 0.5))]
    q = [sc.vertex((x, y, 0)) for x, y in ((-0.5, -0.5), (1, -0.5), (1, 1), (-0.5, 1))]
    sc.mesh(a, [(p[0], p[1], p[2]), (p[0], p[2], p[3])])
    sc.mesh(b, [(q[0], q[2], q[3]), (q[0], q[1], q[2])])
    eye, gaze, size = (0.13, -0.07, 3.0), (0.02, 0.01, -1.0), 128
    sc.camera(eye, gaze, (0, 1, 0), (-0.5, 0.5, -0.5, 0.5), size, size)
    write_scene(out, sc)
    # The overlap, less a margin: there exactly one of the two colours
    # should show, whichever a renderer's tie rule picks.
    w = normalize(tuple(-g for g in gaze))
    u = normalize(cross((0, 1, 0), w))
    v = cross(w, u)
    dirs = {(i, j): d for i, j, d in pixel_rays(size, size, 0.5, 0.5)}

    def inside(i, j):
        su, sv, _ = dirs[(i, j)]
        d = [-w[k] + u[k] * su + v[k] * sv for k in range(3)]
        t = -eye[2] / d[2]
        x, y = eye[0] + t * d[0], eye[1] + t * d[1]
        return abs(x) < 0.48 and abs(y) < 0.48

    write_mask(out / "coplanar.mask.pgm", size, size, inside)
    return entry(sc, "coplanar", mask="coplanar.mask.pgm")


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def normalize(a):
    n = math.sqrt(sum(x * x for x in a))
    return tuple(x / n for x in a)


def inside_glass(out):
    sc = Scene("inside-glass")
    glass = sc.material(_type="dielectric", AmbientReflectance="0 0 0", DiffuseReflectance="0 0 0",
                        SpecularReflectance="0 0 0", MirrorReflectance="1 1 1", RefractionIndex="1.5",
                        AbsorptionCoefficient="0.05 0.02 0.01")
    floor, ball = lit(sc, 0.8, 0.8, 0.8), lit(sc, 0.2, 0.8, 0.3)
    sc.ambient = "20 20 20"
    sc.spheres.append((glass, sc.vertex((0, 1, 0)), 2.0))
    sc.planes.append((floor, sc.vertex((0, -1.5, 0)), (0, 1, 0)))
    sc.spheres.append((ball, sc.vertex((1.5, 0, -5)), 1.0))
    sc.lights.append(((3, 6, 4), (40000, 40000, 40000)))
    sc.camera((0.0, 1.0, 0.0), (0.1, -0.2, -1), (0, 1, 0), (-0.6, 0.6, -0.45, 0.45), 160, 120)
    write_scene(out, sc)
    return entry(sc, "agreement")


def total_internal(out):
    sc = Scene("total-internal", max_depth=10)
    glass = sc.material(_type="dielectric", AmbientReflectance="0 0 0", DiffuseReflectance="0 0 0",
                        SpecularReflectance="0 0 0", MirrorReflectance="1 1 1", RefractionIndex="2.4",
                        AbsorptionCoefficient="0.01 0.01 0.01")
    floor = lit(sc, 0.7, 0.7, 0.7)
    sc.ambient = "20 20 20"
    c = {(dx, dy, dz): sc.vertex((-1.5 + 3 * dx, 0.05 + 0.25 * dy, -1.0 + 2 * dz))
         for dx in (0, 1) for dy in (0, 1) for dz in (0, 1)}
    sc.mesh(glass, box_faces(c))
    sc.planes.append((floor, sc.vertex((0, 0, 0)), (0, 1, 0)))
    sc.lights.append(((0, 4, 3), (20000, 20000, 20000)))
    sc.camera((0, 0.25, 4), (0, -0.03, -1), (0, 1, 0), (-0.5, 0.5, -0.25, 0.25), 160, 80)
    write_scene(out, sc)
    return entry(sc, "agreement")


def mixed_magnitudes(out):
    """Written twice: with the floor as two triangles 2e6 across, and as a
    Plane through the origin, whose test has no large terms: the second is
    the first's reference."""
    entries = []
    for name, plane in (("mixed-magnitudes", False), ("mixed-magnitudes-plane", True)):
        sc = Scene(name)
        floor, small, tower = lit(sc, 0.8, 0.8, 0.8), lit(sc, 0.9, 0.4, 0.1), lit(sc, 0.3, 0.4, 0.9)
        if plane:
            sc.planes.append((floor, sc.vertex((0, 0, 0)), (0, 1, 0)))
        else:
            f = [sc.vertex((x, 0.0, z)) for x, z in ((-1e6, 1e6), (1e6, 1e6), (1e6, -1e6), (-1e6, -1e6))]
            sc.mesh(floor, [(f[0], f[1], f[2]), (f[0], f[2], f[3])])
        sc.spheres.append((small, sc.vertex((0.0, 0.0005, 0.0)), 0.0005))
        c = {(dx, dy, dz): sc.vertex((-0.0012 + 0.0006 * dx, 0.0008 * dy, -0.0004 + 0.0006 * dz))
             for dx in (0, 1) for dy in (0, 1) for dz in (0, 1)}
        sc.mesh(small, box_faces(c))
        t = {(dx, dy, dz): sc.vertex((-3e4 + 2e4 * dx, 6e4 * dy, -1e5 + 2e4 * dz))
             for dx in (0, 1) for dy in (0, 1) for dz in (0, 1)}
        sc.mesh(tower, box_faces(t))
        sc.lights.append(((0.002, 0.004, 0.003), (0.002, 0.002, 0.002)))
        sc.camera((0.0, 0.0012, 0.004), (0, -0.25, -1), (0, 1, 0), (-0.5, 0.5, -0.375, 0.375), 160, 120)
        write_scene(out, sc)
        if not plane:
            entries.append(entry(sc, "lighting", reference="mixed-magnitudes-plane"))
    return entries


# ---- output --------------------------------------------------------------------

# ---- the structures' failures (docs/stability.md, "Where each structure fails")

def ripple_sphere(sc, material, centre, radius, nu, nv):
    """A closed UV sphere of 2 nu (nv - 1) triangles whose radius ripples
    (so that no two triangles are alike), as a smooth mesh."""
    def v(j, i):
        th, ph = math.pi * j / nv, 2 * math.pi * (i % nu) / nu
        r = radius * (1 + 0.05 * math.sin(9 * th) * math.cos(11 * ph))
        return sc.vertex((centre[0] + r * math.sin(th) * math.cos(ph), centre[1] + r * math.cos(th),
                          centre[2] + r * math.sin(th) * math.sin(ph)))
    ids = {(j, i): v(j, i) for j in range(1, nv) for i in range(nu)}
    top, bottom = v(0, 0), v(nv, 0)
    faces = []
    for i in range(nu):
        faces.append((top, ids[(1, (i + 1) % nu)], ids[(1, i)]))
        faces.append((bottom, ids[(nv - 1, i)], ids[(nv - 1, (i + 1) % nu)]))
        for j in range(1, nv - 1):
            a, b, c, d = ids[(j, i)], ids[(j, (i + 1) % nu)], ids[(j + 1, i)], ids[(j + 1, (i + 1) % nu)]
            faces += [(a, b, d), (a, d, c)]
    sc.mesh(material, faces, smooth=True)
    return len(faces)


def teapot_stadium(out):
    """A dense mesh (a rippled sphere of 7,680 triangles) in a room 1000
    times its size: a uniform grid's cells follow the room, so the whole
    mesh falls into a cell or two (the grid's classic failure)."""
    sc = Scene("teapot-stadium")
    ripple_sphere(sc, lit(sc, 0.9, 0.5, 0.2), (0.0, 0.0, 0.0), 1.0, 96, 41)
    c = {(dx, dy, dz): sc.vertex((-500 + 1000 * dx, -1.2 + 500 * dy, -500 + 1000 * dz))
         for dx in (0, 1) for dy in (0, 1) for dz in (0, 1)}
    sc.mesh(lit(sc, 0.6, 0.6, 0.6), box_faces(c))
    sc.lights.append(((3.0, 5.0, 4.0), (600, 600, 600)))
    sc.camera((0.0, 0.5, 3.5), (0, -0.15, -1), (0, 1, 0), (-0.5, 0.5, -0.375, 0.375), 160, 120)
    write_scene(out, sc)
    return dict(entry(sc, "agreement"), structures=True)


def flat_axis(out):
    """Axis-aligned flat geometry seen along its planes: a floor of 32 x 32
    unit tiles in y = 0 and 33 fins standing in the planes x = 0..32; the
    camera stands in x = 16 (a fin's plane) at y = 1 (the fins' top
    edges) with an odd image, so its centre column and row of rays travel
    inside planes a kd-tree splits at (and a grid's cells end at)."""
    sc = Scene("flat-axis")
    floor, fin = lit(sc, 0.8, 0.8, 0.8), lit(sc, 0.2, 0.5, 0.9)
    n = 32
    grid_v = {(i, k): sc.vertex((float(i), 0.0, -float(k))) for i in range(n + 1) for k in range(n + 1)}
    tiles = []
    for i in range(n):
        for k in range(n):
            a, b, c, d = grid_v[(i, k)], grid_v[(i + 1, k)], grid_v[(i + 1, k + 1)], grid_v[(i, k + 1)]
            tiles += [(a, b, c), (a, c, d)]
    sc.mesh(floor, tiles)
    fins = []
    for i in range(n + 1):
        a, b = sc.vertex((float(i), 0.0, -1.0)), sc.vertex((float(i), 0.0, -float(n)))
        c, d = sc.vertex((float(i), 1.0, -float(n))), sc.vertex((float(i), 1.0, -1.0))
        fins += [(a, b, c), (a, c, d)]
    sc.mesh(fin, fins)
    sc.lights.append(((10.5, 6.0, 3.0), (3000, 3000, 3000)))
    sc.camera((16.0, 1.0, 4.0), (0, 0, -1), (0, 1, 0), (-0.6, 0.6, -0.45, 0.45), 161, 121)
    write_scene(out, sc)
    return dict(entry(sc, "agreement"), structures=True)


def thin_diagonal(out, side=48):
    """Long thin triangles (6 units long, 0.01 wide), side x side of them
    parallel to the box diagonal (1, 1, 1) and set 0.1 apart across it
    like the planks of a tilted fence: every triangle's box is most of the
    scene, so object splits cannot separate them (what spatial splits
    are for)."""
    sc = Scene("thin-diagonal")
    mat = lit(sc, 0.7, 0.7, 0.7)
    d = [1 / math.sqrt(3)] * 3
    u = [1 / math.sqrt(2), -1 / math.sqrt(2), 0.0]
    w = [1 / math.sqrt(6), 1 / math.sqrt(6), -2 / math.sqrt(6)]
    faces = []
    for i in range(side):
        for j in range(side):
            a = [0.1 * (i - side / 2) * u[k] + 0.1 * (j - side / 2) * w[k] - 3 * d[k] for k in range(3)]
            b = [a[k] + 6 * d[k] for k in range(3)]
            c = [b[k] + 0.01 * u[k] for k in range(3)]
            faces.append((sc.vertex(tuple(a)), sc.vertex(tuple(b)), sc.vertex(tuple(c))))
    sc.mesh(mat, faces)
    sc.lights.append(((4.0, 8.0, 10.0), (20000, 20000, 20000)))
    sc.camera((0.0, 1.0, 9.0), (0, -0.1, -1), (0, 1, 0), (-0.5, 0.5, -0.375, 0.375), 160, 120)
    write_scene(out, sc)
    return dict(entry(sc, "agreement"), structures=True)


def write_scene(out, sc):
    (out / f"{sc.name}.json").write_text(json.dumps(sc.json(), indent=1) + "\n")


def entry(sc, kind, reference=None, mask=None):
    """What the stability run measures on a scene: kind is cracks (mask of
    must-hit pixels), lighting (acne and leaks against the reference),
    coplanar (flicker in the masked overlap) or agreement; every scene is
    checked for NaN and crashes and compared with its reference. The
    scenes aimed at the structures add structures=True: the run also
    records each structure's build time, memory and tests per ray."""
    e = {"scene": f"{sc.name}.json", "image": f"{sc.name}.exr", "kind": kind,
         "triangles": sum(len(m[1]) for m in sc.meshes)}
    if reference:
        e["reference"] = f"{reference}.json"
    if mask:
        e["mask"] = mask
    return e


SCENES = {
    "closed-grid": closed_grid,
    "closed-sphere": closed_sphere,
    "axis-boxes": axis_boxes,
    "degenerate": lambda out: closed_grid(out, degenerate=True),
    "closed-grid-eps": lambda out: closed_grid(out, eps="1e-6"),
    "closed-sphere-eps": lambda out: closed_sphere(out, eps="1e-6"),
    "axis-boxes-eps": lambda out: axis_boxes(out, eps="1e-6"),
    "degenerate-eps": lambda out: closed_grid(out, degenerate=True, eps="1e-6"),
    "grazing": grazing,
    "coplanar": coplanar,
    "scaled-rooms": scaled_rooms,
    "transformed-rooms": transformed_rooms,
    "ellipsoid-1000": ellipsoid_1000,
    "inside-glass": inside_glass,
    "total-internal": total_internal,
    "mixed-magnitudes": mixed_magnitudes,
    "teapot-stadium": teapot_stadium,
    "flat-axis": flat_axis,
    "thin-diagonal": thin_diagonal,
}


def generate(out):
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    entries = []
    for make in SCENES.values():
        e = make(out)
        entries += e if isinstance(e, list) else [e]
    (out / "manifest.json").write_text(json.dumps({"scenes": entries}, indent=1) + "\n")
    return entries


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("-o", "--output", default="build/stability/scenes", help="folder to write the scenes into")
    args = ap.parse_args(argv)
    for e in generate(args.output):
        print(f"{args.output}/{e['scene']}: {e['kind']}, {e['triangles']} triangles")
    return 0


if __name__ == "__main__":
    sys.exit(main())
