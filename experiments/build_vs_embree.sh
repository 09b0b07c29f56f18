#!/usr/bin/env bash
# The 1M-triangle build, side by side: each rtlab binary given (a build of
# another revision first, say) builds bvh-sah and bvh-wide on the 1M bumpy
# sphere (experiments/generate.py's), then Embree MEDIUM builds the same
# triangles (../shared/tools/embree-bench: its second build after a warm-up
# one), round after round, so that this machine's drift hits all alike.
# Prints one line a round of build_ms (rtlab bench --seconds 0);
# docs/performance.md ("The 1M-triangle build") shows them.
#
#   experiments/build_vs_embree.sh [ROUNDS] RTLAB...      (default 5 rounds)
#   THREADS=1 ACCELS=bvh-sah experiments/build_vs_embree.sh 3 /tmp/old/rtlab build/rtlab
set -euo pipefail
cd "$(dirname "$0")/.."
ROUNDS=5
if [[ "${1:-}" =~ ^[0-9]+$ ]]; then ROUNDS=$1; shift; fi
[ $# -gt 0 ] || set -- build/rtlab
ACCELS=${ACCELS:-"bvh-sah bvh-wide"}
THREADS=${THREADS:-2}
BENCH=../shared/tools/embree-bench/run.sh
[ -x "$BENCH" ] || { echo "build_vs_embree: $BENCH not found" >&2; exit 1; }
src=build/generated/$(/usr/bin/python3 experiments/generate.py bumpy-sphere --triangles 1000000 --name-only)
[ -f "$src" ] || /usr/bin/python3 experiments/generate.py bumpy-sphere --triangles 1000000 -o build/generated >/dev/null
# Embree's triangles, converted once (run.sh writes them beside its binary).
tri_dir=${TRI_DIR:-${TMPDIR:-/tmp}/embree-bench}
TRI_DIR=$tri_dir "$BENCH" "$src" >/dev/null
tri=$tri_dir/$(basename "${src%.json}").tri
for r in $(seq "$ROUNDS"); do
    # The first process after Embree's pays for the memory Embree gave back
    # (this VM returns freed pages to its host, and faults them in again):
    # a build that is not counted takes that.
    "$1" bench --accel bvh-sah -t "$THREADS" --seconds 0 "$src" >/dev/null
    line="round $r"
    for a in $ACCELS; do
        for bin in "$@"; do
            ms=$("$bin" bench --accel "$a" -t "$THREADS" --seconds 0 "$src" | grep -o 'build_ms=[0-9.]*')
            line="$line  $a $bin ${ms#build_ms=}"
        done
    done
    ms=$("$tri_dir/embree_bench" "$tri" --min-time 0.01 | grep -o 'build_ms_medium=[0-9.]*')
    echo "$line  embree-medium ${ms#build_ms_medium=}"
done
