#!/usr/bin/env python3
"""scripts/cpu_study.py — how slow may the vehicle computer be (docs/vehicle.md "The study"):
flies a scenario with the SIL's task-time model (rdv-sim run --cpu-scale K: every task charged K
times this host's modelled cost of its work, sil/run/cpu_model.hpp) for each algorithm, each
speed and each seed, and writes the runs' figures as CSV, a table (Markdown) and a chart (SVG).

    python3 scripts/cpu_study.py [--scenario scenarios/scenario4.json] [--runs 30]
        [--scales 1,4,16,64] [--jobs 2] [--out out/cpu_study] [--rdv-sim build/host/sil/rdv-sim]

Seeds 1..runs (rdv-sim run --seed). Output: OUT/runs.csv (one row per run), OUT/table.md (per
algorithm and speed: success rate, mean re-plans, skips, overruns, firmware frames missed and
the median first-plan latency), OUT/success.svg (success rate against speed). Every run is
deterministic, so the same command gives the same files."""
import argparse
import concurrent.futures as cf
import csv
import json
import os
import statistics
import subprocess
import sys

ALGOS = ["pso", "bbo", "de", "fa"]
FIELDS = ["algorithm", "scale", "seed", "outcome", "success", "replans", "sched_skips", "sched_overruns",
          "frame_overruns", "firmware_frames_missed", "first_plan_latency_s"]


def run_one(rdv_sim, scenario, out, algo, scale, seed):
    d = os.path.join(out, "runs", f"{algo}_x{scale:g}_s{seed}")
    if not os.path.exists(os.path.join(d, "summary.json")):
        cmd = [rdv_sim, "run", "--scenario", scenario, "--algo", algo, "--seed", str(seed), "--cpu-scale",
               f"{scale:g}", "--quiet", "--out", d]
        r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            sys.exit(f"cpu_study: {' '.join(cmd)} failed ({r.returncode}): {r.stderr.strip()}")
    s = json.load(open(os.path.join(d, "summary.json")))
    m = s["cpu_model"]
    return {"algorithm": algo, "scale": scale, "seed": seed, "outcome": s["outcome"], "success": int(s["success"]),
            "replans": s["replans"], "sched_skips": s["sched_skips"], "sched_overruns": s["sched_overruns"],
            "frame_overruns": s["frame_overruns"], "firmware_frames_missed": m["firmware_frames_missed"],
            "first_plan_latency_s": m["first_plan_latency_s"]}


def chart(rows, scales, path):
    w, h, left, right, top, bottom = 560, 320, 60, 120, 30, 50
    colours = {"pso": "#1f77b4", "bbo": "#ff7f0e", "de": "#2ca02c", "fa": "#d62728"}
    xs = {k: left + i * (w - left - right) / max(1, len(scales) - 1) for i, k in enumerate(scales)}

    def y(rate):
        return top + (1.0 - rate) * (h - top - bottom)

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" '
           'font-size="12">',
           f'<text x="{w / 2}" y="18" text-anchor="middle">success rate against CPU speed (x slower than the host)'
           '</text>']
    for r in (0.0, 0.5, 0.95, 1.0):
        dash = ' stroke-dasharray="4 3"' if r == 0.95 else ""
        out.append(f'<line x1="{left}" x2="{w - right}" y1="{y(r):.1f}" y2="{y(r):.1f}" stroke="#ccc"{dash}/>')
        out.append(f'<text x="{left - 6}" y="{y(r) + 4:.1f}" text-anchor="end">{r * 100:.0f} %</text>')
    for k in scales:
        out.append(f'<text x="{xs[k]:.1f}" y="{h - bottom + 18}" text-anchor="middle">{k:g}x</text>')
    for i, a in enumerate(ALGOS):
        pts = []
        for k in scales:
            sel = [r for r in rows if r["algorithm"] == a and r["scale"] == k]
            if sel:
                pts.append((xs[k], y(sum(r["success"] for r in sel) / len(sel))))
        if not pts:
            continue
        out.append(f'<polyline fill="none" stroke="{colours[a]}" stroke-width="2" points="' +
                   " ".join(f"{px:.1f},{py + (i - 1.5) * 1.5:.1f}" for px, py in pts) + '"/>')
        for px, py in pts:
            out.append(f'<circle cx="{px:.1f}" cy="{py + (i - 1.5) * 1.5:.1f}" r="3" fill="{colours[a]}"/>')
        out.append(f'<text x="{w - right + 10}" y="{top + 16 * i + 10}" fill="{colours[a]}">{a}</text>')
    out.append("</svg>")
    with open(path, "w", encoding="utf-8") as f:
        f.write('<?xml version="1.0" encoding="UTF-8"?>\n' + "\n".join(out) + "\n")


def table(rows, scales):
    lines = ["| algorithm | speed | success | re-plans (mean) | skips (mean) | overruns (mean) | frames missed (mean) "
             "| first plan (median s) |", "|---|---|---|---|---|---|---|---|"]
    for a in ALGOS:
        for k in scales:
            sel = [r for r in rows if r["algorithm"] == a and r["scale"] == k]
            if not sel:
                continue
            n = len(sel)
            lat = [r["first_plan_latency_s"] for r in sel if r["first_plan_latency_s"] >= 0]
            lines.append(f"| {a} | {k:g}x | {sum(r['success'] for r in sel)}/{n} | "
                         f"{statistics.mean(r['replans'] for r in sel):.1f} | "
                         f"{statistics.mean(r['sched_skips'] for r in sel):.1f} | "
                         f"{statistics.mean(r['sched_overruns'] for r in sel):.1f} | "
                         f"{statistics.mean(r['firmware_frames_missed'] for r in sel):.0f} | "
                         f"{statistics.median(lat) if lat else float('nan'):.2f} |")
    lines.append("")
    for a in ALGOS:
        ok = [k for k in scales
              if (lambda sel: sel and sum(r["success"] for r in sel) / len(sel) >= 0.95)(
                  [r for r in rows if r["algorithm"] == a and r["scale"] == k])]
        # The slowest speed such that it and every faster one meet in >= 95 % of runs.
        slowest = None
        for k in scales:
            if k in ok:
                slowest = k
            else:
                break
        lines.append(f"- {a}: meets in >= 95 % of runs up to {slowest:g}x" if slowest is not None
                     else f"- {a}: below 95 % already at {scales[0]:g}x")
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scenario", default="scenarios/scenario4.json")
    ap.add_argument("--runs", type=int, default=30)
    ap.add_argument("--scales", default="1,4,16,64")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="out/cpu_study")
    ap.add_argument("--rdv-sim", default="build/host/sil/rdv-sim")
    a = ap.parse_args()
    scales = [float(x) for x in a.scales.split(",")]
    os.makedirs(a.out, exist_ok=True)
    jobs = [(algo, k, seed) for k in scales for algo in ALGOS for seed in range(1, a.runs + 1)]
    with cf.ThreadPoolExecutor(max_workers=a.jobs) as ex:
        rows = list(ex.map(lambda j: run_one(a.rdv_sim, a.scenario, a.out, *j), jobs))
    with open(os.path.join(a.out, "runs.csv"), "w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=FIELDS)
        wr.writeheader()
        wr.writerows(rows)
    t = table(rows, scales)
    with open(os.path.join(a.out, "table.md"), "w") as f:
        f.write(t)
    chart(rows, scales, os.path.join(a.out, "success.svg"))
    print(t, end="")


if __name__ == "__main__":
    main()
