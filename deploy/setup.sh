#!/usr/bin/env bash
# Installs the Debian packages listed in deploy/packages.txt that are missing, then configures
# and builds truav (Release, out of source in build/). Fast when nothing changed.
# Sourced by deploy/run.sh and deploy/test.sh (it can also be run on its own).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

# The packages of deploy/packages.txt and of TRUAV_EXTRA_PACKAGES (deploy/test.sh --coverage: lcov).
packages=()
while read -r pkg; do
  [[ -z "$pkg" || "$pkg" == \#* ]] && continue
  packages+=("$pkg")
done < "$ROOT/deploy/packages.txt"
# shellcheck disable=SC2206
packages+=(${TRUAV_EXTRA_PACKAGES:-})
"$ROOT/deploy/install_packages.sh" "${packages[@]}"

# TRUAV_BUILD_DIR and TRUAV_CMAKE_ARGS (deploy/test.sh --sanitize sets both) choose another
# build folder and configuration; the default is build/, Release. The arguments apply on every
# call, to a folder configured before too, and those of an earlier call that are not given again
# go back to their defaults (deploy/configure.sh).
BUILD="${TRUAV_BUILD_DIR:-$ROOT/build}"
# shellcheck disable=SC2086
"$ROOT/deploy/configure.sh" "$ROOT" "$BUILD" ${TRUAV_CMAKE_ARGS:-}
cmake --build "$BUILD" -j "$(nproc)"
