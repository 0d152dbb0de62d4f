#!/usr/bin/env bash
# tests/sil_vehicle/vehicle_test.sh — `rdv-sim run --vehicle` against the in-process run
# (docs/vehicle.md). Modes:
#   same RDV_SIM VEHICLE_CMD SRC TMP SCENARIO:ALGO...  the output folders are byte-identical
#   faults RDV_SIM VEHICLE SRC TMP                      every injected vehicle fault ends the run
#                                                       with vehicle_fault, a clear error, exit 3,
#                                                       in bounded time
set -uo pipefail
mode=$1 sim=$2 vehicle=$3 src=$4 tmp=$5
shift 5
fail=0
rm -rf "$tmp" && mkdir -p "$tmp"

run() {  # run NAME ARGS...: rdv-sim run into $tmp/NAME, stdout+stderr in $tmp/NAME.txt, exit code in rc
  local name=$1
  shift
  "$sim" run --quiet --out "$tmp/$name" "$@" > "$tmp/$name.txt" 2>&1
  rc=$?
}

# same: one scenario:algo pair, in process and through the vehicle program, compared.
same_pair() {
  local item=$1 scenario=${1%%:*} algo=${1##*:} rc
  local name
  name=$(basename "$scenario" .json)_$algo
  local start=$SECONDS
  run "$name.here" --scenario "$src/$scenario" --algo "$algo" --seed 11
  [[ $rc == 0 ]] || { echo "FAIL $name: in-process run exit $rc"; cat "$tmp/$name.here.txt"; return 1; }
  run "$name.wire" --scenario "$src/$scenario" --algo "$algo" --seed 11 --vehicle "$vehicle" --vehicle-timeout 60
  [[ $rc == 0 ]] || { echo "FAIL $name: --vehicle run exit $rc"; tail -3 "$tmp/$name.wire.txt"; return 1; }
  if diff -r "$tmp/$name.here" "$tmp/$name.wire" > "$tmp/$name.diff"; then
    echo "ok   $name: byte-identical ($(ls "$tmp/$name.here" | wc -l) files, $((SECONDS - start)) s)"
  else
    echo "FAIL $name: the output folders differ:"; head -20 "$tmp/$name.diff"; return 1
  fi
}

if [[ $mode == same ]]; then
  (($# > 0)) || { echo "FAIL: no scenario:algo pairs given"; exit 1; }
  pids=()
  for item in "$@"; do  # two pairs at a time (the machine's two cores)
    same_pair "$item" & pids+=($!)
    while (($(jobs -r | wc -l) >= 2)); do sleep 0.2; done
  done
  for p in "${pids[@]}"; do wait "$p" || fail=1; done
  exit $fail
fi

[[ $mode == faults ]] || { echo "usage: vehicle_test.sh same|faults ..." >&2; exit 2; }
[[ -x $vehicle ]] || { echo "FAIL: $vehicle is not built" >&2; exit 1; }
args=(--scenario "$src/scenarios/scenario1.json" --algo de --seed 11 --vehicle-timeout 0.5)
expect() {  # expect NAME FLAGS WANTED_ERROR_TEXT [no-summary]
  local name=$1 flags=$2 want=$3 no_summary=${4:-}
  local t0=$SECONDS
  run "$name" "${args[@]}" --vehicle "$vehicle $flags"
  local took=$((SECONDS - t0))
  local ok=1
  [[ $rc == 3 ]] || { echo "FAIL $name: exit $rc, expected 3"; ok=0; }
  grep -q "rdv-sim: vehicle fault during .*$want" "$tmp/$name.txt" ||
    { echo "FAIL $name: no error saying '$want':"; cat "$tmp/$name.txt"; ok=0; }
  if [[ -z $no_summary ]]; then
    grep -q '"outcome": "vehicle_fault"' "$tmp/$name/summary.json" 2>/dev/null ||
      { echo "FAIL $name: summary.json has no vehicle_fault outcome"; ok=0; }
    grep -q '"type":"vehicle_fault"' "$tmp/$name/events.jsonl" 2>/dev/null ||
      { echo "FAIL $name: the log has no vehicle_fault event (not flushed?)"; ok=0; }
    grep -q 'init complete' "$tmp/$name/log.txt" ||
      { echo "FAIL $name: log.txt lacks the vehicle's lines"; ok=0; }
  fi
  ((took <= 20)) || { echo "FAIL $name: took $took s"; ok=0; }
  ((ok)) && echo "ok   $name: exit 3 in $took s: $(grep 'vehicle fault' "$tmp/$name.txt")"
  ((ok)) || fail=1
}
expect dies "--die-at 100" "frame 100 (t = 5.00 s): the vehicle process exited with status 9"
expect hangs "--hang-at 100" "frame 100 (t = 5.00 s): no answer within 0.5 s (the vehicle hangs)"
expect malformed "--garbage-at 100" "frame 100 (t = 5.00 s): malformed message: bad header magic"
expect oversized "--oversize-at 100" "oversized message: a frame_reply of 2147483647 bytes announced, the limit is"
expect corrupt "--corrupt-at 100" "frame 100 (t = 5.00 s): malformed frame_reply: corrupt"
expect version "--protocol-version 3" \
  "the handshake: protocol version mismatch: the simulator speaks version 2, the vehicle version 3" no-summary
expect bad_command "-x; exit 5" "the handshake: the vehicle process exited with status" no-summary
# Security (docs/security.md, "The vehicle program's key"): fail closed without a key, a loud
# development flag, and a bad key file refused saying why.
args=(--scenario "$src/tests/sil_vehicle/data/unkeyed.json" --algo de --seed 11 --vehicle-timeout 0.5)
expect no_key "" "the mission start: the vehicle refused: no link key: give --key-file PATH" no-summary
expect insecure_flag "--insecure-no-key --die-at 40" "frame 40 (t = 2.00 s): the vehicle process exited with status 9"
grep -q "rdv-vehicle: INSECURE: --insecure-no-key" "$tmp/insecure_flag.txt" ||
  { echo "FAIL insecure_flag: no INSECURE warning"; fail=1; }
expect key_file "--key-file $src/scenarios/keys/dev-link.key --die-at 40" "frame 40 (t = 2.00 s): the vehicle process exited with status 9"
expect bad_key_file "--key-file $src/tests/sil_vehicle/data/short.key" "the handshake: the vehicle process exited with status 2" no-summary
grep -q "short.key: 30 characters: a key is exactly 32 hexadecimal digits" "$tmp/bad_key_file.txt" ||
  { echo "FAIL bad_key_file: no error naming the key's length"; cat "$tmp/bad_key_file.txt"; fail=1; }
exit $fail
