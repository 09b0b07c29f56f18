#!/bin/bash
# Two builds' render phase side by side: OLD and NEW are two rtlab
# programs (a worktree of the revision before a change, built, and this
# one); each row the median of ROUNDS alternated runs on THREADS threads
# (default 2; 1 is steadier on a shared VM, where two threads' times are
# bimodal) of the
# HW3 course scenes at 16 samples (a sixth to a sixtieth of their own; SPP=own: their own, the
# issue-20 and issue-36 targets' count) and the five seed scenes, on both render paths (PATHS to
# choose), and NEW / OLD. docs/performance.md keeps the tables.
#   [THREADS=1] experiments/compare_builds.sh /work/base/build/rtlab build/rtlab [ROUNDS]
#   SPP=own PATHS=wavefront experiments/compare_builds.sh OLD NEW 2
OLD=$1 NEW=$2 ROUNDS=${3:-5} THREADS=${THREADS:-2}
S=${RTLAB_COURSE:-$(dirname "$0")/../../shared/scenes/course}
out=$(mktemp -d)
run() { "$1" --threads "$THREADS" -o "$out" "${@:2}" 2>&1 | grep -o "render [0-9.]* ms" | head -1 | awk '{print $2}'; }
med() { printf '%s\n' "$@" | sort -n | sed -n "$(( ($# + 1) / 2 ))p"; }
echo "| scene, settings | old ms | new ms | new / old |"
echo "|---|---|---|---|"
SPP=${SPP:-16}
for path in ${PATHS:-wavefront recursive}; do
  for sc in hw3/cornellbox_area hw3/spheres_dof hw3/cornellbox_brushed_metal hw3/cornellbox_boxes_dynamic \
            hw3/ramazan_tokay/chessboard_arealight_dof hw1/bunny hw1/akif_uslu/low_poly_smooth hw1/bunny_with_plane hw1/cornellbox_recursive hw1/simple; do
    spp=(); [[ $sc == hw3/* && $SPP != own ]] && spp=(--spp "$SPP")
    o=(); n=()
    for _ in $(seq "$ROUNDS"); do o+=($(run "$OLD" --render $path "${spp[@]}" "$S/$sc.json")); n+=($(run "$NEW" --render $path "${spp[@]}" "$S/$sc.json")); done
    mo=$(med "${o[@]}") mn=$(med "${n[@]}")
    echo "| $sc, $path | $mo | $mn | $(awk -v a="$mo" -v b="$mn" 'BEGIN { printf "%.3f", b / a }') |"
  done
done
rm -rf "$out"
