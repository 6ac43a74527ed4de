#!/usr/bin/env bash
# Installs the Debian packages listed in deploy/packages.txt that are missing, then configures
# and builds truav (Release, out of source in build/). Fast when nothing changed.
# Sourced by deploy/run.sh and deploy/test.sh (it can also be run on its own).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

missing=()
while read -r pkg; do
  [[ -z "$pkg" || "$pkg" == \#* ]] && continue
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done < "$ROOT/deploy/packages.txt"

if ((${#missing[@]})); then
  echo "[setup] installing missing Debian packages: ${missing[*]}"
  SUDO=""
  if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# TRUAV_BUILD_DIR and TRUAV_CMAKE_ARGS (deploy/test.sh --sanitize sets both) choose another
# build folder and configuration; the default is build/, Release.
BUILD="${TRUAV_BUILD_DIR:-$ROOT/build}"
if [[ ! -f "$BUILD/CMakeCache.txt" ]]; then
  # shellcheck disable=SC2086
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release ${TRUAV_CMAKE_ARGS:-}
fi
cmake --build "$BUILD" -j "$(nproc)"
