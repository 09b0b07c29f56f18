#!/usr/bin/env bash
# Milliseconds (median of N runs, as the CLI prints them) per course scene
# and accelerator, as a markdown table; the numbers in docs/performance.md
# and docs/accelerators.md come from this script. PHASE picks what is
# timed: render (the default), build, or total (layout + build + render:
# the time to the image but for reading and writing it, over every camera).
# THREADS is passed as -t (default: all cores); SPHERE1M=1 adds
# experiments/generate.py's 1M-triangle bumpy sphere.
#   experiments/course_timings.sh [build/rtlab] [scenes folder] [runs]
#   PHASE=total ACCELS="naive bvh-sah bvh-wide bvh-lbvh" experiments/course_timings.sh
set -eu
RTLAB=${1:-build/rtlab}
SCENES=${2:-${RTLAB_COURSE_SCENES:-../shared/scenes/course/hw1}}
RUNS=${3:-5}
ACCELS=${ACCELS:-"bvh-median bvh-sah embree auto"}
PHASE=${PHASE:-render}
THREADS=${THREADS:-0}
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
printf '| scene |'; for a in $ACCELS; do printf ' %s ms |' "$a"; done; echo
printf '|---|'; for a in $ACCELS; do printf -- '---:|'; done; echo
# One run's milliseconds of the phase, summed over the scene's cameras.
phase_ms() {
    "$RTLAB" --accel "$1" -t "$THREADS" -o "$OUT" "$2" 2>/dev/null | awk -v phase="$PHASE" '
        { for (i = 1; i < NF; i++) if ($(i + 1) ~ /^[0-9.]+$/) v[$i] = $(i + 1)
          render += v["render"] }
        NR == 1 { build = v["build"]; layout = v["layout"] }  # once, before the first camera
        END { if (NR) printf "%.1f\n", phase == "build" ? build : phase == "total" ? layout + build + render : render }'
}
SCENE_LIST="simple two_spheres spheres spheres_mirror cornellbox cornellbox_recursive bunny bunny_with_plane
            scienceTree akif_uslu/low_poly_smooth akif_uslu/ton_Roosendaal_smooth"
if [ "${SPHERE1M:-0}" = 1 ]; then
    name=$(/usr/bin/python3 experiments/generate.py bumpy-sphere --triangles 1000000 --name-only)
    [ -f "build/generated/$name" ] || /usr/bin/python3 experiments/generate.py bumpy-sphere --triangles 1000000 -o build/generated >/dev/null
    SCENE_LIST="$SCENE_LIST $(pwd)/build/generated/${name%.json}"
fi
for scene in $SCENE_LIST; do
    case "$scene" in /*) file=$scene.json ;; *) file=$SCENES/$scene.json ;; esac
    printf '| %s |' "$(basename "$scene")"
    for a in $ACCELS; do
        ms=$(for i in $(seq "$RUNS"); do phase_ms "$a" "$file"; done | median)
        printf ' %s |' "${ms:-n/a}"
    done
    echo
done
