#!/usr/bin/env bash
# The images a refactoring must leave byte for byte as they were: every
# hw1, hw2 and hw3 course image (hw3 at 4 samples, and at 9 and 10), on both render paths
# and both precisions; the hw4 course scenes that render and our textured
# showcase; every stage, every bug and every sampler on the
# scenes that show them; every structure on a transformed and a sampled
# scene. Written as linear OpenEXR (every float, not 8 bits of it), one
# checksum a render in OUT/sums.txt; two such files compare with diff.
#
#   experiments/same_bytes.sh OUT        (RTLAB=path/to/rtlab to choose the binary)
#   diff before/sums.txt after/sums.txt  (empty: the same bytes)
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:?usage: $0 OUT}
RTLAB=${RTLAB:-build/rtlab}
SH=../shared/scenes/course
[ -d "$SH/hw1" ] || { echo "same_bytes: the course scenes are not at $SH" >&2; exit 2; }
mkdir -p "$OUT"
: > "$OUT/sums.txt"

render() { # name, then rtlab's arguments: one render, its images' checksums
    local name=$1; shift
    local dir="$OUT/$name"
    mkdir -p "$dir"
    "$RTLAB" --quiet --exr -o "$dir" "$@"
    (cd "$dir" && find . -type f | sort | xargs sha256sum | sed "s|  ./|  $name/|") >> "$OUT/sums.txt"
}

# A course scene's name with its folder's (hw1 and hw2 both have a spheres.json).
course_name() { local n=${1#"$SH"/}; n=${n%.json}; echo "${n//\//-}"; }

course=("$SH"/hw1/*.json "$SH"/hw1/akif_uslu/*.json "$SH"/hw2/*.json "$SH"/hw2/akif_uslu/*.json)
sampled=("$SH"/hw3/*.json "$SH"/hw3/ramazan_tokay/*.json)
for path in wavefront recursive; do
    for prec in float double; do
        for sc in "${course[@]}"; do render "course-$path-$prec-$(course_name "$sc")" --render $path --precision $prec "$sc"; done
        for sc in "${sampled[@]}"; do render "hw3-$path-$prec-$(basename "$sc" .json)" --render $path --precision $prec --spp 4 "$sc"; done
    done
done

# Counts past the samplers' table threshold (8) and lanes, square and not,
# and our path-traced scenes.
for path in wavefront recursive; do
    for spp in 9 10; do
        for sc in "${sampled[@]}"; do render "hw3-$path-spp$spp-$(basename "$sc" .json)" --render $path --spp $spp "$sc"; done
    done
    for sc in experiments/scenes/pathtraced/*.json; do render "pt-$path-$(basename "$sc" .json)" --render $path --spp 16 "$sc"; done
done

textured=("$SH"/hw4/sphere_perlin*.json "$SH"/hw4/cube_perlin_bump.json "$SH"/hw4/tunnel_of_doom/tunnel_of_doom_000.json
          experiments/scenes/textured/showcase.json)
for path in wavefront recursive; do
    for sc in "${textured[@]}"; do render "hw4-$path-$(basename "$sc" .json)" --render $path --spp 4 "$sc"; done
done

shown=(experiments/scenes/demo_sampled.json "$SH/hw2/ellipsoids.json" "$SH/hw3/cornellbox_boxes_dynamic.json"
       "$SH/hw3/cornellbox_area.json" "$SH/hw3/spheres_dof.json" "$SH/hw3/cornellbox_brushed_metal.json")
for stage in $("$RTLAB" --list-stages | awk '{print $1}'); do
    for sc in "${shown[@]}"; do render "stage-$stage-$(basename "$sc" .json)" --stage "$stage" --spp 4 "$sc"; done
done
for bug in $("$RTLAB" --list-bugs | awk '{print $1}'); do
    for sc in "${shown[@]}"; do render "bug-$bug-$(basename "$sc" .json)" --bug "$bug" --spp 4 "$sc"; done
done
for sampler in $("$RTLAB" --list-samplers | awk '{print $1}'); do
    for sc in "${shown[@]}"; do render "sampler-$sampler-$(basename "$sc" .json)" --sampler "$sampler" --spp 4 "$sc"; done
done
render "light-samples-3-area" --light-samples 3 --spp 4 "$SH/hw3/cornellbox_area.json"
render "adaptive-dof" --adaptive 2 --adaptive-min 4 --spp 16 "$SH/hw3/spheres_dof.json"
render "fast-math-dof" --fast-math on --spp 4 "$SH/hw3/spheres_dof.json"
render "offset-scaled-mirror-room" --offset scaled "$SH/hw2/mirror_room.json"
for accel in $("$RTLAB" --list-accels | awk '{print $1}'); do
    for path in wavefront recursive; do
        render "accel-$accel-$path-simple_transform" --accel "$accel" --render $path "$SH/hw2/simple_transform.json"
        render "accel-$accel-$path-demo_sampled" --accel "$accel" --render $path experiments/scenes/demo_sampled.json
    done
done
echo "$(wc -l < "$OUT/sums.txt") images in $OUT/sums.txt"
