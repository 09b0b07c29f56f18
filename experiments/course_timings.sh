#!/usr/bin/env bash
# Render-phase milliseconds (median of N runs, as the CLI prints them) per
# course scene and accelerator, as a markdown table; the numbers in
# docs/performance.md come from this script.
#   experiments/course_timings.sh [build/rtlab] [scenes folder] [runs]
set -eu
RTLAB=${1:-build/rtlab}
SCENES=${2:-${RTLAB_COURSE_SCENES:-../shared/scenes/course/hw1}}
RUNS=${3:-5}
ACCELS=${ACCELS:-"bvh-median bvh-sah embree auto"}
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
printf '| scene |'; for a in $ACCELS; do printf ' %s ms |' "$a"; done; echo
printf '|---|'; for a in $ACCELS; do printf -- '---:|'; done; echo
for scene in simple two_spheres spheres spheres_mirror cornellbox cornellbox_recursive bunny bunny_with_plane \
             scienceTree akif_uslu/low_poly_smooth akif_uslu/ton_Roosendaal_smooth; do
    printf '| %s |' "$scene"
    for a in $ACCELS; do
        ms=$(for i in $(seq "$RUNS"); do
            "$RTLAB" --accel "$a" -o "$OUT" "$SCENES/$scene.json" 2>/dev/null | sed -n 's/.*render \([0-9.]*\) ms.*/\1/p'
        done | median)
        printf ' %s |' "${ms:-n/a}"
    done
    echo
done
