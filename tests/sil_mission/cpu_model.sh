#!/usr/bin/env bash
# tests/sil_mission/cpu_model.sh RDV_SIM SOURCE_DIR TMP — the task-time model (rdv-sim run
# --cpu-scale, sil/run/cpu_model.hpp, docs/vehicle.md): scenario 4 at 64x this host's task costs
# flies twice into byte-identical output folders; the scheduler's overrun and skip rules act (the
# counters are not zero) and the firmware misses frames; the summary says which model ran; a run
# without the flags has no cpu_model in its summary (the lockstep output is unchanged).
set -u
sim=$1 src=$2 tmp=$3
rm -rf "$tmp" && mkdir -p "$tmp"
for i in 1 2; do
  "$sim" run --quiet --scenario "$src/scenarios/scenario4.json" --algo de --cpu-scale 64 --out "$tmp/x64_$i" > /dev/null ||
    { echo "FAIL: run $i at --cpu-scale 64 exited $?"; exit 1; }
done
diff -r "$tmp/x64_1" "$tmp/x64_2" > /dev/null || { echo "FAIL: two runs at --cpu-scale 64 differ"; exit 1; }
"$sim" run --quiet --scenario "$src/scenarios/scenario4.json" --algo de --out "$tmp/plain" > /dev/null ||
  { echo "FAIL: plain run exited $?"; exit 1; }
python3 - "$tmp" << 'PY' || exit 1
import json, sys
d = sys.argv[1]
s = json.load(open(d + "/x64_1/summary.json"))
m = s.get("cpu_model")
assert m and m["profile"] == "host" and m["scale"] == 64, f"cpu_model: {m}"
assert s["sched_overruns"] > 0 and s["sched_skips"] > 0, (s["sched_overruns"], s["sched_skips"])
assert m["firmware_frames_missed"] > 0 and m["first_plan_latency_s"] > 0, m
assert "cpu_model" not in json.load(open(d + "/plain/summary.json")), "cpu_model in a lockstep summary"
print("ok: x64 runs identical, overruns %d, skips %d, frames missed %d, first plan %.2f s" %
      (s["sched_overruns"], s["sched_skips"], m["firmware_frames_missed"], m["first_plan_latency_s"]))
PY
