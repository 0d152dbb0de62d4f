#!/usr/bin/env bash
# scripts/mutation-probe.sh — the mutation probe of the firmware's safety and timing rules
# (issue 18): breaks one rule at a time, in a scratch copy of the tree, and checks that a fast
# test fails. The mutations and their format are in tests/mutations.txt; the work is done by
# scripts/mutation_probe.py (see its --help). Not part of scripts/test.sh: a full run rebuilds
# one component per mutation and takes minutes (docs/reliability.md, "Mutation probe").
#
#   scripts/mutation-probe.sh                  # every mutation of tests/mutations.txt
#   scripts/mutation-probe.sh --only mission.  # the mutations whose name starts with "mission."
#   scripts/mutation-probe.sh --list           # check the file and list the mutations, build nothing
#
# Exit status: 0 when every mutation was caught; 1 when one survived, was stale (its text not
# found exactly once, or its regex matching no fast test) or broke the build; 2 on a usage or
# set-up error (including a baseline whose tests fail without any mutation).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
exec python3 "$here/mutation_probe.py" "$@"
