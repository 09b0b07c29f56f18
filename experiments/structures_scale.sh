#!/usr/bin/env bash
# Every structure on experiments/generate.py's bumpy sphere at 1M and 10M
# triangles (generated into build/generated when missing): build and
# render time, the structure's memory, the process's peak memory, and
# what happened (ok, refused with rtlab's message, or killed by a
# signal), as a markdown table: docs/stability.md, "Scale". (Embree's
# memory is its own: the structure column is left empty for it.)
#   experiments/structures_scale.sh [build/rtlab] [triangle counts]
#   ACCELS="bvh-sah grid" experiments/structures_scale.sh build/rtlab "1000000"
set -u
RTLAB=${1:-build/rtlab}
COUNTS=${2:-"1000000 10000000"}
ACCELS=${ACCELS:-"bvh-median bvh-sah bvh-lbvh bvh-sbvh bvh-wide grid kdtree embree"}
PYTHON=${PYTHON:-/usr/bin/python3}
HERE=$(cd "$(dirname "$0")" && pwd)
GEN=$HERE/../build/generated
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
echo "| triangles | accel | build ms | render ms | structure MiB | peak RSS MiB | outcome |"
echo "|---:|---|---:|---:|---:|---:|---|"
for n in $COUNTS; do
    name=$("$PYTHON" "$HERE/generate.py" bumpy-sphere --triangles "$n" --name-only)
    [ -f "$GEN/$name" ] || "$PYTHON" "$HERE/generate.py" bumpy-sphere --triangles "$n" -o "$GEN" >/dev/null
    tris=${name#bumpy-sphere-}; tris=${tris%.json}
    for a in $ACCELS; do
        /usr/bin/time -f "rss %M" -o "$OUT/time" "$RTLAB" --accel "$a" --stats -o "$OUT" "$GEN/$name" >"$OUT/log" 2>&1
        rc=$?
        rss=$(awk '/^rss/ {printf "%.0f", $2 / 1024}' "$OUT/time")
        if [ $rc -eq 0 ]; then outcome=ok
        elif [ $rc -gt 128 ] || grep -q "signal" "$OUT/time"; then outcome="killed ($(grep -o 'signal [0-9]*' "$OUT/time"))"
        else outcome="refused: $(grep -m1 '^rtlab:' "$OUT/log" | sed 's/^rtlab: //')"; fi
        awk -v n="$tris" -v a="$a" -v rss="$rss" -v outcome="$outcome" '
            / build [0-9.]+ ms, render / { for (i = 1; i < NF; i++) { if ($i == "build") b = $(i + 1); if ($i == "render") r = $(i + 1) } }
            /^  [A-Z]/ { group = $1 }
            group == "Acceleration" && $1 == "bytes" { bytes = $2 }
            END { printf "| %s | %s | %s | %s | %s | %s | %s |\n", n, a, b ? b + 0 : "—", r ? r + 0 : "—",
                  (bytes > 0 ? sprintf("%.1f", bytes / 1048576) : "—"), rss, outcome }' "$OUT/log"
    done
done
