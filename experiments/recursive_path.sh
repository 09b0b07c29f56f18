#!/bin/bash
# The recursive render path's time before and after issue 31 made it a
# wave of one sample (docs/performance.md, "One order of sums"): OLD and
# NEW are two builds' rtlab programs; each row the median render phase of
# 5 alternated runs on 2 threads.
#   experiments/recursive_path.sh /tmp/old/build/rtlab build/rtlab
OLD=$1 NEW=$2
S=${RTLAB_COURSE:-$(dirname "$0")/../../shared/scenes/course}
out=$(mktemp -d)
run() { "$1" --threads 2 -o "$out" "${@:2}" 2>&1 | grep -o "render [0-9.]* ms" | head -1 | awk '{print $2}'; }
med() { printf '%s\n' "$@" | sort -n | sed -n 3p; }
for spec in "--accel naive $S/hw1/cornellbox_recursive.json" "--accel naive $S/hw1/spheres.json" \
            "--accel grid $S/hw1/bunny_with_plane.json" "--accel bvh-wide --render recursive $S/hw1/cornellbox_recursive.json" \
            "--accel bvh-wide --render recursive --spp 16 $S/hw3/cornellbox_area.json" \
            "--accel bvh-wide --render recursive --spp 16 $S/hw3/spheres_dof.json" "--accel bvh-wide --spp 16 $S/hw3/cornellbox_area.json"; do
  o=(); n=()
  for r in 1 2 3 4 5; do o+=($(run "$OLD" $spec)); n+=($(run "$NEW" $spec)); done
  echo "| \`$spec\` | $(med "${o[@]}") | $(med "${n[@]}") |" | sed "s|$S/||"
done
rm -rf "$out"
