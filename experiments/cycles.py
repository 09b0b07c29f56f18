#!/usr/bin/env python3
"""An independent path tracer for homework 6: a scene of ours (the Cornell
box of experiments/pathtraced.py) converted to Blender and rendered by
Cycles (Debian's `blender`, headless), as linear OpenEXR in rtlab's units.

  /usr/bin/python3 experiments/cycles.py OUT.exr [--res 64] [--samples 1024] [--seed 1] [--depth 8]

How the scene maps (docs/sampling.md says the same):
- units: rtlab's radiance is in the course's 0..255 units; Cycles' is 1 for
  a white emission of strength 1 seen directly. An emitter of Radiance R
  becomes an Emission shader of strength R / 255, and Cycles' pixels are
  multiplied by 255 on the way back;
- materials: the normalised diffuse BRDF (kd / pi) is Cycles' Diffuse BSDF
  of colour kd (roughness 0: Lambert); the mirror (MirrorReflectance m,
  no diffuse) a Glossy BSDF of roughness 0 and colour m; the dielectric a
  Glass BSDF of roughness 0, white, of the same index; both sides of the
  LightMesh emit, as Cycles' emission does;
- spheres: UV spheres of 256 x 128 faces, smooth-shaded (Cycles has no
  analytic sphere); the box and the light are the same triangles;
- camera: the same position, gaze point and vertical field of view; y up
  becomes Blender's z up (x, y, z) -> (x, -z, y);
- pixels: a box filter one pixel wide (rtlab's samples are uniform over
  the pixel), colour management off (view transform Standard, no look,
  exposure 0, gamma 1; the EXR holds scene-linear values), no denoising,
  no clamping, caustics on, MaxRecursionDepth as max_bounces (Cycles' 0
  bounces is direct light alone, rtlab's MaxRecursionDepth 0 likewise).
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import pathtraced as pt  # noqa: E402

BLENDER_SCRIPT = r'''
import bpy, bmesh, json, sys, mathutils
spec = json.loads(open(sys.argv[sys.argv.index("--") + 1]).read())
bpy.ops.wm.read_factory_settings(use_empty=True)
sc = bpy.context.scene
sc.render.engine = "CYCLES"
cy = sc.cycles
cy.device = "CPU"
cy.samples = spec["samples"]
cy.use_adaptive_sampling = False
cy.use_denoising = False
cy.seed = spec["seed"]
cy.max_bounces = cy.diffuse_bounces = cy.glossy_bounces = cy.transmission_bounces = spec["depth"]
cy.transparent_max_bounces = spec["depth"]
cy.sample_clamp_direct = cy.sample_clamp_indirect = 0.0
cy.caustics_reflective = cy.caustics_refractive = True
cy.blur_glossy = 0.0
cy.pixel_filter_type = "BOX"
cy.filter_width = 1.0
sc.render.threads_mode = "FIXED"
sc.render.threads = spec["threads"]
sc.render.resolution_x, sc.render.resolution_y = spec["res"]
sc.render.resolution_percentage = 100
sc.view_settings.view_transform = "Standard"
sc.view_settings.look = "None"
sc.view_settings.exposure = 0.0
sc.view_settings.gamma = 1.0
sc.render.image_settings.file_format = "OPEN_EXR"
sc.render.image_settings.color_depth = "32"
sc.render.filepath = spec["out"]
world = bpy.data.worlds.new("black")
world.use_nodes = True
world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.0
sc.world = world

def to_b(p):
    return (p[0], -p[2], p[1])

def material(name, m):
    mat = bpy.data.materials.new(name)
    mat.use_nodes = True
    nt = mat.node_tree
    nt.nodes.clear()
    out = nt.nodes.new("ShaderNodeOutputMaterial")
    kind = m["kind"]
    if kind == "emission":
        n = nt.nodes.new("ShaderNodeEmission")
        n.inputs["Color"].default_value = (*m["colour"], 1)
        n.inputs["Strength"].default_value = m["strength"]
    elif kind == "diffuse":
        n = nt.nodes.new("ShaderNodeBsdfDiffuse")
        n.inputs["Color"].default_value = (*m["colour"], 1)
        n.inputs["Roughness"].default_value = 0.0
    elif kind == "mirror":
        n = nt.nodes.new("ShaderNodeBsdfGlossy")
        n.distribution = "SHARP"
        n.inputs["Color"].default_value = (*m["colour"], 1)
    else:
        n = nt.nodes.new("ShaderNodeBsdfGlass")
        n.distribution = "SHARP"
        n.inputs["Color"].default_value = (1, 1, 1, 1)
        n.inputs["IOR"].default_value = m["ior"]
    nt.links.new(n.outputs[0], out.inputs["Surface"])
    return mat

for i, obj in enumerate(spec["objects"]):
    mat = material(f"m{i}", obj["material"])
    if obj["kind"] == "mesh":
        me = bpy.data.meshes.new(f"mesh{i}")
        me.from_pydata([to_b(v) for v in obj["vertices"]], [], obj["faces"])
        ob = bpy.data.objects.new(f"o{i}", me)
    else:
        bm = bmesh.new()
        bmesh.ops.create_uvsphere(bm, u_segments=256, v_segments=128, radius=obj["radius"])
        me = bpy.data.meshes.new(f"sphere{i}")
        bm.to_mesh(me)
        bm.free()
        for poly in me.polygons:
            poly.use_smooth = True
        ob = bpy.data.objects.new(f"o{i}", me)
        ob.location = to_b(obj["centre"])
    ob.data.materials.append(mat)
    sc.collection.objects.link(ob)

cam = bpy.data.cameras.new("cam")
cam.sensor_fit = "VERTICAL"
cam.angle_y = spec["fovy"] * 3.141592653589793 / 180
cam.clip_start = 1e-3
co = bpy.data.objects.new("cam", cam)
co.location = to_b(spec["eye"])
d = mathutils.Vector(to_b(spec["target"])) - mathutils.Vector(to_b(spec["eye"]))
co.rotation_euler = d.to_track_quat("-Z", "Y").to_euler()
sc.collection.objects.link(co)
sc.camera = co
bpy.ops.render.render(write_still=True)
'''


def floats(text):
    return [float(x) for x in text.split()]


def spec_of(scene):
    """What the Blender script builds, from one of pathtraced.py's scenes
    (the kinds that scene uses: meshes, spheres, a LightMesh; the
    normalised diffuse BRDF, mirrors, dielectrics; one lookAt camera)."""
    s = scene["Scene"]
    verts = floats(s["VertexData"]["_data"])
    vert = lambda i: verts[3 * (i - 1):3 * i]  # noqa: E731
    mats = {m["_id"]: m for m in s["Materials"]["Material"]}

    def material(mid):
        m = mats[mid]
        if m.get("_type") == "mirror":
            return {"kind": "mirror", "colour": floats(m["MirrorReflectance"])}
        if m.get("_type") == "dielectric":
            return {"kind": "glass", "ior": float(m["RefractionIndex"])}
        return {"kind": "diffuse", "colour": floats(m["DiffuseReflectance"])}

    def mesh(faces, mat):
        idx = [int(i) for i in faces.split()]
        used = sorted(set(idx))
        at = {v: k for k, v in enumerate(used)}
        return {"kind": "mesh", "vertices": [vert(v) for v in used],
                "faces": [[at[i] for i in idx[t:t + 3]] for t in range(0, len(idx), 3)], "material": mat}

    objects = []
    for m in s["Objects"].get("Mesh", []):
        objects.append(mesh(m["Faces"]["_data"], material(m["Material"])))
    for sp in s["Objects"].get("Sphere", []):
        objects.append({"kind": "sphere", "centre": vert(int(sp["Center"])), "radius": float(sp["Radius"]),
                        "material": material(sp["Material"])})
    lm = s["Objects"]["LightMesh"]
    r = floats(lm["Radiance"])
    peak = max(r)
    objects.append(mesh(lm["Faces"]["_data"], {"kind": "emission", "colour": [c / peak for c in r],
                                               "strength": peak / 255.0}))
    cam = s["Cameras"]["Camera"]
    return {"objects": objects, "eye": floats(cam["Position"]), "target": floats(cam["GazePoint"]),
            "fovy": float(cam["FovY"]), "depth": int(s["MaxRecursionDepth"])}


def render(scene, out, res, samples, seed, threads=2, blender="blender"):
    """Cycles' image of `scene` into out (EXR), in rtlab's units (x 255);
    returns it as an H x W x 3 float array."""
    import OpenImageIO as oiio
    spec = dict(spec_of(scene), res=[res, res], samples=samples, seed=seed, threads=threads,
                out=str(Path(out).with_suffix("")) + "_cycles.exr")
    with tempfile.TemporaryDirectory() as tmp:
        sp, script = Path(tmp) / "spec.json", Path(tmp) / "build.py"
        sp.write_text(json.dumps(spec))
        script.write_text(BLENDER_SCRIPT)
        subprocess.run([blender, "-b", "--factory-startup", "-noaudio", "--python", str(script), "--", str(sp)],
                       check=True, capture_output=True, env=dict(os.environ, BLENDER_USER_CONFIG=tmp))
    buf = oiio.ImageBuf(spec["out"])
    img = buf.get_pixels(oiio.FLOAT)[..., :3] * 255.0
    os.replace(spec["out"], out)
    return img


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--res", type=int, default=64)
    ap.add_argument("--samples", type=int, default=1024)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--depth", type=int, default=8)
    args = ap.parse_args()
    img = render(pt.cornell(res=(args.res, args.res), depth=args.depth), args.out, args.res, args.samples, args.seed)
    print(args.out, img.shape, float(img.mean()))


if __name__ == "__main__":
    main()
