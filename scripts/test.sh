#!/usr/bin/env bash
# scripts/test.sh — the README's test command: set up, then build and run every test on every
# preset (cortex-m7 link check, aarch64 under qemu, host-asan, host). Each preset is a CMake
# workflow (configure, build, ctest). The host suite runs last, so its CTest summary closes the run.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
./scripts/setup.sh

presets=(cortex-m7 aarch64 host-asan fuzz host)
for preset in "${presets[@]}"; do
  echo
  echo "=== preset ${preset} ==="
  cmake --workflow --preset "${preset}"
done
