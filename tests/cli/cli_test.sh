#!/usr/bin/env bash
# The rtlab command line as a user meets it: exit codes, the one-line errors
# for bad input (tests/bad/), where images go, and what an interrupted run
# leaves behind. Usage: cli_test.sh path/to/rtlab path/to/source-root
set -u
RTLAB=$1
SRC=$2
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
passed=0 failed=0

check() { # name, then a command that must succeed (or exit 77 to skip, saying why)
    local name=$1 rc; shift
    ( "$@" ) >"$WORK/log" 2>&1; rc=$?
    if [ $rc -eq 0 ]; then
        passed=$((passed + 1)); echo "ok   $name"
    elif [ $rc -eq 77 ]; then
        echo "skip $name: $(tail -n 1 "$WORK/log")"
    else
        failed=$((failed + 1)); echo "FAIL $name"; sed 's/^/     /' "$WORK/log"
    fi
}

# A render of a mesh big enough that naive takes seconds, for interrupting.
slow_scene() {
    /usr/bin/python3 - "$1" <<'PY'
import json, sys
n = 60
verts, faces = [], []
for i in range(n + 1):
    for j in range(n + 1):
        verts += [i / n * 2 - 1, j / n * 2 - 1, -2 - 0.1 * ((i * j) % 3)]
for i in range(n):
    for j in range(n):
        a = i * (n + 1) + j + 1
        faces += [a, a + n + 1, a + 1, a + 1, a + n + 1, a + n + 2]
scene = {"Scene": {"Cameras": {"Camera": {"_id": "1", "Position": "0 0 0", "Gaze": "0 0 -1", "Up": "0 1 0",
         "NearPlane": "-1 1 -1 1", "NearDistance": "1", "ImageResolution": "2000 2000", "ImageName": "slow.png"}},
         "Lights": {"AmbientLight": "25 25 25"},
         "Materials": {"Material": {"_id": "1", "AmbientReflectance": "1 1 1"}},
         "VertexData": {"_data": " ".join(map(str, verts))},
         "Objects": {"Mesh": {"Material": "1", "Faces": {"_data": " ".join(map(str, faces))}}}}}
json.dump(scene, open(sys.argv[1], "w"))
PY
}

