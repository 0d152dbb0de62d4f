#!/usr/bin/env bash
# scripts/tight-window.sh — the tight-window set (issue 15, docs/planner.md "Tight windows on the
# shipped maps"): on the three shipped charts, start and rendezvous point far apart through
# winding water, Tr = the planner's own route search's earliest arrival (still water) times a
# factor a few percent above 1, a small eps; `rdv-maptool scenario --tr-route-factor` writes each
# scenario and `rdv-sim campaign` flies them per algorithm; prints met % per algorithm.
#
#   scripts/tight-window.sh [--runs N] [--jobs N] [--factor F] [--eps-s E] [--out DIR]
#                           [--build DIR] [--currents] [--obstacles]
#   defaults: --runs 5 --jobs 1 --factor 1.05 --eps-s 60 --out out/tight-window --build build/host;
#   still water and no obstacles (--currents / --obstacles add scenario 4's vortices / groups:
#   then Tr no longer bounds what the truth allows, since the route search sees neither).
# The pairs were picked as the most winding of random far-apart pairs (route time x V over the
# straight distance); the 35 km chart's are 4.3-4.6 km apart, within the modem's 6 km reach of the
# leader, who waits at the point (their routes are 7.4 and 9.0 km: missions of 50-60 min).
# Graded apart, not counted: a run cancelled after the modem delivered the request so late that
# the route's own time from the start, less the loiter circle's radius at V, no longer fits before
# Tr + eps (summary.json firmware.request_received_s): no path was left to fly, and the honest
# cancel is the right answer. Each such run is listed with its times.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

runs=5 jobs=1 factor=1.05 eps=60 out=out/tight-window build=build/host
currents=0 obstacles=0
while [[ $# -gt 0 ]]; do
  case $1 in
    --runs) runs=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --factor) factor=$2; shift 2 ;;
    --eps-s) eps=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --build) build=$2; shift 2 ;;
    --currents) currents=1; shift ;;
    --obstacles) obstacles=1; shift ;;
    *) sed -n '2,19p' "$0" >&2; exit 2 ;;
  esac
done
extra=()
[[ $currents == 1 ]] || extra+=(--no-currents)
[[ $obstacles == 1 ]] || extra+=(--no-obstacles)
maptool=$build/sil/rdv-maptool sim=$build/sil/rdv-sim
for b in "$maptool" "$sim"; do
  [[ -x $b ]] || { echo "tight-window.sh: $b not found: build the host preset first" >&2; exit 2; }
done
[[ -e $out ]] && { echo "tight-window.sh: $out exists: give another --out" >&2; exit 2; }
mkdir -p "$out"

# name map start(lon,lat) point(lon,lat)
pairs=(
  "reevesby_nw_island sa_sjb_reevesby 136.257367,-34.522031 136.258905,-34.544558"
  "reevesby_islets sa_sjb_reevesby 136.255146,-34.548204 136.264900,-34.523034"
  "oygarden_maze no_oygarden_skerries 4.903284,60.406188 4.916998,60.431601"
  "oygarden_sound no_oygarden_skerries 4.907677,60.411717 4.939833,60.427894"
  "portlincoln_inlet sa_portlincoln_35km 135.913616,-34.710828 135.962647,-34.701437"
  "portlincoln_islands sa_portlincoln_35km 135.924737,-34.728778 135.951678,-34.697012"
)
list=""
for p in "${pairs[@]}"; do
  read -r name map start point <<<"$p"
  echo "== $name ($map)"
  "$maptool" scenario --map "sil/data/maps/$map.pgm" --start "$start" --point "$point" \
    --tr-route-factor "$factor" --eps-s "$eps" "${extra[@]}" \
    --link-key 7f3a9c21e4b05d6890a1b2c3d4e5f607 --out "$out/$name.json" | tee "$out/$name.maptool.txt" | sed 's/^/   /'
  list+="${list:+,}$out/$name.json"
done
"$sim" campaign --scenarios "$list" --algos pso,bbo,de,fa --runs "$runs" --jobs "$jobs" --no-progress \
  --out "$out/campaign" >"$out/campaign.log" 2>&1 || { cat "$out/campaign.log" >&2; exit 3; }
python3 - "$out/campaign" "$out" <<'EOF'
import json, os, re, sys
root = os.path.join(sys.argv[1], "runs")
# The route's earliest arrival from the start (rdv-maptool's line), to grade a request the modem
# delivered too late: heard + route time - loiter radius / V (the follower circles the start
# while it waits) after Tr + eps leaves no path in time, and an honest cancel is the right answer.
route_s, loiter_s = {}, 120.0 / 2.5
for f in os.listdir(sys.argv[2]):
    if f.endswith(".maptool.txt"):
        m = re.search(r"earliest arrival ([0-9.]+) s", open(os.path.join(sys.argv[2], f)).read())
        if m:
            route_s[f[: -len(".maptool.txt")]] = float(m.group(1))
met, total, why, late_heard = {}, {}, {}, {}
for scen in sorted(os.listdir(root)):
    for algo in sorted(os.listdir(os.path.join(root, scen))):
        for run in sorted(os.listdir(os.path.join(root, scen, algo))):
            p = os.path.join(root, scen, algo, run, "summary.json")
            if not os.path.exists(p):
                continue
            s = json.load(open(p))
            heard = s.get("firmware", {}).get("request_received_s", -1.0)
            if (s["outcome"] == "cancelled" and scen in route_s and heard >= 0.0 and
                    heard + route_s[scen] - loiter_s > s["tr_abs_s"] + s["eps_s"]):
                late_heard.setdefault(algo, []).append(
                    f"{scen}/{run}: heard at {heard:.0f} s, route {route_s[scen]:.0f} s, Tr + eps at "
                    f"{s['tr_abs_s'] + s['eps_s']:.0f} s: cancelled {s.get('cancel_reason', '')}")
                continue
            for key in (algo, (scen, algo)):
                total[key] = total.get(key, 0) + 1
                met[key] = met.get(key, 0) + (s["outcome"] == "met")
            if s["outcome"] != "met":
                why.setdefault(algo, []).append(f"{scen}/{run}: {s['outcome']} ({s.get('arrival_error_s', 0):+.0f} s)")
algos = ["pso", "bbo", "de", "fa"]
scens = sorted({k[0] for k in total if isinstance(k, tuple)})
print("| scenario | " + " | ".join(a.upper() for a in algos) + " |")
print("|---|" + "---|" * len(algos))
for sc in scens:
    print(f"| {sc} | " + " | ".join(f"{met.get((sc, a), 0)}/{total.get((sc, a), 0)}" for a in algos) + " |")
print("| **met %** | " + " | ".join(f"{100.0 * met.get(a, 0) / max(total.get(a, 1), 1):.1f} %" for a in algos) + " |")
for a in algos:
    for w in why.get(a, []):
        print(f"  not met, {a}: {w}")
for a in algos:
    for w in late_heard.get(a, []):
        print(f"  not counted (request heard too late to meet), {a}: {w}")
EOF
