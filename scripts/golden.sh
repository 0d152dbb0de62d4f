#!/usr/bin/env bash
# scripts/golden.sh — the bit-identity check for refactors and speed work: flies a fixed set of
# SIL missions (the default mission; scenarios 1-4 x pso, bbo, de, fa at seed 11; every fault
# scenario with de at seed 5) into DIR, two at a time, and compares two such sets byte for byte.
#
#   scripts/golden.sh record DIR [RDV_SIM]   fly the set into DIR (default binary: build/host/sil/rdv-sim)
#   scripts/golden.sh compare REF DIR        every output folder of REF equal to DIR's (stdout,
#                                            which holds wall times, is not compared)
#
# Typical use: record a reference from the commit before a change, record again after it, compare.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

usage() { sed -n '2,10p' "$0" >&2; exit 2; }

record() {
  local out=$1 bin=${2:-./build/host/sil/rdv-sim}
  [[ -x "$bin" ]] || { echo "golden.sh: $bin not found: build the host preset first" >&2; exit 2; }
  mkdir -p "$out"
  local -a names=() args=()
  names+=(default); args+=("--scenario scenarios/scenario4.json")
  for s in 1 2 3 4; do for a in pso bbo de fa; do
    names+=("s${s}_$a"); args+=("--scenario scenarios/scenario$s.json --algo $a --seed 11")
  done; done
  for f in scenarios/faults/*.json; do
    names+=("fault_$(basename "$f" .json)"); args+=("--scenario $f --algo de --seed 5")
  done
  local i
  for i in "${!names[@]}"; do
    # shellcheck disable=SC2086  # the argument strings are split on purpose
    { "$bin" run --quiet --out "$out/${names[$i]}" ${args[$i]} > "$out/${names[$i]}.stdout" 2>&1 ||
        echo "exit code $?" >> "$out/${names[$i]}.stdout"; } &
    while (( $(jobs -r | wc -l) >= 2 )); do sleep 0.2; done
  done
  wait
  echo "golden.sh: ${#names[@]} missions recorded in $out"
}

compare() {
  local ref=$1 dir=$2
  if diff -rq -x '*.stdout' "$ref" "$dir"; then
    echo "golden.sh: identical: $(find "$ref" -mindepth 1 -maxdepth 1 -type d | wc -l) output folders of $ref and $dir"
  else
    echo "golden.sh: DIFFERENT (files listed above)" >&2
    exit 1
  fi
}

case "${1:-}" in
  record) [[ $# -ge 2 ]] || usage; record "$2" "${3:-}" ;;
  compare) [[ $# -eq 3 ]] || usage; compare "$2" "$3" ;;
  *) usage ;;
esac
