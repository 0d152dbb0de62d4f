#!/bin/bash
# tests/fuzz/long_run.sh — the long fuzz runs of docs/reliability.md ("Long runs"), one target after
# the other, at nice NICE (default 19: idle CPU only), each until it has made RUNS executions
# (default 10 M). libFuzzer's -timeout is wall-clock: TIMEOUT (default 30 s) keeps a scheduling
# stall on a shared machine from being reported as a hang.
# Usage (from the source tree): [NICE=0] [RUNS=N] tests/fuzz/long_run.sh <build dir> <target>...
#   e.g. tests/fuzz/long_run.sh build/fuzz fuzz_frame_decoder fuzz_map_loader
# Two calls with different targets may run side by side (one core each).
# Each target works in <build dir>/long/<target>/ (corpus seeded with a copy of
# tests/fuzz/corpus/<target>/, artifacts/, log with libFuzzer's final stats and /usr/bin/time -v,
# command, start, end, rc). A directory left by an earlier run is replaced.
set -u
SRC=$(cd "$(dirname "$0")/../.." && pwd)/tests/fuzz
BUILD=$(cd "$1" && pwd); shift
RUNS=${RUNS:-10000000}
NICE=${NICE:-19}
TIMEOUT=${TIMEOUT:-30}
L=$BUILD/long; B=$BUILD/tests/fuzz
# The environment of the fuzz test preset (CMakePresets.json).
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0" UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
for t in "$@"; do
  case $t in  # the flags of the smoke test (tests/fuzz/CMakeLists.txt)
    fuzz_frame_decoder) x="-max_len=512";;
    fuzz_hadcp_sonar) x="-max_len=2048";;
    fuzz_scenario_parser) x="-dict=$SRC/scenario.dict";;
    fuzz_map_loader) x="-dict=$SRC/map.dict";;
    *) echo "unknown target $t" >&2; exit 2;;
  esac
  d=$L/$t; rm -rf "$d"; mkdir -p "$d/corpus" "$d/artifacts"; cp "$SRC/corpus/$t"/* "$d/corpus/"
  cmd="nice -n $NICE $B/$t -runs=$RUNS -rss_limit_mb=2048 -timeout=$TIMEOUT -print_final_stats=1 $x -artifact_prefix=$d/artifacts/ $d/corpus"
  echo "$cmd" > "$d/command"; date -u +%FT%TZ > "$d/start"
  ( cd "$d" && /usr/bin/time -v $cmd > "$d/log" 2>&1; echo $? > "$d/rc" )
  date -u +%FT%TZ > "$d/end"
  echo "$t: rc $(cat "$d/rc"), $(grep -a -E 'stat::number_of_executed_units' "$d/log")"
done