t_version() { "$RTLAB" --version | grep -q '^rtlab [0-9]'; }
t_help() { "$RTLAB" --help | grep -q -- '--accel'; }
t_list_accels() {
    out=$("$RTLAB" --list-accels)
    for a in naive mesh-aabb bvh-median bvh-sah bvh-lbvh bvh-sbvh grid kdtree auto; do grep -q "^$a " <<<"$out" || return 1; done
}
t_bench_prints_one_line_per_accelerator_with_equal_hits() {
    out=$("$RTLAB" bench --accel all --seconds 0 "$SRC/experiments/scenes/demo.json") || return 1
    re='^bench scene=demo accel=[a-z-]+ threads=[0-9]+ cull=primary tri_test=mt instances=shared levels=auto simd=[a-z0-9]+ prims=1039 build_ms=[0-9.]+ primary_mrays=[0-9.]+ shadow_mrays=[0-9.]+ hits=[0-9]+ checksum=[0-9]+ occluded=[0-9]+$'
    [ "$(grep -cE "$re" <<<"$out")" -ge 4 ] || { echo "$out"; return 1; }
    # Exact structures agree on every hit: one distinct hits/checksum pair.
    [ "$(grep -v accel=embree <<<"$out" | grep -o 'hits=.*' | sort -u | wc -l)" -eq 1 ]
}
t_bench_packets_find_what_single_rays_find() {
    # Camera rays in 4x2 and 4x4 blocks, shadow rays 8 and 16 at a time:
    # each structure finds the hits, checksum and occluded count it finds
    # one ray at a time, still and moving (demo_sampled), at 2 samples.
    # (Structures may differ from each other here: levels 1 bakes the
    # instances, and a baked triangle rounds differently.)
    for d in demo demo_sampled; do
        one=$("$RTLAB" bench --accel all --spp 2 --seconds 0 "$SRC/experiments/scenes/$d.json" |
              sed 's/.* accel=\([a-z-]*\) .* hits=/\1 /') || return 1
        for w in 8 16; do
            out=$("$RTLAB" bench --accel all --spp 2 --packet $w --seconds 0 "$SRC/experiments/scenes/$d.json") || return 1
            [ "$(grep -c " packet=$w " <<<"$out")" -ge 4 ] || { echo "$out"; return 1; }
            [ "$(sed 's/.* accel=\([a-z-]*\) .* hits=/\1 /' <<<"$out")" = "$one" ] || { echo "$one"; echo "$out"; return 1; }
        done
    done
    ! "$RTLAB" bench --packet 4 "$SRC/experiments/scenes/demo.json" 2>/dev/null
}
t_wavefront_renders_the_recursive_paths_image() {
    # Still, moving, sampled, instanced (moving instances under a
    # transform): byte for byte here (a sample's terms summed in another
    # order may round apart; these scenes' do not), on structures with
    # packet queries and on one without (which renders the recursive way
    # under either).
    /usr/bin/python3 "$SRC/experiments/generate.py" instances --triangles 300 --copies 20 --motion 1 --spp 2 \
        -o "$WORK/pinst" >/dev/null || return 1
    for d in "$SRC/experiments/scenes/demo.json" "$SRC/experiments/scenes/demo_sampled.json" "$WORK"/pinst/*.json; do
        for a in bvh-wide bvh-wide-q bvh-sah; do
            rm -rf "$WORK/rr" "$WORK/rp"
            "$RTLAB" --quiet --accel $a --spp 2 --render recursive -o "$WORK/rr" "$d" &&
            "$RTLAB" --quiet --accel $a --spp 2 --render wavefront -o "$WORK/rp" "$d" || return 1
            for f in "$WORK"/rr/*.png; do cmp "$f" "$WORK/rp/$(basename "$f")" || return 1; done
        done
    done
    # Several shadow segments per hit (light samples), origins off the
    # bug's epsilon, the time-per-ray bug (rendered the recursive way), a
    # stage without shadows, and a depth cap.
    d="$SRC/experiments/scenes/demo_sampled.json"
    for extra in "--light-samples 3" "--bug no-shadow-epsilon" "--bug time-per-ray" "--stage specular" \
                 "--max-depth 1"; do
        rm -rf "$WORK/rr" "$WORK/rp"
        # shellcheck disable=SC2086
        "$RTLAB" --quiet --accel bvh-wide --spp 2 $extra --render recursive -o "$WORK/rr" "$d" &&
        "$RTLAB" --quiet --accel bvh-wide --spp 2 $extra --render wavefront -o "$WORK/rp" "$d" &&
        cmp "$WORK/rr/demo_sampled.png" "$WORK/rp/demo_sampled.png" || return 1
    done
    # The same rays of every kind, counted (box tests differ: a packet's
    # frustum test counts 8).
    r=$("$RTLAB" --stats --accel bvh-wide --spp 2 --render recursive -o "$WORK/rr" "$d" 2>&1 | grep -E '^ +rays ') &&
    p=$("$RTLAB" --stats --accel bvh-wide --spp 2 --render wavefront -o "$WORK/rp" "$d" 2>&1 | grep -E '^ +rays ') &&
    [ "$(wc -l <<<"$r")" -eq 5 ] && [ "$r" = "$p" ] || { echo "$r"; echo "$p"; return 1; }
    ! "$RTLAB" --render packets "$SRC/experiments/scenes/demo.json" 2>/dev/null
}
t_sampling_flags_are_settings_and_a_seed_decides_the_image() {
    "$RTLAB" --quiet -o "$WORK/s1" "$SRC/experiments/scenes/demo_sampled.json" &&
    "$RTLAB" --quiet -t 1 -o "$WORK/s2" "$SRC/experiments/scenes/demo_sampled.json" &&
    "$RTLAB" --quiet --seed 9 -o "$WORK/s3" "$SRC/experiments/scenes/demo_sampled.json" &&
    cmp -s "$WORK/s1/demo_sampled.png" "$WORK/s2/demo_sampled.png" &&
    ! cmp -s "$WORK/s1/demo_sampled.png" "$WORK/s3/demo_sampled.png" &&
    ! "$RTLAB" --spp 0 "$SRC/experiments/scenes/demo_sampled.json" 2>"$WORK/spp.err" &&
    [ "$(wc -l <"$WORK/spp.err")" -eq 1 ] && grep -q "spp: '0' is not 'scene' or 1..1048576" "$WORK/spp.err" &&
    ! "$RTLAB" --motion blur "$SRC/experiments/scenes/demo_sampled.json" 2>/dev/null
}
t_list_samplers_names_four() {
    out=$("$RTLAB" --list-samplers) && for n in stratified independent halton sobol; do grep -q "^$n " <<<"$out" || return 1; done &&
    ! "$RTLAB" --sampler blue-noise "$SRC/experiments/scenes/demo_sampled.json" 2>/dev/null
}
t_adaptive_sampling_changes_the_image_the_same_on_any_thread_count() {
    local d="$SRC/experiments/scenes/demo_sampled.json"
    "$RTLAB" --quiet --spp 64 -o "$WORK/ad0" "$d" &&
    "$RTLAB" --quiet --spp 64 --adaptive 2 -o "$WORK/ad1" "$d" &&
    "$RTLAB" --quiet --spp 64 --adaptive 2 -t 1 -o "$WORK/ad2" "$d" &&
    ! cmp -s "$WORK/ad0/demo_sampled.png" "$WORK/ad1/demo_sampled.png" &&
    cmp -s "$WORK/ad1/demo_sampled.png" "$WORK/ad2/demo_sampled.png" &&
    ! "$RTLAB" --adaptive -1 "$d" 2>"$WORK/ad.err" && [ "$(wc -l <"$WORK/ad.err")" -eq 1 ] &&
    grep -q "adaptive: '-1' is not" "$WORK/ad.err"
}
t_stats_show_samples_per_pixel() {
    out=$("$RTLAB" --stats --spp 64 --adaptive 2 -o "$WORK/ad3" "$SRC/experiments/scenes/demo_sampled.json") &&
    grep -qE 'samples per pixel min +16$' <<<"$out" && grep -qE 'samples per pixel max +64$' <<<"$out" &&
    mean=$(awk '/samples per pixel mean/ {print $NF}' <<<"$out") && awk -v m="$mean" 'BEGIN {exit !(m > 16 && m < 64)}'
}
t_heatmap_spp_maps_the_samples_each_pixel_took() {
    out=$("$RTLAB" --heatmap spp --spp 64 --adaptive 2 -o "$WORK/ad4" "$SRC/experiments/scenes/demo_sampled.json") &&
    [ -s "$WORK/ad4/demo_sampled-heatmap-spp.png" ] && grep -q 'samples per pixel, colour bar 0..64' <<<"$out" &&
    ! "$RTLAB" --heatmap spp -o "$WORK/ad4" "$SRC/experiments/scenes/demo.json" 2>"$WORK/hs.err" &&
    grep -q 'one sample a pixel' "$WORK/hs.err"
}
t_exr_of_a_sampled_render_has_samples_and_variance_channels() {
    "$RTLAB" --quiet --exr --spp 8 -o "$WORK/ad5" "$SRC/experiments/scenes/demo_sampled.json" &&
    head -c 2000 "$WORK/ad5/demo_sampled.exr" | grep -qa 'variance.R' &&
    head -c 2000 "$WORK/ad5/demo_sampled.exr" | grep -qa 'samples' &&
    "$RTLAB" --quiet --exr -o "$WORK/ad6" "$SRC/experiments/scenes/demo.json" &&
    ! head -c 2000 "$WORK/ad6/demo.exr" | grep -qa 'variance'
}
t_light_samples_change_the_image() {
    local d="$SRC/experiments/scenes/demo_sampled.json"
    "$RTLAB" --quiet -o "$WORK/ls1" "$d" && "$RTLAB" --quiet --light-samples 1 -o "$WORK/ls2" "$d" &&
    "$RTLAB" --quiet --light-samples 4 -o "$WORK/ls3" "$d" &&
    cmp -s "$WORK/ls1/demo_sampled.png" "$WORK/ls2/demo_sampled.png" &&
    ! cmp -s "$WORK/ls1/demo_sampled.png" "$WORK/ls3/demo_sampled.png" &&
    ! "$RTLAB" --light-samples 0 "$d" 2>/dev/null
}
t_bench_has_a_sampled_case() {
    "$RTLAB" bench --accel bvh-sah --spp 4 --seconds 0 "$SRC/experiments/scenes/demo_sampled.json" |
        grep -qE ' spp=4 build_ms=[0-9.]+ primary_mrays=[0-9.]+ shadow_mrays=[0-9.]+ hits=[0-9]+ '
}
t_bench_rejects_unknown_accel() { ! "$RTLAB" bench --accel octree "$SRC/experiments/scenes/demo.json" 2>/dev/null; }
t_stats_are_printed_grouped() {
    out=$("$RTLAB" --stats --accel bvh-sah -o "$WORK/o6" "$SRC/experiments/scenes/demo.json") &&
    grep -q 'Statistics (bvh-sah, cull primary)' <<<"$out" && grep -q 'sah cost' <<<"$out" &&
    grep -qE 'rays primary +172800' <<<"$out"
}
t_auto_says_what_it_chose() {
    "$RTLAB" --accel auto -o "$WORK/o7" "$SRC/experiments/scenes/demo.json" 2>&1 >/dev/null |
        grep -qE 'auto chose bvh-(wide|sah): 1038 bounded primitives'
}
t_culling_option_is_validated() { ! "$RTLAB" --cull backwards "$SRC/experiments/scenes/demo.json" 2>/dev/null; }
t_robustness_options_are_validated_in_one_line() {
    ! "$RTLAB" --tri-test exact "$SRC/experiments/scenes/demo.json" 2>"$WORK/tt.err" &&
    [ "$(wc -l <"$WORK/tt.err")" -eq 1 ] && grep -q 'mt, watertight' "$WORK/tt.err" &&
    ! "$RTLAB" --offset huge "$SRC/experiments/scenes/demo.json" 2>/dev/null
}
t_watertight_scaled_render_writes_the_image() {
    "$RTLAB" --quiet --tri-test watertight --offset scaled -o "$WORK/o6" "$SRC/experiments/scenes/demo_small.json" &&
    [ -s "$WORK/o6/demo_small.png" ]
}
t_allow_unsupported_renders_with_a_warning_even_when_quiet() {
    "$RTLAB" --quiet --allow-unsupported -o "$WORK/o10" "$SRC/tests/bad/unsupported_left_handed.json" 2>"$WORK/au.err" &&
    [ -s "$WORK/o10/bad.png" ] && [ "$(wc -l <"$WORK/au.err")" -eq 1 ] &&
    grep -q "warning: .*Scene.Cameras.Camera.Handedness: not supported: a left-handed camera.*; rendered without it" "$WORK/au.err"
}
t_instances_flatten_renders_and_a_bad_mode_is_one_line() {
    "$RTLAB" --quiet --instances flatten -o "$WORK/o11" "$SRC/experiments/scenes/demo_small.json" &&
    [ -s "$WORK/o11/demo_small.png" ] &&
    ! "$RTLAB" --instances copy "$SRC/experiments/scenes/demo_small.json" 2>"$WORK/in.err" &&
    [ "$(wc -l <"$WORK/in.err")" -eq 1 ] && grep -q 'shared, flatten' "$WORK/in.err"
}
t_stats_show_the_geometry() {
    "$RTLAB" --stats -o "$WORK/o12" "$SRC/experiments/scenes/demo_small.json" | grep -A3 '^  Geometry' |
        grep -qE 'stored triangles +[0-9]+'
}
t_no_scene_is_usage_error() { ! "$RTLAB" 2>/dev/null && "$RTLAB" 2>&1 | grep -q usage; }
t_unknown_accel_lists_valid() {
    out=$("$RTLAB" --accel kd-tree "$SRC/experiments/scenes/demo.json" 2>&1); rc=$?
    [ $rc -eq 1 ] && grep -q "unknown accelerator 'kd-tree' (valid: naive" <<<"$out"
}
t_bad_thread_count() { ! "$RTLAB" -t many "$SRC/experiments/scenes/demo.json" 2>/dev/null; }
t_several_scenes_render_in_one_run_as_each_alone() {
    /usr/bin/python3 "$SRC/experiments/generate.py" orbit --frames 3 --triangles 500 -o "$WORK/orbit" >/dev/null || return 1
    mkdir -p "$WORK/o_seq" "$WORK/o_one"
    out=$("$RTLAB" --accel bvh-sah -o "$WORK/o_seq" "$WORK"/orbit/orbit-*-f000*.json) || return 1
    grep -q "^3 of 3 scenes in .*reused for 2, saving" <<<"$out" || { echo "$out"; return 1; }
    [ "$(grep -c 'parse [0-9.]* ms, geometry and structure reused, render' <<<"$out")" -eq 2 ] || return 1
    for f in "$WORK"/orbit/orbit-*-f000*.json; do "$RTLAB" --quiet --accel bvh-sah -o "$WORK/o_one" "$f" || return 1; done
    for p in "$WORK"/o_one/*.png; do cmp -s "$p" "$WORK/o_seq/$(basename "$p")" || return 1; done
}
# Each frame reads a new moving mesh; under make test-sanitize,
# LeakSanitizer fails the run on anything left unfreed at its end. A frame
# that writes an earlier frame's image again is warned of by name.
t_a_deforming_sequence_renders_each_frame_and_warns_of_a_repeated_image() {
    /usr/bin/python3 "$SRC/experiments/generate.py" deform --frames 3 --triangles 900 -o "$WORK/deform" >/dev/null || return 1
    set -- "$WORK"/deform/deform-*-f000*.json
    out=$("$RTLAB" --accel bvh-sah -o "$WORK/o_deform" "$@" "$1" 2>&1) || { echo "$out"; return 1; }
    grep -q "^4 of 4 scenes in .*reused for 0," <<<"$out" || { echo "$out"; return 1; }
    [ "$(grep -c "writes this image again, over an earlier scene's" <<<"$out")" -eq 1 ] || { echo "$out"; return 1; }
    [ "$(ls "$WORK/o_deform" | wc -l)" -eq 3 ]
}

# The policies of --rebuild on a static mesh and a mesh whose vertices
# move: changed rebuilds the moving one only, refit refits it where its
# triangle count stays (and rebuilds it where it does not), full rebuilds
# all; every frame is the image it is alone, byte for byte.
policy_frames() { # folder of frames, policy, accel: the per-frame lines
    "$RTLAB" --accel "$3" --rebuild "$2" -o "$WORK/o_$2_$3_$(basename "$1")" "$1"/*.json 2>&1
}
frames_as_alone() { # folder of frames, policy, accel
    mkdir -p "$WORK/o_alone_$3_$(basename "$1")"
    for f in "$1"/*.json; do "$RTLAB" --quiet --accel "$3" -o "$WORK/o_alone_$3_$(basename "$1")" "$f" || return 1; done
    for p in "$WORK/o_alone_$3_$(basename "$1")"/*.png; do
        cmp -s "$p" "$WORK/o_$2_$3_$(basename "$1")/$(basename "$p")" || { echo "$2 $3: $(basename "$p") differs"; return 1; }
    done
}
t_rebuild_changed_builds_only_the_moving_mesh_and_refit_refits_it() {
    /usr/bin/python3 "$SRC/experiments/generate.py" deform --frames 3 --triangles 900 -o "$WORK/moving" >/dev/null || return 1
    for a in bvh-sah bvh-wide; do
        out=$(policy_frames "$WORK/moving" changed $a) || { echo "$out"; return 1; }
        [ "$(grep -c 'mesh trees: 1 kept, 1 rebuilt, 0 refitted' <<<"$out")" -eq 2 ] || { echo "$out"; return 1; }
        grep -q "mesh trees kept 2, rebuilt 4, refitted 0, saving" <<<"$out" || { echo "$out"; return 1; }
        out=$(policy_frames "$WORK/moving" refit $a) || { echo "$out"; return 1; }
        [ "$(grep -c 'mesh trees: 1 kept, 0 rebuilt, 1 refitted' <<<"$out")" -eq 2 ] || { echo "$out"; return 1; }
        out=$(policy_frames "$WORK/moving" full $a) || { echo "$out"; return 1; }
        ! grep -q "mesh trees" <<<"$out" || { echo "$out"; return 1; }
        for p in changed refit full; do frames_as_alone "$WORK/moving" $p $a || return 1; done
    done
}
t_rebuild_refit_rebuilds_a_mesh_whose_triangle_count_changes() {
    /usr/bin/python3 "$SRC/experiments/generate.py" deform --vary-count --frames 3 --triangles 900 -o "$WORK/varying" >/dev/null || return 1
    out=$(policy_frames "$WORK/varying" refit bvh-sah) || { echo "$out"; return 1; }
    [ "$(grep -c 'mesh trees: 1 kept, 1 rebuilt, 0 refitted' <<<"$out")" -eq 2 ] || { echo "$out"; return 1; }
    frames_as_alone "$WORK/varying" refit bvh-sah
}
# One deforming mesh alone: in a sequence it still gets a tree of its own
# (two levels), so that refit has a tree to keep.
t_rebuild_refit_refits_a_lone_deforming_mesh() {
    /usr/bin/python3 "$SRC/experiments/generate.py" deform --frames 3 --triangles 900 -o "$WORK/lone" >/dev/null || return 1
    /usr/bin/python3 - "$WORK"/lone/*.json <<'PY' || return 1
import json, sys
for p in sys.argv[1:]:
    s = json.load(open(p))
    s["Scene"]["Objects"]["Mesh"] = s["Scene"]["Objects"]["Mesh"][1:]  # the moving mesh alone
    json.dump(s, open(p, "w"))
PY
    out=$(policy_frames "$WORK/lone" refit bvh-sah) || { echo "$out"; return 1; }
    [ "$(grep -c 'mesh trees: 0 kept, 0 rebuilt, 1 refitted' <<<"$out")" -eq 2 ] || { echo "$out"; return 1; }
    frames_as_alone "$WORK/lone" refit bvh-sah
}
t_rebuild_of_a_structure_without_mesh_trees_says_it_builds_whole() {
    [ -d "$WORK/moving" ] || /usr/bin/python3 "$SRC/experiments/generate.py" deform --frames 3 --triangles 900 -o "$WORK/moving" >/dev/null || return 1
    out=$(policy_frames "$WORK/moving" refit grid) || { echo "$out"; return 1; }
    [ "$(grep -c 'grid keeps no mesh trees from frame to frame: built whole' <<<"$out")" -eq 1 ] || { echo "$out"; return 1; }
    frames_as_alone "$WORK/moving" refit grid
}

t_auto_in_a_sequence_weighs_every_frame_and_says_so_once() {
    [ -d "$WORK/orbit" ] || /usr/bin/python3 "$SRC/experiments/generate.py" orbit --frames 3 --triangles 500 -o "$WORK/orbit" >/dev/null || return 1
    out=$("$RTLAB" -o "$WORK/o_auto" "$WORK"/orbit/orbit-*-f000*.json 2>&1) || return 1
    # 320x240 pixels, one light: 153,600 rays a frame, three frames.
    [ "$(grep -c 'auto chose' <<<"$out")" -eq 1 ] && grep -q 'for about 460800 rays' <<<"$out" || { echo "$out"; return 1; }
}

# Frames numbered without padding: a folder sorts them as numbers.
t_a_folder_renders_its_scenes_in_natural_order() {
    mkdir -p "$WORK/anim" && cp "$SRC/experiments/scenes/torus.ply" "$WORK/anim/" || return 1
    for i in 1 2 9 10; do
        sed "s/demo_small.png/frame$i.png/" "$SRC/experiments/scenes/demo_small.json" >"$WORK/anim/frame$i.json" || return 1
    done
    out=$("$RTLAB" -o "$WORK/o_anim" "$WORK/anim/") || return 1
    [ "$(grep -o 'frame[0-9]*\.png' <<<"$out" | tr '\n' ' ')" = "frame1.png frame2.png frame9.png frame10.png " ] ||
        { echo "$out"; return 1; }
}
t_a_folder_without_scenes_is_refused_by_name() {
    mkdir -p "$WORK/nothing_here"
    out=$("$RTLAB" -o "$WORK/o_none" "$WORK/nothing_here" 2>&1); rc=$?
    [ $rc -eq 1 ] && grep -q "nothing_here: no .json scene in this folder" <<<"$out"
}
t_a_sequence_that_writes_one_image_twice_says_so() {
    out=$("$RTLAB" -o "$WORK/o_twice" "$SRC/experiments/scenes/demo_small.json" "$SRC/experiments/scenes/demo_small.json" 2>&1) || return 1
    grep -q "warning: .*demo_small.png: .*demo_small.json writes this image again" <<<"$out"
}

# Two lights whose sum passes a float's range: their samples come out
# infinite. No image unless asked for, and then a warning, even quiet.
t_a_render_with_nan_or_infinite_samples_writes_no_image_unless_allowed() {
    out=$("$RTLAB" --accel bvh-sah -o "$WORK/o_nan" "$SRC/experiments/scenes/overflow_lights.json" 2>&1); rc=$?
    [ $rc -eq 1 ] && grep -q "overflow_lights.png: [0-9]* samples came out NaN or infinite; no image written" <<<"$out" &&
        [ ! -e "$WORK/o_nan/overflow_lights.png" ] || { echo "$out"; return 1; }
    out=$("$RTLAB" --quiet --allow-unsupported --accel bvh-sah -o "$WORK/o_nan" "$SRC/experiments/scenes/overflow_lights.json" 2>&1) || return 1
    grep -q "warning: .*overflow_lights.png: [0-9]* samples came out NaN or infinite (taken as black)" <<<"$out" &&
        [ -s "$WORK/o_nan/overflow_lights.png" ]
}

# The PNG's size sits in its IHDR chunk: bytes 16..23, width then height.
t_a_preview_scale_writes_the_cameras_size() {
    "$RTLAB" --quiet --scale 0.5 --max-depth 1 --fast-math on -o "$WORK/o_preview" "$SRC/experiments/scenes/demo_small.json" || return 1
    [ "$(od -An -tx1 -j16 -N8 "$WORK/o_preview/demo_small.png" | tr -d ' \n')" = "0000006000000048" ]  # 96 x 72
}
t_a_bad_scale_is_refused_by_name() {
    out=$("$RTLAB" --scale 3 "$SRC/experiments/scenes/demo_small.json" 2>&1); rc=$?
    [ $rc -eq 1 ] && grep -q "scale: '3' is not a resolution scale (0.01..1)" <<<"$out"
}

t_a_bad_scene_in_a_sequence_stops_it_by_name() {
    echo '{' >"$WORK/broken.json"
    out=$("$RTLAB" -o "$WORK/o_bad" "$SRC/experiments/scenes/demo_small.json" "$WORK/broken.json" 2>&1); rc=$?
    [ $rc -eq 1 ] && grep -q "broken.json" <<<"$out"
}

t_bench_takes_one_scene() {
    out=$("$RTLAB" bench --seconds 0 "$SRC/experiments/scenes/demo_small.json" "$SRC/experiments/scenes/demo_small.json" 2>&1); rc=$?
    [ $rc -eq 1 ] && grep -q "^usage: rtlab" <<<"$out"
}

t_video_without_ffmpeg_is_refused_before_rendering() {
    mkdir -p "$WORK/o_novideo"
    out=$(PATH=/nonexistent "$RTLAB" --video "$WORK/v.mp4" -o "$WORK/o_novideo" "$SRC/experiments/scenes/demo_small.json" 2>&1); rc=$?
    [ $rc -eq 1 ] && grep -q "ffmpeg is not installed.*nothing was rendered" <<<"$out" && [ -z "$(ls -A "$WORK/o_novideo")" ]
}

t_video_must_be_mp4_or_gif() {
    out=$("$RTLAB" --video "$WORK/v.avi" -o "$WORK/o_avi" "$SRC/experiments/scenes/demo_small.json" 2>&1); rc=$?
    [ $rc -eq 1 ] && grep -q "not an .mp4 or .gif file" <<<"$out"
}

# Reads the video back with ffprobe where Debian's ffmpeg is installed.
t_video_of_a_sequence_is_playable() {
    if ! command -v ffprobe >/dev/null; then echo "ffprobe not installed (Debian: apt install ffmpeg)"; return 77; fi
    /usr/bin/python3 "$SRC/experiments/generate.py" orbit --frames 3 --triangles 500 -o "$WORK/vorbit" >/dev/null || return 1
    "$RTLAB" --quiet --fps 12 --video "$WORK/orbit.mp4" -o "$WORK/o_vid" "$WORK"/vorbit/orbit-*-f000*.json || return 1
    info=$(ffprobe -v error -count_frames -show_entries stream=codec_name,nb_read_frames,r_frame_rate -of default=nw=1 "$WORK/orbit.mp4")
    grep -q "codec_name=h264" <<<"$info" && grep -q "nb_read_frames=3" <<<"$info" && grep -q "r_frame_rate=12/1" <<<"$info" &&
        [ "$(ls "$WORK/o_vid" | wc -l)" -eq 3 ] || { echo "$info"; return 1; }
}

t_bad_sbvh_budget_names_its_range() {
    out=$("$RTLAB" --accel bvh-sbvh --sbvh-budget 9 -o "$WORK/o_sbvh" "$SRC/experiments/scenes/demo.json" 2>&1); rc=$?
    [ $rc -eq 1 ] && grep -q "sbvh-budget: '9' is not a share of extra references (0.01..4)" <<<"$out"
}

t_kd_costs_are_flags() {
    mkdir -p "$WORK/o_kd"
    "$RTLAB" --accel kdtree --kd-traverse-cost 2 --kd-isect-cost 40 -o "$WORK/o_kd" "$SRC/experiments/scenes/demo_small.json" >/dev/null 2>&1 &&
        [ -s "$WORK/o_kd/demo_small.png" ]
}

t_bad_grid_lambda_names_its_range() {
    out=$("$RTLAB" --accel grid --grid-lambda 0 -o "$WORK/o_grid" "$SRC/experiments/scenes/demo.json" 2>&1); rc=$?
    [ $rc -eq 1 ] && grep -q "grid-lambda: '0' is not a cell density (0.01..1000)" <<<"$out"
}

t_renders_into_output_folder() {
    out=$("$RTLAB" -o "$WORK/o1" "$SRC/tests/bad/../../experiments/scenes/demo.json") &&
    [ -s "$WORK/o1/demo.png" ] && grep -q 'render .* ms, write' <<<"$out"
}
t_an_exr_image_name_writes_each_tone_map_beside_it_and_a_png_the_first() {
    "$RTLAB" --quiet -o "$WORK/tm" "$SRC/experiments/scenes/hdr/lights.json" &&
    for f in lights.exr lights_phot.png lights_film.png lights_aces.png; do [ -s "$WORK/tm/$f" ] || return 1; done &&
    "$RTLAB" --quiet --tonemap aces -o "$WORK/tm2" "$SRC/experiments/scenes/hdr/lights.json" &&
    [ "$(ls "$WORK/tm2")" = "$(printf 'lights.exr\nlights_aces.png')" ] &&
    "$RTLAB" --quiet --tonemap none -o "$WORK/tm3" "$SRC/experiments/scenes/hdr/lights.json" &&
    [ "$(ls "$WORK/tm3")" = lights.exr ] &&
    ! "$RTLAB" --quiet --tonemap drago -o "$WORK/tm4" "$SRC/experiments/scenes/hdr/lights.json" 2>"$WORK/tm4.err" &&
    [ "$(wc -l <"$WORK/tm4.err")" -eq 1 ] && grep -q "tonemap: 'drago' is not" "$WORK/tm4.err"
}
t_exr_output() {
    "$RTLAB" --quiet --exr -o "$WORK/o2" "$SRC/experiments/scenes/demo.json" &&
    [ "$(head -c 4 "$WORK/o2/demo.exr" | od -An -tx1 | tr -d ' ')" = 762f3101 ]
}
t_unknown_camera() { ! "$RTLAB" --camera 42 -o "$WORK/o3" "$SRC/experiments/scenes/demo.json" 2>/dev/null && [ ! -e "$WORK/o3/demo.png" ]; }
t_image_name_cannot_escape_output_folder() {
    mkdir -p "$WORK/o4/inner"
    sed 's#"demo.png"#"../../escaped.png"#' "$SRC/experiments/scenes/demo.json" >"$WORK/escape.json"
    cp "$SRC/experiments/scenes/torus.ply" "$WORK/"
    "$RTLAB" --quiet -o "$WORK/o4/inner" "$WORK/escape.json" && [ -s "$WORK/o4/inner/escaped.png" ] &&
    [ ! -e "$WORK/escaped.png" ] && [ ! -e "$WORK/o4/escaped.png" ]
}

# Every file of the bad corpus: exit 1, one line on stderr naming the file
# and what is wrong, and no image.
t_bad_corpus() {
    local ok=0 n=0
    while IFS=$'\t' read -r file expect; do
        case $file in '#'*|'') continue ;; esac
        n=$((n + 1))
        out="$WORK/bad-$n"; mkdir -p "$out"
        err=$("$RTLAB" -o "$out" "$SRC/tests/bad/$file" 2>&1 >/dev/null); rc=$?
        lines=$(printf '%s\n' "$err" | wc -l)
        if [ $rc -eq 1 ] && [ "$lines" -eq 1 ] && grep -qF "$SRC/tests/bad/$file: " <<<"$err" &&
           grep -qF -- "$expect" <<<"$err" && [ -z "$(ls -A "$out")" ]; then
            ok=$((ok + 1))
        else
            echo "$file: exit $rc, $lines line(s): $err (wanted: $expect)"
        fi
    done <"$SRC/tests/bad/expected.tsv"
    echo "$ok of $n bad inputs rejected as specified"
    [ $ok -eq $n ] && [ $n -gt 10 ]
}

# On a terminal a render over a second shows a bar with an ETA on stderr
# (script(1) gives rtlab a terminal); the bar is gone when the line prints.
t_progress_bar_on_a_terminal() {
    command -v script >/dev/null || return 0
    script -q -c "'$RTLAB' --accel naive -t 1 -o '$WORK/o8' '$SRC/experiments/scenes/demo.json'" /dev/null \
        >"$WORK/tty.log" </dev/null || return 1
    grep -q 'ETA' "$WORK/tty.log" && grep -q 'render .* ms' "$WORK/tty.log"
}
t_no_progress_bar_when_not_a_terminal() {
    ! "$RTLAB" --accel naive -t 1 -o "$WORK/o9" "$SRC/experiments/scenes/demo_small.json" 2>&1 | grep -q ETA
}

t_interrupted_render_keeps_existing_image() {
    slow_scene "$WORK/slow.json" || return 1
    mkdir -p "$WORK/o5"; echo old >"$WORK/o5/slow.png"
    "$RTLAB" --quiet --accel naive -t 1 -o "$WORK/o5" "$WORK/slow.json" 2>"$WORK/int.err" & pid=$!
    sleep 1.5; kill -INT $pid; wait $pid; rc=$?
    [ $rc -eq 130 ] && [ "$(cat "$WORK/o5/slow.png")" = old ] && [ "$(ls -A "$WORK/o5")" = slow.png ] &&
    grep -q interrupted "$WORK/int.err"
}

for t in $(declare -F | awk '{print $3}' | grep '^t_'); do check "${t#t_}" "$t"; done
echo "cli: $passed passed, $failed failed"
[ $failed -eq 0 ]
