#!/usr/bin/env bash
# Configures the CMake build folder BUILD of the source tree SRC with exactly the given cache
# arguments (deploy/setup.sh passes TRUAV_CMAKE_ARGS), on top of a Release build type:
# - an argument given now is applied, whether or not the folder was configured before;
# - a -D variable given at the last configuration through this script and not given now goes
#   back to its default (-U), so that a flag such as -DTRUAV_WERROR=ON does not stay on;
# - with the same arguments as last time and a cache present, nothing is run.
# The arguments of the last configuration are kept in BUILD/truav-cmake-args.txt.
# Usage: deploy/configure.sh SRC BUILD [cmake arguments...]
set -euo pipefail
if [[ $# -lt 2 ]]; then
  echo "usage: deploy/configure.sh SRC BUILD [cmake arguments...]" >&2
  exit 2
fi
SRC="$1"
BUILD="$2"
shift 2
args=(-DCMAKE_BUILD_TYPE=Release "$@")
stamp="$BUILD/truav-cmake-args.txt"
previous=()
if [[ -f "$stamp" ]]; then
  mapfile -t previous < "$stamp"
fi
if [[ -f "$BUILD/CMakeCache.txt" && "$(printf '%s\n' "${previous[@]}")" == "$(printf '%s\n' "${args[@]}")" ]]; then
  exit 0
fi
# The variable a -DNAME=..., -DNAME:TYPE=... or -D NAME=... argument sets.
variable() {
  local v="${1#-D}"
  v="${v%%=*}"
  echo "${v%%:*}"
}
given=()
for a in "${args[@]}"; do
  [[ "$a" == -D?* ]] && given+=("$(variable "$a")")
done
unset_args=()
for a in "${previous[@]}"; do
  [[ "$a" == -D?* ]] || continue
  name="$(variable "$a")"
  keep=false
  for g in "${given[@]}"; do
    [[ "$g" == "$name" ]] && keep=true
  done
  $keep || unset_args+=("-U$name")
done
cmake -S "$SRC" -B "$BUILD" "${unset_args[@]}" "${args[@]}"
printf '%s\n' "${args[@]}" > "$stamp"
