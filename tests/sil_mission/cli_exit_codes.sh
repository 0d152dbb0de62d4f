#!/usr/bin/env bash
# tests/sil_mission/cli_exit_codes.sh RDV_SIM SOURCE_DIR TMP — rdv-sim's exit codes (README.md,
# "Exit codes") and `rdv-sim check`: 0 completed whatever the outcome, 1 only with
# --fail-on-unmet, 2 usage or input errors (CLI11's parse errors included, bad seeds, refused
# scenarios). Each case runs in about a second or less.
set -u
sim=$1 src=$2 tmp=$3
mkdir -p "$tmp"
fails=0
# expect CODE TEXT CMD...: CMD exits CODE and its stderr holds TEXT.
expect() {
  local code=$1 text=$2
  shift 2
  "$@" > "$tmp/out.txt" 2> "$tmp/err.txt"
  local rc=$?
  if [[ $rc -ne $code ]] || ! grep -qF -- "$text" "$tmp/err.txt"; then
    echo "FAIL: $* -> exit $rc (want $code), stderr:"; cat "$tmp/err.txt"; fails=$((fails + 1))
  else
    echo "ok: exit $rc: $*"
  fi
}
echo '{"name": "x"}' > "$tmp/minimal.json"
data=$src/tests/sil_mission/data

# check: the resolved scenario on stdout, verdicts on stderr.
expect 0 "minimal.json: ok (x)" "$sim" check --scenario "$tmp/minimal.json"
python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); assert j["name"]=="x" and len(j["rendezvous"]["point"])==3 and j["follower"]["start"]==[1000,2450,30]' "$tmp/out.txt" ||
  { echo "FAIL: check did not print the resolved scenario"; fails=$((fails + 1)); }
expect 2 "request_in_past.json: rendezvous.tr_s: must be > 0 s" "$sim" check --scenario "$data/request_in_past.json"
expect 2 "refused:" "$sim" check --scenario "$tmp/minimal.json" "$data/request_in_past.json"
expect 0 "warning: $data/request_on_land.json: rendezvous.point" "$sim" check --quiet --scenario "$data/request_on_land.json"
expect 0 "ok" "$sim" check --quiet --scenario "$src"/scenarios/*.json "$src"/scenarios/faults/*.json
# run: a refused scenario, bad options and seeds are input errors; an unmet mission is 0 unless asked.
expect 2 "bad scenario: $data/request_in_past.json: rendezvous.tr_s" "$sim" run --quiet --scenario "$data/request_in_past.json" --out "$tmp/r0"
expect 2 "'-1' is not a seed" "$sim" run --quiet --scenario "$tmp/minimal.json" --seed -1 --out "$tmp/r1"
expect 2 "'abc' is not a seed" "$sim" run --quiet --scenario "$tmp/minimal.json" --seed abc --out "$tmp/r1"
expect 2 "--algo" "$sim" run --quiet --scenario "$tmp/minimal.json" --algo xyz --out "$tmp/r1"
expect 2 "" "$sim" run --quiet --scenario "$tmp/minimal.json" --no-such-option
# The task-time model (docs/vehicle.md): an unknown profile or a scale <= 0 is refused by name.
expect 2 "unknown --cpu-profile 'z80' (known: host, a53, m7)" "$sim" run --quiet --scenario "$tmp/minimal.json" --cpu-profile z80 --out "$tmp/r1"
expect 2 "--cpu-scale must be a finite number > 0" "$sim" run --quiet --scenario "$tmp/minimal.json" --cpu-scale 0 --out "$tmp/r1"
expect 2 "" "$sim"
expect 0 "" "$sim" run --quiet --scenario "$data/request_on_land.json" --out "$tmp/land"
grep -q '"outcome": "cancelled"' "$tmp/land/summary.json" || { echo "FAIL: the outcome is not in summary.json"; fails=$((fails + 1)); }
expect 1 "not met (outcome cancelled): exit 1 (--fail-on-unmet)" "$sim" run --quiet --fail-on-unmet --scenario "$data/request_on_land.json" --out "$tmp/land"
# campaign: CLI11's range and the algorithm list are input errors too (CLI11 alone exits 105).
expect 2 "--runs: Value 0 not in range" "$sim" campaign --runs 0 --out "$tmp/c"
expect 2 "unknown algorithm 'xyz'" "$sim" campaign --scenarios "$tmp/minimal.json" --algos xyz --runs 1 --out "$tmp/c"
expect 2 "'-3' is not a seed" "$sim" campaign --base-seed -3 --runs 1 --out "$tmp/c"
expect 2 "rendezvous.tr_s" "$sim" campaign --scenarios "$data/request_in_past.json" --runs 1 --out "$tmp/c2"
[[ ! -e "$tmp/c2/manifest.json" ]] || { echo "FAIL: a refused campaign wrote its directory"; fails=$((fails + 1)); }
echo "$fails failure(s)"
[[ $fails -eq 0 ]]
