#!/usr/bin/env bash
# scripts/setup.sh — installs every Debian 12 package the project builds, tests or runs with,
# when missing. Idempotent; run as root (or with sudo available). Called by mission.sh and test.sh.
set -euo pipefail

# Host build, tests and SIL.
PKGS=(cmake ninja-build pkg-config g++ make binutils file
      libeigen3-dev libcpputest-dev libcli11-dev nlohmann-json3-dev libpng-dev)
# Vehicle computer (aarch64 Linux) and its tests under qemu.
PKGS+=(gcc-aarch64-linux-gnu g++-aarch64-linux-gnu qemu-user libcpputest-dev:arm64)
# Bare-metal Cortex-M7 link check.
PKGS+=(gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib)
# Extra packages named by later components are appended in scripts/packages.d/*.list.
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if compgen -G "$here/packages.d/*.list" > /dev/null; then
  while read -r p; do [[ -n "$p" && "$p" != \#* ]] && PKGS+=("$p"); done < <(cat "$here"/packages.d/*.list)
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo > /dev/null; then SUDO="sudo"; else
    echo "setup.sh: not root and no sudo: cannot install packages" >&2; exit 1; fi
fi

if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  echo "setup.sh: enabling the arm64 architecture (for libcpputest-dev:arm64)"
  $SUDO dpkg --add-architecture arm64
  NEED_UPDATE=1
fi

missing=()
for p in "${PKGS[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2> /dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]})); then
  echo "setup.sh: installing ${#missing[@]} missing package(s): ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
elif [[ -n "${NEED_UPDATE:-}" ]]; then
  $SUDO apt-get update -q
fi
echo "setup.sh: all ${#PKGS[@]} packages present"
