#!/usr/bin/env bash
# Baked against per-object transforms, for meshes that nothing instances:
# the default build bakes them into world space at commit; a build with
# -Dc_args=-DRTL_BAKE=0 (made here in build-nobake/) keeps each transform
# and carries rays into the mesh's space instead. Prints a markdown table
# of bvh-sah throughput (rtlab bench, 1 thread) and render ms (median of
# RUNS, 2 threads) for both; docs/performance.md has the numbers.
#   experiments/bake_timings.sh [hw2 course folder] [runs]
set -eu
HW2=${1:-${RTLAB_COURSE_SCENES_HW2:-../shared/scenes/course/hw2}}
RUNS=${2:-5}
[ -f build-nobake/build.ninja ] || meson setup build-nobake -Dc_args=-DRTL_BAKE=0 >/dev/null
ninja -C build >/dev/null
ninja -C build-nobake >/dev/null
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
# two_berserkers without its MeshInstances: 18 transformed meshes that nothing instances.
/usr/bin/python3 - "$HW2/akif_uslu/two_berserkers.json" "$WORK/berserkers_alone.json" <<'PY'
import json, os, sys
src, out = sys.argv[1], sys.argv[2]
d = json.load(open(src))
objs = d["Scene"]["Objects"]
del objs["MeshInstance"]
for m in objs["Mesh"]:
    m["Faces"]["_plyFile"] = os.path.join(os.path.dirname(os.path.abspath(src)), m["Faces"]["_plyFile"])
json.dump(d, open(out, "w"))
PY
# A generated 500k-triangle mesh, turned, scaled and moved.
scene=$(/usr/bin/python3 experiments/generate.py bumpy-sphere --triangles 500000 -o "$WORK")
/usr/bin/python3 - "$scene" "$WORK/sphere_moved.json" <<'PY'
import json, os, sys
d = json.load(open(sys.argv[1]))
sc = d["Scene"]
sc["Transformations"] = {"Rotation": {"_id": "1", "_data": "30 1 1 0"}, "Scaling": {"_id": "1", "_data": "1.2 0.8 1"},
                         "Translation": {"_id": "1", "_data": "0.1 -0.1 0"}}
m = sc["Objects"]["Mesh"]
m["Transformations"] = "r1 s1 t1"
m["Faces"]["_plyFile"] = os.path.join(os.path.dirname(os.path.abspath(sys.argv[1])), m["Faces"]["_plyFile"])
json.dump(d, open(sys.argv[2], "w"))
PY
median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
field() { sed -n "s/.* $1=\([0-9.]*\).*/\1/p"; }
echo "| scene | layout | primary Mrays/s | shadow Mrays/s | render ms |"
echo "|---|---|---:|---:|---:|"
for s in berserkers_alone sphere_moved; do
    for b in build build-nobake; do
        line=$("$b/rtlab" bench --accel bvh-sah -t 1 --seconds 2 "$WORK/$s.json")
        ms=$(for i in $(seq "$RUNS"); do
            "$b/rtlab" --accel bvh-sah -t 2 -o "$WORK" "$WORK/$s.json" 2>/dev/null | sed -n 's/.*render \([0-9.]*\) ms.*/\1/p'
        done | median)
        echo "| $s | $([ "$b" = build ] && echo baked || echo per-object transform) | $(field primary_mrays <<<"$line") |" \
             "$(field shadow_mrays <<<"$line") | $ms |"
    done
done
