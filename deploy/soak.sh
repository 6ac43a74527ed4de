#!/usr/bin/env bash
# Soak run: truav-launch with many actors on this machine (loopback) for a long time, sampling
# every process's resident memory, threads and open file descriptors (sockets included: the DDS
# resources a process holds) every 10 s, then a SIGINT. Shows that nothing grows after warm-up,
# that throughput stays steady, and that the run stops cleanly.
# Usage: deploy/soak.sh [minutes, default 10] [actors, default 8] [run dir, default
#        runs/soak-<date>]
# Writes <run dir>/soak.csv (samples), soak.png (memory and throughput over time) and prints
# per process the RSS slope after warm-up (a least-squares fit over the samples after the first
# 2 minutes), the most threads and descriptors in each half of that window, and the throughput
# per minute. Fails when an RSS grows by more than 8 MB over the fitted window, the second half
# holds more threads or descriptors than the first, or the stop is not clean (launcher exit code
# 0 and a final checkpoint).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
MINUTES="${1:-10}"
ACTORS="${2:-8}"
RUN="${3:-$ROOT/runs/soak-$(date +%Y%m%d-%H%M%S)}"
if ! [[ "$MINUTES" =~ ^[1-9][0-9]*$ && "$ACTORS" =~ ^[1-9][0-9]*$ ]]; then
  echo "deploy/soak.sh: minutes and actors must be positive integers (got '$MINUTES' '$ACTORS')" >&2
  exit 2
fi
if [[ -e "$RUN" ]]; then
  echo "deploy/soak.sh: $RUN exists; give another run directory" >&2
  exit 2
fi
source "$ROOT/deploy/setup.sh"
cd "$ROOT"
mkdir -p "$RUN"
# The default job's learner, with the environments shared out among the actors and no stop but
# the SIGINT at the end.
ENVS=$((64 / ACTORS > 0 ? 64 / ACTORS : 1))
cat > "$RUN/soak.pbtxt" << EOF
base: "$ROOT/configs/default.pbtxt"
dist {
  envs_per_actor: $ENVS
  max_iterations: 1000000000
  max_wall_time_s: 0
  stop_at_criterion { every_iterations: 0 }
}
EOF
"$ROOT/build/bin/truav-launch" --config "$RUN/soak.pbtxt" --run-dir "$RUN/run" \
  --actors "$ACTORS" --log-level warn > "$RUN/launch.log" 2>&1 &
LAUNCH=$!
trap 'kill -INT $LAUNCH 2> /dev/null || true' EXIT
echo "[soak] $ACTORS actors x $ENVS environments for $MINUTES min into $RUN (launcher pid $LAUNCH)"

echo "t_s,pid,role,rss_kb,threads,fds" > "$RUN/soak.csv"
START=$SECONDS
END=$((START + MINUTES * 60))
while ((SECONDS < END)); do
  kill -0 "$LAUNCH" 2> /dev/null || { echo "[soak] the launcher exited early" >&2; tail "$RUN/launch.log" >&2; exit 1; }
  t=$((SECONDS - START))
  for pid in $(pgrep -P "$LAUNCH" || true); do
    [[ -r /proc/$pid/status ]] || continue
    exe="$(basename "$(readlink "/proc/$pid/exe" 2> /dev/null || echo unknown)")"
    exe="${exe% (deleted)}"  # the binary was rebuilt while it runs
    role="${exe#truav-}"
    if [[ "$exe" == truav-actor ]]; then
      role="actor-$(tr '\0' ' ' < "/proc/$pid/cmdline" | sed -n 's/.*--actor-id \([0-9]*\).*/\1/p')"
    fi
    rss=$(awk '/^VmRSS:/ { print $2 }' "/proc/$pid/status" 2> /dev/null || echo 0)
    threads=$(awk '/^Threads:/ { print $2 }' "/proc/$pid/status" 2> /dev/null || echo 0)
    fds=$(ls "/proc/$pid/fd" 2> /dev/null | wc -l)
    echo "$t,$pid,$role,$rss,$threads,$fds" >> "$RUN/soak.csv"
  done
  if ((t % 60 < 10)); then
    rows=0
    [[ -f "$RUN/run/metrics.csv" ]] && rows=$(($(wc -l < "$RUN/run/metrics.csv") - 1))
    echo "[soak] $((t / 60)) of $MINUTES min: $rows iterations"
  fi
  sleep 10
done

kill -INT "$LAUNCH"
code=0
wait "$LAUNCH" || code=$?
trap - EXIT
echo "[soak] SIGINT: the launcher exited with $code"
status=0
[[ $code -eq 0 ]] || { echo "[soak] FAILED: not a clean stop (exit $code)"; status=1; }
[[ -f "$RUN/run/checkpoint.bin" ]] || { echo "[soak] FAILED: no final checkpoint"; status=1; }

# Per process after warm-up (t >= 120 s): the RSS slope (least squares) and the growth it means
# over the window; threads and descriptors: the most in the window's second half may not exceed
# the most in its first (the learner's update threads come and go within an iteration).
awk -F, -v warm=120 -v mid=$(( (120 + MINUTES * 60) / 2 )) '
  NR == 1 || $1 < warm { next }
  { k = $3; n[k]++; sx[k] += $1; sy[k] += $4; sxx[k] += $1 * $1; sxy[k] += $1 * $4;
    if (!(k in t0) || $1 < t0[k]) t0[k] = $1; if ($1 > t1[k]) t1[k] = $1;
    if (!(k in rss0)) rss0[k] = $4; rss1[k] = $4;
    h = $1 < mid ? 1 : 2; if ($5 > th[k, h]) th[k, h] = $5; if ($6 > fd[k, h]) fd[k, h] = $6 }
  END {
    bad = 0;
    for (k in n) {
      d = n[k] * sxx[k] - sx[k] * sx[k];
      slope = d > 0 ? (n[k] * sxy[k] - sx[k] * sy[k]) / d : 0;  # KB per s
      grow = slope * (t1[k] - t0[k]) / 1024;                      # MB over the window
      printf "[soak] %-10s RSS %6.1f -> %6.1f MB, slope %+7.1f KB/min (%+.2f MB over %d s); most threads %d then %d; most fds %d then %d\n",
             k, rss0[k] / 1024, rss1[k] / 1024, slope * 60, grow, t1[k] - t0[k], th[k, 1], th[k, 2], fd[k, 1], fd[k, 2] | "sort";
      if (grow > 8 || th[k, 2] > th[k, 1] || fd[k, 2] > fd[k, 1]) bad = 1;
    }
    close("sort");
    exit bad;
  }' "$RUN/soak.csv" || { echo "[soak] FAILED: a process grew after warm-up (RSS > 8 MB, or threads or descriptors)"; status=1; }

# Throughput per minute (env steps per second of the iterations that ended in that minute).
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) { if ($i == "wall_time_s") w = i; if ($i == "env_steps") s = i }; next }
         { m = int($w / 60); if (!(m in s0)) { s0[m] = prev_s; w0[m] = prev_w } s1[m] = $s; w1[m] = $w; prev_s = $s; prev_w = $w }
         END { line = "[soak] env steps/s per minute:"; for (m = 0; m in s1; ++m)
                 line = line sprintf(" %.0f", (s1[m] - s0[m]) / (w1[m] - w0[m] > 0 ? w1[m] - w0[m] : 1));
               print line }' "$RUN/run/metrics.csv"
/usr/bin/python3 "$ROOT/deploy/plot_soak.py" "$RUN/soak.csv" "$RUN/run/metrics.csv" "$RUN/soak.png" \
  && echo "[soak] plot: $RUN/soak.png"
exit $status
