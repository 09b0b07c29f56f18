#!/usr/bin/env bash
# Memory over a long run: the peak resident size of one rtlab run over the
# first FEW frames of a deforming sequence against one over all MANY
# (experiments/generate.py deform: each frame reads a new moving mesh, so
# each lays out and builds again), and their ratio. A run whose memory
# grows with its frames (a leak, a cache that keeps every mesh) shows a
# ratio well above 1; issue 23 asks for at most 1.10 at 30 and 300.
#
#   experiments/sequence_memory.sh [FEW] [MANY] [TRIANGLES] [ACCEL] [REBUILD]   (30 300 6000 bvh-sah changed)
set -euo pipefail
cd "$(dirname "$0")/.."
FEW=${1:-30}; MANY=${2:-300}; TRIS=${3:-6000}; ACCEL=${4:-bvh-sah}; REBUILD=${5:-changed}
RTLAB=${RTLAB:-build/rtlab}
dir=build/generated/deform-memory-$MANY-$TRIS
[ -d "$dir" ] || /usr/bin/python3 experiments/generate.py deform --frames "$MANY" --triangles "$TRIS" -o "$dir" >/dev/null
mapfile -t frames < <(ls "$dir"/deform-*-f*.json)
peak() { # frames...: the run's peak resident size in KiB
    /usr/bin/time -f '%M' "$RTLAB" --quiet --accel "$ACCEL" --rebuild "$REBUILD" -o "$(mktemp -d)" "$@" 2>&1 >/dev/null | tail -1
}
few=$(peak "${frames[@]:0:$FEW}")
many=$(peak "${frames[@]}")
awk -v f="$FEW" -v m="$MANY" -v a="$few" -v b="$many" \
    'BEGIN { printf "peak resident after %d frames: %d KiB; after %d: %d KiB; ratio %.3f\n", f, a, m, b, b / a }'
