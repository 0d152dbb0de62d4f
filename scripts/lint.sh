#!/usr/bin/env bash
# scripts/lint.sh — the format and lint checks of firmware/ and hal/ (the CTest tests
# lint.clang_format and lint.clang_tidy of the host preset run this; it also runs by hand).
#   scripts/lint.sh format                 clang-format --dry-run --Werror (the root .clang-format)
#   scripts/lint.sh tidy [build-dir] [jobs] clang-tidy (the root .clang-tidy) on every firmware/ and
#                                          hal/ translation unit of the build's compile database
#                                          (default build/host, 2 at a time)
# Fails naming every file with a violation. CLANG_FORMAT / CLANG_TIDY choose the binaries.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
mode="${1:-}"

case "$mode" in
  format)
    mapfile -t files < <(cd "$root" && find firmware hal -type f \( -name '*.hpp' -o -name '*.cpp' -o -name '*.h' \
      -o -name '*.c' \) | LC_ALL=C sort)
    cd "$root"
    if ! out="$("${CLANG_FORMAT:-clang-format}" --dry-run --Werror "${files[@]}" 2>&1)"; then
      printf '%s\n' "$out"
      bad="$(printf '%s\n' "$out" | sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: error: .*/\1/p' | sort -u)"
      echo "lint: not formatted (fix: clang-format -i <file>):"
      printf '  %s\n' $bad
      exit 1
    fi
    echo "lint: ${#files[@]} files of firmware/ and hal/ formatted as .clang-format says"
    ;;
  tidy)
    build="${2:-$root/build/host}"
    jobs="${3:-2}"
    db="$build/compile_commands.json"
    [[ -f "$db" ]] || { echo "lint: no $db (configure the host preset first)" >&2; exit 2; }
    # CMake writes one `"file": "<absolute path>"` line per translation unit.
    mapfile -t files < <(sed -n 's/^ *"file": "\(.*\)",\{0,1\}$/\1/p' "$db" | grep -E "^$root/(firmware|hal)/" | LC_ALL=C sort -u)
    ((${#files[@]})) || { echo "lint: no firmware/ or hal/ file in $db" >&2; exit 2; }
    tidy="${CLANG_TIDY:-clang-tidy}"
    export tidy build
    start=$SECONDS
    # Each file's diagnostics are printed in one piece, then `lint: <file>: FAILED` for a failure.
    set +e
    printf '%s\n' "${files[@]}" | xargs -P "$jobs" -I{} bash -c \
      'out="$("$tidy" -p "$build" --quiet "$1" 2>&1)"; rc=$?; \
       if ((rc)); then printf "%s\nlint: %s: FAILED\n" "$out" "$1"; exit 1; fi' _ {}
    rc=$?
    set -e
    echo "lint: clang-tidy on ${#files[@]} translation units of firmware/ and hal/, $((SECONDS - start)) s"
    if ((rc)); then
      echo "lint: clang-tidy found violations (the files marked FAILED above)"
      exit 1
    fi
    ;;
  *)
    echo "usage: scripts/lint.sh format | tidy [build-dir] [jobs]" >&2
    exit 2
    ;;
esac
