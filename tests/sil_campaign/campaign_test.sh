#!/usr/bin/env bash
# tests/sil_campaign/campaign_test.sh RDV_SIM SCENARIO WORKDIR — a small campaign end to end:
# (a) 1 scenario x 2 algorithms x 3 runs with --jobs 2, merged, outputs checked;
# (b) the same campaign as 3 concurrent shards into one directory, and as a fake Slurm array
#     numbered from 0, each merged: aggregates and every summary.json equal (a) byte for byte;
# (c) merge refuses a directory with a missing run or a run recorded twice, naming the run.
# Every command runs under `timeout`, so the test cannot hang.
set -euo pipefail
sim=$1 scenario=$2 work=$3
T=120  # seconds allowed for any one command
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
# The reproducible part of an aggregate file (the timing section is wall-clock).
strip_timing() { sed '/<!-- timing:/,/<!-- \/timing -->/d' "$1"; }
same_campaign() {  # DIR_A DIR_B: aggregates (timing stripped) and every summary.json identical
  cmp "$1/aggregate.csv" "$2/aggregate.csv" || fail "aggregate.csv differs between $1 and $2"
  for f in aggregate.md aggregate.html; do
    cmp <(strip_timing "$1/$f") <(strip_timing "$2/$f") || fail "$f differs between $1 and $2"
  done
  diff -r -q -x timing.json -x shards -x 'timing.csv' -x 'aggregate.*' -x manifest.json "$1" "$2" ||
    fail "per-run files differ between $1 and $2"
  (cd "$1" && find runs -name summary.json | sort) > "$work/list_a"
  (cd "$2" && find runs -name summary.json | sort) > "$work/list_b"
  cmp "$work/list_a" "$work/list_b" || fail "different runs in $1 and $2"
  while read -r f; do cmp "$1/$f" "$2/$f" || fail "$f differs"; done < "$work/list_a"
}
common=(--scenarios "$scenario" --algos de,pso --runs 3 --base-seed 11)

echo "== (a) local campaign, --jobs 2"
timeout $T "$sim" campaign "${common[@]}" --jobs 2 --out "$work/local" > "$work/local.log" 2> "$work/local.err" ||
  { cat "$work/local.log" "$work/local.err"; fail "campaign exited with $?"; }
cat "$work/local.log"
for f in manifest.json aggregate.csv aggregate.md aggregate.html timing.csv shards/shard-1-of-1.json; do
  [[ -s "$work/local/$f" ]] || fail "missing $f"
done
[[ $(find "$work/local/runs" -name summary.json | wc -l) -eq 6 ]] || fail "expected 6 summaries"
[[ $(find "$work/local/runs" -name timing.json | wc -l) -eq 6 ]] || fail "expected 6 timing files"
[[ -z $(find "$work/local" -name '*.tmp.*') ]] || fail "temporary files left behind"
# Default: only summary.json and timing.json per run.
[[ $(find "$work/local/runs/tiny/de/000" -type f | wc -l) -eq 2 ]] || fail "per-run logs kept without --keep-logs"
# Not a TTY: progress as plain lines, at most one per 10 %, no carriage returns.
grep -q 'campaign: 6/6 runs (100%)' "$work/local.err" || fail "no final progress line"
! grep -q $'\r' "$work/local.err" || fail "progress bar drawn on a non-terminal"
[[ $(grep -c '^campaign: ' "$work/local.err") -le 11 ]] || fail "progress spam"
# The aggregate: one row per algorithm, 3 runs each, and the page's figures.
[[ $(wc -l < "$work/local/aggregate.csv") -eq 3 ]] || fail "aggregate.csv should have 2 rows"
awk -F, 'NR > 1 && ($1 != "tiny" || $3 != 3) { exit 1 }' "$work/local/aggregate.csv" || fail "bad aggregate rows"
cut -d, -f2 "$work/local/aggregate.csv" | tail -n +2 | tr '\n' ' ' | grep -qx 'de pso ' || fail "algorithm order"
[[ $(grep -c 'class="fig16"' "$work/local/aggregate.html") -eq 1 ]] || fail "no Fig. 16 chart"
[[ $(grep -c 'class="success"' "$work/local/aggregate.html") -eq 1 ]] || fail "no success chart"
! grep -Eq '<script|src=|href=' "$work/local/aggregate.html" || fail "the page is not self-contained"
# The seeds: the same for both algorithms at a run index (same instance), distinct across runs.
for i in 000 001 002; do
  a=$(grep '"seed"' "$work/local/runs/tiny/de/$i/summary.json")
  b=$(grep '"seed"' "$work/local/runs/tiny/pso/$i/summary.json")
  [[ "$a" == "$b" ]] || fail "run $i: de and pso have different seeds"
