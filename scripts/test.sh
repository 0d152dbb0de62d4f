#!/usr/bin/env bash
# scripts/test.sh — the README's test command: set up, then build and run every test on every
# preset (cortex-m7 link check, aarch64 under qemu, host-asan, host). Each preset is a CMake
# workflow (configure, build, ctest). The host suite runs last, so its CTest summary closes the run.
#
# scripts/test.sh --quick — the edit-build-test loop: the host preset only (configure, build,
# ctest without the `slow` label: no whole-mission groups, no clang-tidy); no package setup
# (run the plain command, or scripts/setup.sh, once first).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

quick=0
for arg in "$@"; do
  case "$arg" in
    --quick) quick=1 ;;
    *)
      echo "usage: scripts/test.sh [--quick]" >&2
      exit 2
      ;;
  esac
done

if ((quick)); then
  echo "=== preset host (quick: without the slow label) ==="
  cmake --preset host
  cmake --build --preset host -j2
  ctest --preset host -LE slow
  exit 0
fi

./scripts/setup.sh

presets=(cortex-m7 aarch64 host-asan fuzz host)
for preset in "${presets[@]}"; do
  echo
  echo "=== preset ${preset} ==="
  cmake --workflow --preset "${preset}"
done
