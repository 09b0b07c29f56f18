#!/bin/sh
# Runs each libFuzzer target for a bounded time, seeded with tests/bad/,
# rtlab's own scenes and (when present) the course scenes. A crash stops
# the run with the input saved under BUILD/crashes/: add it to tests/bad/
# with its expected error.
#
#   tests/fuzz/run.sh BUILD SECONDS SOURCE [COURSE_SCENES...]
# (meson: ninja -C build-fuzz fuzz, -Dfuzz_seconds=N; make fuzz FUZZ_SECONDS=N)
set -u
build=$1 seconds=$2 src=$3
shift 3
mkdir -p "$build/corpus/scene" "$build/corpus/ply" "$build/crashes"
cp -f "$src"/tests/bad/*.json "$src"/experiments/scenes/*.json "$build/corpus/scene/"
cp -f "$src"/tests/bad/*.ply "$src"/experiments/scenes/*.ply "$build/corpus/ply/"
for course in "$@"; do
    [ -d "$course" ] || continue
    find "$course" -name '*.json' -size -300k -exec cp -f {} "$build/corpus/scene/" \;
    find "$course" -name '*.ply' -size -400k -exec cp -f {} "$build/corpus/ply/" \;
done
for t in scene ply; do
    "$build/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -max_len=65536 -rss_limit_mb=4096 -timeout=10 \
        -artifact_prefix="$build/crashes/$t-" -print_final_stats=1 "$build/corpus/$t" >"$build/fuzz-$t.log" 2>&1
    status=$?
    # What the run reached: executions, coverage (edges, features), and
    # the corpus it keeps under BUILD/corpus/ for the next run.
    echo "fuzz_$t: $(grep -E '^#[0-9]+.*DONE' "$build/fuzz-$t.log" | tail -1);" \
         "$(grep -E '^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)' "$build/fuzz-$t.log" | tr '\n' ' ')" \
         "corpus files: $(ls "$build/corpus/$t" | wc -l); crashes: $(ls "$build/crashes" | grep -c "^$t-")" |
        tee -a "$build/fuzz-summary.txt"
    if [ $status -ne 0 ]; then
        tail -30 "$build/fuzz-$t.log"
        exit 1
    fi
done
