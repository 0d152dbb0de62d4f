#!/usr/bin/env bash
# scripts/mission.sh — the README's run command: set up, build the host preset, run the default
# SIL mission (scenario 4 of the paper on the real map). Extra arguments go to `rdv-sim run`
# (e.g. --algo pso --seed 7 --out out/mine).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
./scripts/setup.sh
cmake --preset host > /dev/null
cmake --build --preset host --target rdv-sim
exec ./build/host/sil/rdv-sim run --scenario scenarios/scenario4.json --out out/scenario4 "$@"
