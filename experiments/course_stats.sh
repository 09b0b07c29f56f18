#!/usr/bin/env bash
# Structure and traversal statistics (rtlab --stats) per course scene and
# accelerator, as a markdown table, for docs/accelerators.md.
#   experiments/course_stats.sh [build/rtlab] [scenes folder]
set -eu
RTLAB=${1:-build/rtlab}
SCENES=${2:-${RTLAB_COURSE_SCENES:-../shared/scenes/course/hw1}}
ACCELS=${ACCELS:-"mesh-aabb bvh-median bvh-sah"}
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
echo "| scene | accel | nodes | leaves | depth | items/leaf (max) | KiB | SAH cost | box tests/ray | prim tests/ray |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"
for scene in ${STATS_SCENES:-cornellbox bunny scienceTree akif_uslu/low_poly_smooth akif_uslu/ton_Roosendaal_smooth}; do
    for a in $ACCELS; do
        "$RTLAB" --quiet --stats --accel "$a" -o "$OUT" "$SCENES/$scene.json" 2>/dev/null | awk -v s="$scene" -v a="$a" '
            /^  [A-Z]/ { group = $1 }
            /^    / && group == "Acceleration" || /^    / && group == "Render" {
                key = $0; sub(/^ +/, "", key); val = $NF; sub(/ +[^ ]+$/, "", key); v[key] = val }
            END { printf "| %s | %s | %d | %d | %d | %.2f (%d) | %.0f | %.2f | %.2f | %.2f |\n", s, a, v["nodes"],
                  v["leaves"], v["max depth"], v["mean leaf items"], v["max leaf items"], v["bytes"] / 1024,
                  v["sah cost"], v["box tests per ray"], v["prim tests per ray"] }'
    done
done
