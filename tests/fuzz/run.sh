#!/bin/sh
# run.sh BUILD SECONDS: a bounded fuzzing run of BUILD/fuzz-ravac. Replays every committed
# regression input (tests/fuzz/regressions/), writes the seed corpus (tests/fuzz/make_seeds.py,
# into BUILD/fuzz-seeds), then fuzzes for SECONDS with the corpus kept in BUILD/fuzz-corpus
# (it grows across runs). Crash inputs land in BUILD/fuzz-crashes (with the inputs slower than
# 10 s, which are kept but do not fail the run). Exit 1 on any crash, leak, OOM or timeout.
set -eu
build=${1:?usage: sh tests/fuzz/run.sh BUILD SECONDS}
seconds=${2:-120}
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=$build/fuzz-ravac
mkdir -p "$build/fuzz-corpus" "$build/fuzz-crashes"
regressions=$(ls "$root/tests/fuzz/regressions" 2>/dev/null | wc -l)
if [ "$regressions" -gt 0 ]; then
    "$bin" -runs=1 "$root"/tests/fuzz/regressions/* >"$build/fuzz-replay.log" 2>&1 ||
        { tail -n 30 "$build/fuzz-replay.log"; echo "fuzz: a regression input fails"; exit 1; }
fi
echo "fuzz: $regressions regression inputs replayed"
python3 "$root/tests/fuzz/make_seeds.py" "$build/fuzz-seeds" "${RAVAC_DATA:-$root/../shared/data}"
status=0
"$bin" -max_total_time="$seconds" -timeout=120 -rss_limit_mb=2048 -max_len=65536 \
    -print_final_stats=1 -artifact_prefix="$build/fuzz-crashes/" \
    "$build/fuzz-corpus" "$build/fuzz-seeds" >"$build/fuzz.log" 2>&1 || status=$?
runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$build/fuzz.log")
# crash-, leak-, oom- and timeout- files are findings; slow-unit- files (over 10 s) are not
crashes=$(ls "$build/fuzz-crashes" | grep -cE '^(crash|leak|oom|timeout)-' || true)
slow=$(ls "$build/fuzz-crashes" | grep -c '^slow-unit-' || true)
echo "fuzz: ${runs:-?} runs in $seconds s, corpus $(ls "$build/fuzz-corpus" | wc -l) inputs, $crashes crash inputs ($slow slow inputs kept)"
if [ "$status" -ne 0 ] || [ "$crashes" -ne 0 ]; then
    grep -E "ERROR|SUMMARY|Test unit written" "$build/fuzz.log" | head -n 20
    exit 1
fi
