#!/usr/bin/env bash
# tests/mutation_probe/self_check.sh PROBE FIXTURE WORKDIR — the mutation probe's own check
# (issue 18, part 4): runs scripts/mutation-probe.sh on the tiny project in FIXTURE (a real
# configure, build and ctest of a scratch copy under WORKDIR, a few seconds) and checks each
# verdict: a broken rule is caught, a changed comment survives, a text not found and a regex
# that selects only slow tests are stale, a mutant that does not compile is broken, and the
# probe exits 1. Then --list on the same file exits 1 and names the stale text.
set -uo pipefail
probe=$1 fixture=$2 work=$3
mkdir -p "$work"
out="$work/probe.out"
"$probe" --root "$fixture" --mutations "$fixture/mutations.txt" --scratch "$work/scratch" --jobs 1 \
  > "$out" 2>&1
rc=$?
cat "$out"
fail=0
expect() {  # expect VERDICT NAME: the probe's line for NAME gives VERDICT
  if ! grep -Eq "^\[ *[0-9]+/[0-9]+\] $1 +$2 " "$out"; then
    echo "self_check: expected $1 for $2" >&2
    fail=1
  fi
}
expect CAUGHT fixture.caught
expect SURVIVED fixture.survived
expect STALE fixture.stale_text
expect STALE fixture.stale_regex
expect BROKEN fixture.broken
expect CAUGHT fixture.caught_multiline
grep -q "6 mutations: 2 caught, 1 survived, 2 stale, 1 broken" "$out" || {
  echo "self_check: wrong summary" >&2
  fail=1
}
[[ $rc -eq 1 ]] || {
  echo "self_check: probe exited $rc, expected 1" >&2
  fail=1
}
# The scratch copy is restored after each mutation: the fixture's rule is intact there.
cmp -s "$fixture/window.c" "$work/scratch/window.c" || {
  echo "self_check: scratch copy of window.c not restored" >&2
  fail=1
}
# --list checks the texts without building: the stale one is named, and it exits 1.
"$probe" --root "$fixture" --mutations "$fixture/mutations.txt" --list > "$work/list.out" 2>&1
lrc=$?
cat "$work/list.out"
grep -Eq "^STALE +fixture.stale_text " "$work/list.out" && [[ $lrc -eq 1 ]] || {
  echo "self_check: --list did not report the stale text (exit $lrc)" >&2
  fail=1
}
# Only the caught mutations, selected by --only: exit 0.
"$probe" --root "$fixture" --mutations "$fixture/mutations.txt" --scratch "$work/scratch" --jobs 1 \
  --only 'caught' > "$work/only.out" 2>&1
orc=$?
cat "$work/only.out"
[[ $orc -eq 0 ]] || {
  echo "self_check: --only caught exited $orc, expected 0" >&2
  fail=1
}
exit $fail
