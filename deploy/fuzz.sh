#!/usr/bin/env bash
# Fuzzes truav's input paths with libFuzzer (clang, AddressSanitizer and UBSan, with leak
# detection) in build-fuzz/: the config loader (fuzz_config), policy and learner checkpoint
# loading (fuzz_checkpoint) and the validation of every received DDS message type
# (fuzz_dds_messages). Each target starts from its committed corpus, tests/fuzz/corpus/<target>/,
# fuzzes into build-fuzz/corpus/<target>/, and at the end the two are merged and minimised
# (libFuzzer -merge) into the committed one. A crash, a leak, a broken invariant or an input that
# runs over 10 s stops the target; the input that did it is kept in build-fuzz/artifacts/ and
# named.
# Usage: deploy/fuzz.sh [seconds per target, default 600] [target ...]   (default: all three)
# Targets run two at a time (one per core here).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SECONDS_PER="${1:-600}"
shift || true
TARGETS=("$@")
[[ ${#TARGETS[@]} -gt 0 ]] || TARGETS=(fuzz_config fuzz_checkpoint fuzz_dds_messages)
if ! [[ "$SECONDS_PER" =~ ^[1-9][0-9]*$ ]]; then
  echo "deploy/fuzz.sh: the first argument is the seconds per target, a positive integer" \
       "(got '$SECONDS_PER')" >&2
  exit 2
fi
for t in "${TARGETS[@]}"; do
  case "$t" in
    fuzz_config|fuzz_checkpoint|fuzz_dds_messages) ;;
    *) echo "deploy/fuzz.sh: unknown target '$t' (fuzz_config, fuzz_checkpoint," \
            "fuzz_dds_messages)" >&2; exit 2 ;;
  esac
done
"$ROOT/deploy/install_packages.sh" clang libclang-rt-14-dev cmake libeigen3-dev \
  libprotobuf-dev protobuf-compiler libspdlog-dev libgtest-dev libgmock-dev libbenchmark-dev \
  libcli11-dev cyclonedds-dev cyclonedds-tools
BUILD="$ROOT/build-fuzz"
if [[ ! -f "$BUILD/CMakeCache.txt" ]]; then
  CC=clang CXX=clang++ cmake -S "$ROOT" -B "$BUILD" -DTRUAV_FUZZ=ON \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo > /dev/null
fi
cmake --build "$BUILD" -j "$(nproc)" --target "${TARGETS[@]}"
mkdir -p "$BUILD/artifacts"
cd "$ROOT"  # the targets read configs/ relative to the checkout

fuzz_one() {
  local t="$1" corpus="$ROOT/tests/fuzz/corpus/$1" work="$BUILD/corpus/$1" bin
  bin="$(find "$BUILD" -name "$t" -type f -executable | head -1)"
  mkdir -p "$corpus" "$work"
  if [[ "$t" == fuzz_checkpoint ]]; then TRUAV_FUZZ_SEEDS="$work" "$bin" -runs=0 "$work" > /dev/null 2>&1; fi
  echo "$t: fuzzing for $SECONDS_PER s from $(ls "$corpus" | wc -l) corpus inputs"
  local rc=0
  "$bin" "$work" "$corpus" -max_total_time="$SECONDS_PER" -timeout=10 -rss_limit_mb=4096 \
    -max_len=65536 -print_final_stats=1 -artifact_prefix="$BUILD/artifacts/$t-" \
    > "$BUILD/$t.log" 2>&1 || rc=$?
  grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb" "$BUILD/$t.log" | sed "s/^/$t: /" || true
  if [[ $rc -ne 0 ]]; then
    echo "$t: FAILED (exit $rc); see $BUILD/$t.log and $BUILD/artifacts/" >&2
    grep -E "ERROR|invariant broken|Test unit written" "$BUILD/$t.log" | head -5 >&2 || true
    return 1
  fi
  # Keep the corpus small: only inputs that add coverage.
  local merged="$BUILD/$t.merged"
  rm -rf "$merged" && mkdir -p "$merged"
  "$bin" -merge=1 "$merged" "$corpus" "$work" > "$BUILD/$t.merge.log" 2>&1
  rm -rf "$corpus" "$work" && mv "$merged" "$corpus"
  echo "$t: passed; corpus now $(ls "$corpus" | wc -l) inputs"
}

status=0
pids=()
for t in "${TARGETS[@]}"; do
  fuzz_one "$t" & pids+=($!)
  if [[ ${#pids[@]} -ge 2 ]]; then wait "${pids[0]}" || status=1; pids=("${pids[@]:1}"); fi
done
for p in "${pids[@]}"; do wait "$p" || status=1; done
exit $status
