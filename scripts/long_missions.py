#!/usr/bin/env python3
"""The long-mission set of issue 15 on the shipped 35 km chart (docs/campaigns.md, "Long missions").

  scripts/long_missions.py make [--count N] [--out DIR]   # write the scenarios (deterministic)
  scripts/long_missions.py fly [--out DIR] [--jobs N] [--runs N] [--algos LIST]
                                                           # fly the set for every algorithm, print met %
  scripts/long_missions.py met CAMPAIGN_DIR                # met % per algorithm of a campaign

`make` picks start / rendezvous pairs on sil/data/maps/sa_portlincoln_35km.pgm: both at least
300 m from land, 20-30 km apart by water, through winding water (the water path at least 1.15 x
the straight line), and writes one scenario per pair (scenarios/long35/longNN.json): Tr = 1.3 x
the water path's time at V = 2.5 m/s (a 16-connected shortest path over the cells at least 60 m
from land: the route front-end's 50 m margin plus a cell's half-diagonal; an approximation of
the firmware's route in still water, not compared with it), eps 300 s, the leader patrolling a 400 x 200 m rectangle about
1 km from the follower's start (within modem range of it; the acoustic link does not reach 30 km),
the rendezvous point given explicitly, Lamb-vortex currents at the chart's scale, no obstacles,
and the route front-end on ("planner": {"route": true}). Pure Python (no numpy): a few seconds.
"""
import argparse
import csv
import heapq
import json
import math
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MAP = "sil/data/maps/sa_portlincoln_35km.pgm"
CELL = 100.0
V = 2.5


def read_pgm(path):
    with open(path, "rb") as f:
        data = f.read()
    fields, pos = [], 0
    while len(fields) < 4:
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            while data[pos:pos + 1] != b"\n":
                pos += 1
            continue
        start = pos
        while not data[pos:pos + 1].isspace():
            pos += 1
        fields.append(data[start:pos])
    pos += 1
    cols, rows = int(fields[1]), int(fields[2])
    raster = data[pos:pos + rows * cols]
    return rows, cols, [[raster[r * cols + c] == 255 for c in range(cols)] for r in range(rows)]


def clearance(rows, cols, water):
    """Distance (m) from each cell centre to the nearest land cell centre (8-connected Dijkstra,
    an over-estimate of the Euclidean distance by at most 8 %; outside the raster is land)."""
    inf = float("inf")
    d = [[inf] * cols for _ in range(rows)]
    heap = []
    for r in range(rows):
        for c in range(cols):
            if not water[r][c]:
                d[r][c] = 0.0
                heap.append((0.0, r, c))
            elif r in (0, rows - 1) or c in (0, cols - 1):
                d[r][c] = CELL
                heap.append((CELL, r, c))
    heapq.heapify(heap)
    steps = [(dr, dc, CELL * math.hypot(dr, dc)) for dr in (-1, 0, 1) for dc in (-1, 0, 1) if dr or dc]
    while heap:
        t, r, c = heapq.heappop(heap)
        if t > d[r][c]:
            continue
        for dr, dc, w in steps:
            rr, cc = r + dr, c + dc
            if 0 <= rr < rows and 0 <= cc < cols and t + w < d[rr][cc]:
                d[rr][cc] = t + w
                heapq.heappush(heap, (t + w, rr, cc))
    return d