done
[[ $(grep -h '"seed"' "$work/local/runs/tiny/de/"*/summary.json | sort -u | wc -l) -eq 3 ]] || fail "run seeds repeat"

# Current use over the transit: a transit happened, the along-track current is within the
# scenario's peak speed (0.5 m/s), and ground distance = water distance + the current's share.
python3 - "$work/local/runs/tiny/de/000/summary.json" <<'PY' || fail "transit current figures out of range"
import json, sys
j = json.load(open(sys.argv[1]))
assert j["transit_s"] > 100, j["transit_s"]
assert abs(j["along_track_current_mps"]) <= 0.5, j["along_track_current_mps"]
assert abs(j["ground_distance_m"] - j["water_distance_m"]) <= 0.5 * j["transit_s"] + 1, j
PY
echo "== (b) 3 concurrent shards into one directory, then merge"
pids=()
for i in 1 2 3; do
  timeout $T "$sim" campaign "${common[@]}" --jobs 1 --shard "$i/3" --out "$work/sharded" --no-progress \
    > "$work/shard$i.log" 2>&1 &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p" || { cat "$work"/shard*.log; fail "a shard failed"; }; done
[[ ! -e "$work/sharded/aggregate.csv" ]] || fail "a shard merged on its own"
timeout $T "$sim" merge "$work/sharded" --quiet || fail "merge of the shards failed"
same_campaign "$work/local" "$work/sharded"

echo "== (b') a fake Slurm array numbered from 0 (SLURM_ARRAY_TASK_MIN=0), one job each"
for id in 0 1 2; do
  SLURM_ARRAY_TASK_ID=$id SLURM_ARRAY_TASK_MIN=0 SLURM_ARRAY_TASK_COUNT=3 SLURM_CPUS_PER_TASK=1 \
    timeout $T "$sim" campaign "${common[@]}" --out "$work/array" --no-progress > "$work/array$id.log" 2>&1 ||
    { cat "$work/array$id.log"; fail "array task $id failed"; }
  grep -q "shard $((id + 1))/3" "$work/array$id.log" || fail "task $id did not run shard $((id + 1))/3"
done
timeout $T "$sim" merge "$work/array" --quiet || fail "merge of the array failed"
same_campaign "$work/local" "$work/array"

echo "== (c) merge refuses missing and twice-written runs"
cp -r "$work/sharded" "$work/broken"
rm "$work/broken/runs/tiny/pso/000/summary.json"
cp "$work/broken/shards/shard-1-of-3.json" "$work/broken/shards/shard-1-of-1.json"  # shard 1 also ran as 1/1
if timeout $T "$sim" merge "$work/broken" > "$work/broken.log" 2>&1; then fail "merge accepted a broken directory"; fi
cat "$work/broken.log"
grep -q 'tiny/pso/000 (global index 1): missing' "$work/broken.log" || fail "missing run not named"
grep -q 'tiny/de/000 (global index 0): written twice, by shard-1-of-1 and shard-1-of-3' "$work/broken.log" ||
  fail "twice-written run not named"
echo "== (d) a different campaign into the same directory is refused"
if timeout $T "$sim" campaign --scenarios "$scenario" --algos de,pso --runs 3 --base-seed 12 --out "$work/local" --no-progress > "$work/other.log" 2>&1; then
  fail "a different campaign was accepted in an existing directory"
fi
grep -q 'holds another campaign' "$work/other.log" || fail "no reason given"
echo "== (e) the watchdog: a run over --run-timeout is killed and recorded as a hang, not lost"
# The run stalls (fault host_stall_s: the process sleeps 60 s of wall time at t = 5 s), so it
# overruns the 1 s timeout on any machine, however fast.
stall="$work/stall.json"
printf '{"base": "%s", "name": "stall", "instance_key": "tiny", "faults": {"host_stall_s": 5, "host_stall_wall_s": 60}}\n' \
  "$(realpath "$scenario")" > "$stall"
timeout $T "$sim" campaign --scenarios "$stall" --algos de --runs 1 --run-timeout 1 --out "$work/hang" --no-progress \
  > "$work/hang.log" 2>&1 || { cat "$work/hang.log"; fail "a campaign with a hung run must still complete and merge"; }
grep -q 'recorded as a hang' "$work/hang.log" || { cat "$work/hang.log"; fail "the hang was not reported"; }
grep -q '"outcome": "hang"' "$work/hang/runs/stall/de/000/summary.json" || fail "no hang summary"
awk -F, 'NR == 2 && $10 != 1 { exit 1 }' "$work/hang/safety.csv" || fail "safety.csv does not count the hang"
grep -q 'hang 1' "$work/hang/aggregate.md" || fail "aggregate.md does not list the hang"
echo "PASS"
