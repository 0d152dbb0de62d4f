#!/usr/bin/env bash
# scripts/mission.sh — the README's run command: set up, build the host preset, run the default
# SIL job. Extra arguments go to rdv-sim.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
./scripts/setup.sh
cmake --preset host > /dev/null
cmake --build --preset host --target rdv-sim
# Until the full SIL mission lands: the scheduler on the SIL clock with a seeded workload.
exec ./build/host/sil/rdv-sim sched-demo --seconds 10 --seed 1 "$@"
