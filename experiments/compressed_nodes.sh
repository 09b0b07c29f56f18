#!/usr/bin/env bash
# bvh-wide against bvh-wide-q (compressed nodes) in ray throughput: single
# rays and packets of 16, 1 and 2 threads, alternately, ROUNDS rounds, on
# the 1M-triangle bumpy sphere (experiments/generate.py, under
# build/generated), ton_Roosendaal_smooth and bunny. One line per run;
# docs/accelerators.md shows the medians.
#
#   experiments/compressed_nodes.sh [ROUNDS]     (default 2)
set -euo pipefail
cd "$(dirname "$0")/.."
ROUNDS=${1:-2}
RTLAB=${RTLAB:-build/rtlab}
COURSE=${RTLAB_COURSE_SCENES:-../shared/scenes/course/hw1}
sphere=build/generated/$(/usr/bin/python3 experiments/generate.py bumpy-sphere --triangles 1000000 --name-only)
[ -f "$sphere" ] || /usr/bin/python3 experiments/generate.py bumpy-sphere --triangles 1000000 -o build/generated >/dev/null
for r in $(seq "$ROUNDS"); do
    for sc in "$sphere" "$COURSE/akif_uslu/ton_Roosendaal_smooth.json" "$COURSE/bunny.json"; do
        for t in 1 2; do
            for pk in 1 16; do
                for a in bvh-wide bvh-wide-q; do
                    out=$("$RTLAB" bench --accel "$a" -t "$t" --packet "$pk" --seconds 1 "$sc")
                    echo "$(basename "$sc" .json) $a t=$t packet=$pk $(grep -o 'build_ms=[0-9.]* primary_mrays=[0-9.]* shadow_mrays=[0-9.]*' <<<"$out")"
                done
            done
        done
    done
done
