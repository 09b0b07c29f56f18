#!/usr/bin/env bash
# The recursive and the wavefront render paths timed side by side: each
# scene at each depth cap (max-depth 0 = camera rays and their shadow
# segments only, then one bounce more at a time, up to the scene's own
# MaxRecursionDepth), alternately, ROUNDS rounds, the best of each. The
# bounce column is what the bounce added to each path's time, so its
# ratio is the wavefront's gain on that bounce's rays alone.
# docs/performance.md shows the tables.
#
#   experiments/render_paths.sh [ROUNDS] [SPP] [DEPTHS] SCENE...
#   (defaults: 2 rounds; each camera's NumSamples; depth caps "0 1 2 3")
set -euo pipefail
cd "$(dirname "$0")/.."
ROUNDS=${1:-2}; SPP=${2:-}; DEPTHS=${3:-0 1 2 3}
shift 3 || { echo "usage: $0 ROUNDS SPP DEPTHS SCENE..." >&2; exit 2; }
RTLAB=${RTLAB:-build/rtlab}
best() { # path depth scene: the fastest of ROUNDS renders, in ms
    local b=""
    for _ in $(seq "$ROUNDS"); do
        ms=$("$RTLAB" --accel bvh-wide --render "$1" --max-depth "$2" ${SPP:+--spp "$SPP"} -o "$(mktemp -d)" "$3" 2>/dev/null |
             grep -o 'render [0-9.]* ms' | awk '{print $2}')
        b=$(awk -v a="$b" -v m="$ms" 'BEGIN { print (a == "" || m < a) ? m : a }')
    done
    echo "$b"
}
for sc in "$@"; do
    echo "## $(basename "$sc" .json)${SPP:+ at spp $SPP}"
    echo "| max-depth | recursive ms | wavefront ms | speed-up | bounce: recursive ms | wavefront ms | speed-up |"
    echo "|---|---|---|---|---|---|---|"
    pr=""; pw=""
    for d in $DEPTHS; do
        r=$(best recursive "$d" "$sc"); w=$(best wavefront "$d" "$sc")
        awk -v d="$d" -v r="$r" -v w="$w" -v pr="$pr" -v pw="$pw" 'BEGIN {
            line = sprintf("| %s | %.0f | %.0f | %.2f |", d, r, w, r / w)
            if (pr != "" && w - pw > 0) line = line sprintf(" %.0f | %.0f | %.2f |", r - pr, w - pw, (r - pr) / (w - pw))
            else line = line " | | |"
            print line }'
        pr=$r; pw=$w
    done
done
