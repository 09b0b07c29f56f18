#!/usr/bin/python3
"""Where a render's time goes, by the kind of work: the shares of
traversal, primitive tests, shading, light sampling, the sampler, ray
set-up and the queues, from `perf record` (cycles sampled, one thread) and
from callgrind (instructions executed), one row per scene.

    experiments/profile_shares.py [--rtlab build/rtlab] [--spp 16] [--callgrind-spp 2] SCENE.json...

Each function is put in the first category whose pattern matches its
name (CATEGORIES below); what matches none is "other". The render runs
on one thread, so that the shares are of one core's work; `--spp`
overrides the scene's sample count (the shares of a sampled render do not
depend on it beyond the first few samples). Prints a markdown table per
tool; docs/performance.md shows them.
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

# (category, pattern over the symbol name); first match wins.
CATEGORIES = [
    ("primitive tests", r"packets?_closest|packets?_any|packet2?_mt|sphere_closest|sphere_any|tri_watertight|prim_tri|leaf_"),
    ("traversal", r"walk_|closest_n_|any_n_|^closest_(sse|avx)|^any_(sse|avx)|node_hits|rays_make|rtl_closest_hit|rtl_occluded|plane|instance_space|rtl_wide"),
    ("sampler", r"stratified|permute|rtl_sample|sampler_|halton|sobol|independent|mix64|^fill_|^lanes_[12]d|strata"),
    ("light sampling", r"rtl_light|local_light|^sample$|light_sample|surface_sample|environment|emitter|pdf|mesh_sample|distribution|^find$|^weigh$|^choose"),
    ("shading", r"shade|bsdf|eval|powf|expf|sincos|fmaxf|fminf|glossy|surface_at|normal|texture|fresnel|brdf|lobe|checker|decal"),
    ("ray set-up", r"camera_ray|rays_(sse|avx)|pixel_sample_ray|spawn"),
    ("queues and wave", r"queue|trace_shadows|trace_paths|run_paths|wavefront|grouped|pixel_add|pixel_store|wave_|memset|memcpy"),
]
# The image file's writing (zlib, libpng) is not the render's: left out of
# the totals, which at a few samples it would weigh on.
NOT_RENDER = r"libz\.so|libpng|png_write"
ORDER = [c for c, _ in CATEGORIES] + ["other"]


def category(sym):
    for name, pat in CATEGORIES:
        if re.search(pat, sym):
            return name
    return "other"


def render_cmd(rtlab, spp, scene, out):
    return [rtlab, "-t", "1", "--spp", str(spp), "-o", out, scene]


def perf_shares(rtlab, spp, scene, work):
    data = os.path.join(work, "perf.data")
    subprocess.run(["perf", "record", "-q", "-F", "2000", "-o", data] + render_cmd(rtlab, spp, scene, work),
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    rep = subprocess.run(["perf", "report", "-i", data, "--no-children", "--sort", "dso,symbol", "--stdio", "-q"],
                         check=True, capture_output=True, text=True).stdout
    shares = {}
    for line in rep.splitlines():
        m = re.match(r"\s*([\d.]+)%\s+(\S+)\s+\[[.k]\]\s+(\S+)", line)
        if m and not re.search(NOT_RENDER, m.group(2) + " " + m.group(3)):
            if os.environ.get("PROFILE_OTHER") and category(m.group(3)) == "other":
                print("other:", line.strip(), file=sys.stderr)
            c = category(re.sub(r"\.(constprop|isra|part)\.\d+", "", m.group(3)))
            shares[c] = shares.get(c, 0.0) + float(m.group(1))
    return normalised(shares)


def normalised(shares):
    total = sum(shares.values())
    return {c: 100.0 * v / total for c, v in shares.items()} if total else {}


def callgrind_shares(rtlab, spp, scene, work):
    out = os.path.join(work, "callgrind.out")
    subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=" + out] + render_cmd(rtlab, spp, scene, work),
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    rep = subprocess.run(["callgrind_annotate", "--threshold=100", out], check=True, capture_output=True,
                         text=True).stdout
    counts = {}
    for line in rep.splitlines():
        m = re.match(r"\s*([\d,]+)\s+\([^)]*\)\s+\S*:(\S+)", line)
        if m and not re.search(NOT_RENDER, line):
            n = int(m.group(1).replace(",", ""))
            c = category(re.sub(r"\.(constprop|isra|part)\.\d+|'\d+", "", m.group(2)))
            counts[c] = counts.get(c, 0) + n
    return normalised(counts)


def table(title, rows):
    print(f"\n{title}\n")
    print("| scene | " + " | ".join(ORDER) + " |")
    print("|---|" + "---:|" * len(ORDER))
    for name, shares in rows:
        print(f"| {name} | " + " | ".join(f"{shares.get(c, 0.0):.1f}" for c in ORDER) + " |")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rtlab", default="build/rtlab")
    ap.add_argument("--spp", type=int, default=16)
    ap.add_argument("--callgrind-spp", type=int, default=2, help="0: no callgrind table")
    ap.add_argument("scenes", nargs="+")
    a = ap.parse_args()
    perf_rows, cg_rows = [], []
    for scene in a.scenes:
        name = os.path.splitext(os.path.basename(scene))[0]
        with tempfile.TemporaryDirectory() as work:
            perf_rows.append((name, perf_shares(a.rtlab, a.spp, scene, work)))
            if a.callgrind_spp:
                cg_rows.append((name, callgrind_shares(a.rtlab, a.callgrind_spp, scene, work)))
        print(f"profiled {name}", file=sys.stderr)
    table(f"Cycles by category, % (`perf record`, 1 thread, {a.spp} spp)", perf_rows)
    if cg_rows:
        table(f"Instructions by category, % (callgrind, 1 thread, {a.callgrind_spp} spp)", cg_rows)


if __name__ == "__main__":
    main()
