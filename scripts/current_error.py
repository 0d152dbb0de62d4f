#!/usr/bin/env python3
"""scripts/current_error.py DIR... — what HADCP earns (docs/sil.md "What HADCP earns"): reads
every summary.json under each DIR (a campaign's runs/, or run folders) and prints one markdown
row per scenario: the runs, the forecast error asked for and measured over the volume, and the
horizontal RMS error along the follower's track of the initial forecast alone and of the
firmware's estimate with HADCP (mean over the runs, then min-max), and their ratio.
    python3 scripts/current_error.py out/campaign/runs"""
import glob
import json
import os
import statistics
import sys

rows = {}
for d in sys.argv[1:]:
    for path in sorted(glob.glob(os.path.join(d, "**", "summary.json"), recursive=True)):
        s = json.load(open(path, encoding="utf-8"))
        c = s.get("current_error")
        if not c or c["samples"] == 0:
            continue
        rows.setdefault(s["scenario"], []).append(c)

print("| scenario | runs | forecast error asked / over the volume (m/s) | forecast alone along the track (m/s) | "
      "with HADCP (m/s) | with / without |")
print("|:---|---:|---:|---:|---:|---:|")
for name in sorted(rows):
    r = rows[name]
    f = [c["forecast_track_rms_mps"] for c in r]
    e = [c["estimate_track_rms_mps"] for c in r]
    vol = statistics.mean(c["volume_rms_mps"] for c in r)
    print(f"| {name} | {len(r)} | {r[0]['forecast_error_rms_mps']:.2f} / {vol:.3f} | "
          f"{statistics.mean(f):.3f} ({min(f):.3f}-{max(f):.3f}) | {statistics.mean(e):.3f} ({min(e):.3f}-{max(e):.3f}) | "
          f"{statistics.mean(e) / statistics.mean(f):.2f} |")
