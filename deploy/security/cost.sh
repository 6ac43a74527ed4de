#!/usr/bin/env bash
# The throughput cost of DDS Security (docs/security.md): trains the same short config plain and
# secured, one after the other (never in parallel), and prints per variant the means over
# iterations 2..N of metrics.csv (iteration 1 includes start-up).
#
#   deploy/security/cost.sh [OUT_DIR] [ROUNDS]
#
# OUT_DIR (default /tmp/truav_security_cost) receives one run dir per variant and round; ROUNDS
# (default 2) alternates the variants to spread out the machine's noise. Variants: plain,
# secured with rtps_protection_kind ENCRYPT (the default of --secure), and SIGN. Config:
# configs/default.pbtxt with 20 iterations, no criterion checks, one actor.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
out=${1:-/tmp/truav_security_cost}
rounds=${2:-2}
launch=${TRUAV_LAUNCH:-$root/build/bin/truav-launch}
[ -x "$launch" ] || { echo "cost.sh: $launch not built" >&2; exit 1; }
mkdir -p "$out"
cat > "$out/cost.pbtxt" <<CFG
base: "$root/configs/default.pbtxt"
dist { max_iterations: 20 keep_policy_every_iterations: 0 stop_at_criterion { every_iterations: 0 } }
CFG
for round in $(seq 1 "$rounds"); do
  for variant in plain encrypt sign; do
    run=$out/$variant-$round
    rm -rf "$run"
    flags=()
    [ "$variant" = plain ] || flags=(--secure)
    rtps=ENCRYPT
    [ "$variant" = sign ] && rtps=SIGN
    TRUAV_RTPS_PROTECTION=$rtps "$launch" --config "$out/cost.pbtxt" --run-dir "$run" \
      --actors 1 --domain 75 --tag "cost_${variant}_$round" "${flags[@]}" > "$run.log" 2>&1
  done
done
printf '%-8s %6s %16s %12s %12s %12s\n' variant rounds env_steps_per_s iteration_s time_dds_s time_wait_s
for variant in plain encrypt sign; do
  cat "$out"/$variant-*/metrics.csv | awk -F, -v v="$variant" -v r="$rounds" '
    $1 == "iteration" { for (i = 1; i <= NF; ++i) col[$i] = i; prev = 0; next }
    {
      wall = $col["wall_time_s"]
      if ($1 >= 2) { n++; sps += $col["env_steps_per_s"]; it += wall - prev;
                     dds += $col["time_dds_s"]; wait += $col["time_wait_s"] }
      prev = wall
    }
    END { printf "%-8s %6d %16.0f %12.3f %12.4f %12.4f\n", v, r, sps / n, it / n, dds / n, wait / n }'
done