def water_paths(rows, cols, ok, src):
    """16-connected shortest water path lengths (m) from cell src over cells with ok[r][c]."""
    inf = float("inf")
    d = [[inf] * cols for _ in range(rows)]
    d[src[0]][src[1]] = 0.0
    heap = [(0.0, src[0], src[1])]
    steps = [(dr, dc) for dr in range(-2, 3) for dc in range(-2, 3)
             if (dr or dc) and math.gcd(abs(dr), abs(dc)) == 1]
    while heap:
        t, r, c = heapq.heappop(heap)
        if t > d[r][c]:
            continue
        for dr, dc in steps:
            rr, cc = r + dr, c + dc
            if not (0 <= rr < rows and 0 <= cc < cols and ok[rr][cc]):
                continue
            if abs(dr) == 2 and not (ok[r + dr // 2][c] and ok[r + dr // 2][cc]):
                continue  # a knight move: both cells it passes must be water
            if abs(dc) == 2 and not (ok[r][c + dc // 2] and ok[rr][c + dc // 2]):
                continue
            w = CELL * math.hypot(dr, dc)
            if t + w < d[rr][cc]:
                d[rr][cc] = t + w
                heapq.heappush(heap, (t + w, rr, cc))
    return d


def local(rows, r, c):
    """The cell centre in the map's local frame: x north from the south-west corner, y east."""
    return ((rows - r - 0.5) * CELL, (c + 0.5) * CELL)


def leader_pattern(rows, cols, clear, start):
    """A 400 x 200 m rectangle about 1 km from the start whose whole extent is 200 m from land."""
    r0, c0 = start
    for dist in (10, 12, 8, 14, 6):
        for dr, dc in ((0, 1), (1, 0), (0, -1), (-1, 0), (1, 1), (-1, 1), (1, -1), (-1, -1)):
            r, c = r0 + dr * dist, c0 + dc * dist
            if not all(0 <= r + a < rows and 0 <= c + b < cols and clear[r + a][c + b] >= 300.0
                       for a in range(-2, 3) for b in range(-3, 4)):
                continue
            return r, c
    return None


def make(args):
    rows, cols, water = read_pgm(os.path.join(ROOT, MAP))
    clear = clearance(rows, cols, water)
    ok = [[clear[r][c] >= 60.0 for c in range(cols)] for r in range(rows)]
    deep = [(r, c) for r in range(5, rows - 5, 10) for c in range(5, cols - 5, 10) if clear[r][c] >= 300.0]
    candidates = []
    for s in deep[::3]:
        d = water_paths(rows, cols, ok, s)
        best = None
        for p in deep:
            L = d[p[0]][p[1]]
            if not (20000.0 <= L <= 30000.0):
                continue
            straight = CELL * math.hypot(p[0] - s[0], p[1] - s[1])
            wind = L / straight
            if wind >= 1.15 and (best is None or wind > best[0]):
                best = (wind, p, L, straight)
        if best and leader_pattern(rows, cols, clear, s):
            candidates.append((best[0], s, best[1], best[2], best[3]))
    candidates.sort(key=lambda x: (-x[0], x[1], x[2]))
    chosen = []
    for cand in candidates:  # distinct starts at least 3 km apart, distinct points 3 km apart
        if all(math.hypot(cand[1][0] - o[1][0], cand[1][1] - o[1][1]) * CELL >= 3000.0 and
               math.hypot(cand[2][0] - o[2][0], cand[2][1] - o[2][1]) * CELL >= 3000.0 for o in chosen):
            chosen.append(cand)
        if len(chosen) == args.count:
            break
    out = os.path.join(ROOT, args.out)
    os.makedirs(out, exist_ok=True)
    for i, (wind, s, p, L, straight) in enumerate(chosen, 1):
        sn, se = local(rows, *s)
        pn, pe = local(rows, *p)
        lr, lc = leader_pattern(rows, cols, clear, s)
        ln, le = local(rows, lr, lc)
        tr = round(1.3 * L / V)
        name = "long%02d" % i
        scen = {
            "name": name,
            "description": ("Issue 15 long mission %d on sa_portlincoln_35km: start and point %.1f km apart, "
                            "%.1f km by water (x%.2f), Tr = 1.3 x the water path's time at 2.5 m/s; leader "
                            "patrolling near the follower's start (scripts/long_missions.py make)."
                            % (i, straight / 1000.0, L / 1000.0, wind)),
            "seed": 100 + i,
            "duration_s": round(20 + tr + 300 + 480),
            "depth_max_m": 200,
            "map": {"file": MAP},
            "currents": {"vortices": 100, "peak_speed_mps": 1.0, "radius_min_m": 300, "radius_max_m": 1000,
                         "layers": 10, "gamma": 0.01, "update_period_s": 4, "time_noise": 0.3},
            "obstacles": [],
            "follower": {"start": [round(sn, 1), round(se, 1), 30],
                         "heading_deg": round(math.degrees(math.atan2(pe - se, pn - sn)) % 360.0, 1),
                         "loiter_radius_m": 120},
            "leader": {"centre_north_m": round(ln, 1), "centre_east_m": round(le, 1), "length_m": 400,
                       "width_m": 200, "course_deg": 90, "speed_mps": 1.5, "depth_m": 30},
            "rendezvous": {"request_time_s": 20, "tr_s": tr, "eps_s": 300, "status_period_s": 120,
                           "point": [round(pn, 1), round(pe, 1), 30]},
            "planner": {"algorithm": "de", "population": 100, "iterations": 100, "replan_iterations": 30,
                        "control_points": 7, "samples": 64, "evaluations_per_slice": 1000, "route": True},
            "limits": {"speed_mps": V},
            "modem": {"link_key": "7f3a9c21e4b05d6890a1b2c3d4e5f607"},
        }
        with open(os.path.join(out, name + ".json"), "w") as f:
            json.dump(scen, f, indent=2)
            f.write("\n")
        print("%s: start (%.0f, %.0f) point (%.0f, %.0f): %.1f km straight, %.1f km by water (x%.2f), Tr %d s"
              % (name, sn, se, pn, pe, straight / 1000.0, L / 1000.0, wind, tr))
    if len(chosen) < args.count:
        print("only %d pairs found" % len(chosen), file=sys.stderr)
        return 1
    return 0


def met(args):
    path = os.path.join(args.campaign, "aggregate.csv")
    with open(path) as f:
        rows = list(csv.DictReader(f))
    per = {}
    for row in rows:
        a = per.setdefault(row["algorithm"], [0, 0])
        a[0] += int(row["success"])
        a[1] += int(row["runs"])
    total = [0, 0]
    for algo, (ok, n) in per.items():
        print("%-4s met %3d / %3d = %5.1f %%" % (algo, ok, n, 100.0 * ok / n if n else 0.0))
        total[0] += ok
        total[1] += n
    print("all  met %3d / %3d = %5.1f %%" % (total[0], total[1], 100.0 * total[0] / total[1] if total[1] else 0.0))
    return 0


def fly(args):
    import shutil
    import subprocess
    sim = args.sim or os.path.join(ROOT, "build/host/sil/rdv-sim")
    if os.path.exists(args.out):
        shutil.rmtree(args.out)  # a fresh campaign each time (the directory is the command's own)
    cmd = [sim, "campaign", "--scenarios", os.path.join(ROOT, args.set), "--algos", args.algos,
           "--runs", str(args.runs), "--jobs", str(args.jobs), "--out", args.out, "--no-progress"]
    print(" ".join(cmd), flush=True)
    rc = subprocess.call(cmd, stdout=subprocess.DEVNULL)
    if rc != 0:
        print("rdv-sim campaign exited %d" % rc, file=sys.stderr)
        return rc
    args.campaign = args.out
    return met(args)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    m = sub.add_parser("make")
    m.add_argument("--count", type=int, default=6)
    m.add_argument("--out", default="scenarios/long35")
    t = sub.add_parser("met")
    t.add_argument("campaign")
    f = sub.add_parser("fly")
    f.add_argument("--out", default="out/long35")
    f.add_argument("--set", default="scenarios/long35")
    f.add_argument("--jobs", type=int, default=2)
    f.add_argument("--runs", type=int, default=1)
    f.add_argument("--algos", default="pso,bbo,de,fa")
    f.add_argument("--sim", default="")
    args = ap.parse_args()
    return {"make": make, "met": met, "fly": fly}[args.cmd](args)


if __name__ == "__main__":
    sys.exit(main())
