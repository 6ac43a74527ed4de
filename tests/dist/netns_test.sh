#!/usr/bin/env bash
# truav across hosts, on one machine: the learner in one Linux network namespace, two actors in
# two others, each namespace a host with one veth link to a bridge (a switch in a namespace of
# its own). Cyclone DDS runs with unicast discovery to the three hosts' addresses, configured from
# deploy/cyclonedds-multihost.xml.example with only the addresses replaced, so the test proves
# that example. Everything it creates is named after its pid and removed afterwards, also on
# failure; it addresses only its own private test subnet 10.213.0.0/24 inside its namespaces.
#
# Usage: tests/dist/netns_test.sh <truav-learner> <truav-actor> [scenario...]
# Scenarios (default: all, in this order):
#   learn      training completes and learns (the learning test's thresholds), audit clean
#   loss       10 % of UDP datagrams dropped on every link (nftables): N iterations complete,
#              audit clean, throughput reported
#   partition  one actor's link down for 15 s: the learner goes on with the other actor (lag
#              bound 0: each iteration from segments of the current policy only), and the cut-off
#              actor rejoins when the link returns
#   resume     the learner SIGKILLed and resumed in its namespace gets the remote actors back
#   secure     20 iterations with DDS Security on (deploy/security/make_identities.sh): every
#              process authenticated, data encrypted, audit clean
# Exits 77 (ctest: skipped), saying why, without root or network namespaces.
set -euo pipefail
if [[ $# -lt 2 ]]; then
  echo "usage: $0 <truav-learner> <truav-actor> [learn|loss|partition|resume|secure ...]" >&2
  exit 2
fi
LEARNER="$1"
ACTOR="$2"
shift 2
SCENARIOS=("$@")
[[ ${#SCENARIOS[@]} -gt 0 ]] || SCENARIOS=(learn loss partition resume secure)
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
SKIP=77
skip() { echo "netns_test: skipped: $*"; exit $SKIP; }
[[ $(id -u) -eq 0 ]] || skip "needs root (network namespaces, veth links, nftables)"
for tool in ip nft timeout; do
  command -v "$tool" > /dev/null || skip "$tool is missing (Debian packages iproute2, nftables)"
done

# Namespaces of an earlier run whose script is gone (killed by a timeout before its cleanup):
# removed with their processes.
for stale in $(ip netns list 2> /dev/null | awk '{ print $1 }' | grep -E '^tv[0-9]+-(sw|l|a1|a2)$' || true); do
  owner="${stale#tv}"
  owner="${owner%%-*}"
  if ! kill -0 "$owner" 2> /dev/null; then
    for pid in $(ip netns pids "$stale" 2> /dev/null); do kill -9 "$pid" 2> /dev/null || true; done
    ip netns del "$stale" 2> /dev/null || true
  fi
done

P="tv$$"
NS_SW="$P-sw"
HOSTS=("$P-l" "$P-a1" "$P-a2")
declare -A ADDR=(["$P-l"]=10.213.0.1 ["$P-a1"]=10.213.0.2 ["$P-a2"]=10.213.0.3)
declare -A PORT=(["$P-l"]=sw-l ["$P-a1"]=sw-a1 ["$P-a2"]=sw-a2)
DOMAIN=80
TAG="netns_$$"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/truav_netns.XXXXXX")"
KEEP_LOGS=0

cleanup() {
  local rc=$?
  for ns in "${HOSTS[@]}" "$NS_SW"; do
    if ip netns list 2> /dev/null | grep -qw "$ns"; then
      for pid in $(ip netns pids "$ns" 2> /dev/null); do kill -9 "$pid" 2> /dev/null || true; done
      ip netns del "$ns" 2> /dev/null || true
    fi
  done
  if [[ $rc -ne 0 && $rc -ne $SKIP ]]; then
    for f in "$WORK"/*.log; do
      [[ -f "$f" ]] || continue
      echo "---- last lines of $(basename "$f")"
      tail -n 15 "$f"
    done
  fi
  rm -rf "$WORK"
  exit $rc
}
trap cleanup EXIT
trap 'exit 1' INT TERM

fail() { echo "netns_test: FAILED: $*" >&2; exit 1; }
say() { echo "netns_test: $*"; }

# ---- the network ---------------------------------------------------------------------------
ip netns add "$NS_SW" 2> /dev/null || skip "cannot create network namespaces here"
ip -n "$NS_SW" link set lo up
ip -n "$NS_SW" link add br0 type bridge
ip -n "$NS_SW" link set br0 up
for ns in "${HOSTS[@]}"; do
  ip netns add "$ns"
  ip -n "$ns" link set lo up
  ip link add h0 netns "$ns" type veth peer name "${PORT[$ns]}" netns "$NS_SW"
  ip -n "$ns" addr add "${ADDR[$ns]}/24" dev h0
  ip -n "$ns" link set h0 up
  ip -n "$NS_SW" link set "${PORT[$ns]}" master br0
  ip -n "$NS_SW" link set "${PORT[$ns]}" up
  # The example with this host's address as interface and the three hosts as peers.
  sed -e "s/192\.168\.1\.10/${ADDR[$P-l]}/g; s/192\.168\.1\.11/${ADDR[$P-a1]}/g" \
      -e "s/192\.168\.1\.12/${ADDR[$P-a2]}/g" \
      -e "s|<NetworkInterface address=\"[0-9.]*\"/>|<NetworkInterface address=\"${ADDR[$ns]}\"/>|" \
      "$ROOT/deploy/cyclonedds-multihost.xml.example" > "$WORK/$ns.xml"
done
say "hosts ${HOSTS[*]} on bridge $NS_SW (10.213.0.1-3)"

# ---- the processes -------------------------------------------------------------------------
LEARNER_PID=""
declare -A ACTOR_PID=()
SECURITY=""  # a directory of make_identities.sh: each process appends its <Security> file
uri() {  # <namespace> <identity>
  if [[ -n "$SECURITY" ]]; then echo "file://$WORK/$1.xml,file://$SECURITY/$2.xml"
  else echo "file://$WORK/$1.xml"; fi
}
start_learner() {  # <config> <run dir> [--resume]
  mkdir -p "$2"
  ip netns exec "$P-l" env CYCLONEDDS_URI="$(uri "$P-l" learner)" "$LEARNER" --config "$1" \
    --run-dir "$2" --domain "$DOMAIN" --tag "$TAG" --record-segments ${3:-} \
    >> "$WORK/learner.log" 2>&1 &
  LEARNER_PID=$!
}
start_actor() {  # <id> <config>
  local ns="$P-a$1"
  ip netns exec "$ns" env CYCLONEDDS_URI="$(uri "$ns" "actor-$1")" "$ACTOR" --config "$2" \
    --actor-id "$1" --domain "$DOMAIN" --tag "$TAG" >> "$WORK/actor$1.log" 2>&1 &
  ACTOR_PID[$1]=$!
}
stop_all() {
  for pid in "${ACTOR_PID[@]}" $LEARNER_PID; do kill -TERM "$pid" 2> /dev/null || true; done
  for pid in "${ACTOR_PID[@]}" $LEARNER_PID; do wait_exit "$pid" 30 || kill -9 "$pid" 2> /dev/null || true; done
  LEARNER_PID=""
  ACTOR_PID=()
}
# Waits up to <seconds> for <pid> (a child of this shell) to exit and sets EXIT_CODE; fails
# (returns 1) on timeout.
EXIT_CODE=""
# Every time bound below is multiplied by TRUAV_TIME_SCALE (deploy/test.sh sets it for the
# sanitizer builds, whose processes run several times slower).
TIME_SCALE="${TRUAV_TIME_SCALE:-1}"
[[ "$TIME_SCALE" =~ ^[1-9][0-9]*$ ]] || { echo "netns_test: TRUAV_TIME_SCALE must be a positive integer (got '$TIME_SCALE')" >&2; exit 2; }
scaled() { echo $(($1 * TIME_SCALE)); }

wait_exit() {
  local pid="$1" deadline=$((SECONDS + $(scaled "$2")))
  while kill -0 "$pid" 2> /dev/null; do
    if ((SECONDS >= deadline)); then return 1; fi
    sleep 0.2
  done
  EXIT_CODE=0
  wait "$pid" || EXIT_CODE=$?
}
rows() { [[ -f "$1/metrics.csv" ]] && echo $(($(wc -l < "$1/metrics.csv") - 1)) || echo 0; }
wait_rows() {  # <run dir> <rows> <seconds>
  local deadline=$((SECONDS + $(scaled "$3")))
  while (($(rows "$1") < $2)); do
    ((SECONDS < deadline)) || fail "$1: $(rows "$1") of $2 iterations after $(scaled "$3") s"
    kill -0 "$LEARNER_PID" 2> /dev/null || fail "the learner exited"
    sleep 0.5
  done
}
# The audit of <run dir>/segments.csv: no segment used twice, none beyond lag bound 0, and
# <segments> per iteration.
audit() {  # <run dir> <segments per iteration>
  awk -F, -v per="$2" '
    { key = $2 "," $3 "," $4 "," $6; if (key in seen) { print "segment used twice: " key; bad = 1 }
      seen[key] = 1; behind = $1 - 1 - $5;
      if (behind != 0) { print "iteration " $1 ": segment of policy " $5 " (lag bound 0)"; bad = 1 }
      n[$1]++ }
    END { for (i in n) if (n[i] != per) { print "iteration " i ": " n[i] " segments"; bad = 1 }
          exit bad }' "$1/segments.csv" || fail "$1: the audit of segments.csv failed"
}
# Column <name> of metrics.csv, row <n> (1-based; "last" for the last).
metric() {  # <run dir> <name> <n|last>
  awk -F, -v name="$2" -v want="$3" '
    NR == 1 { for (i = 1; i <= NF; ++i) if ($i == name) c = i; next }
    { v = $c } (NR - 1) == want { print v; exit } END { if (want == "last") print v }' \
    "$1/metrics.csv"
}
config_with() {  # <name> <text appended to a config based on netns.pbtxt>
  printf 'base: "%s"\n%s\n' "$ROOT/tests/dist/netns.pbtxt" "$2" > "$WORK/$1.pbtxt"
  echo "$WORK/$1.pbtxt"
}
throughput() {  # <run dir>: env steps per second of wall time, over the whole run
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) { if ($i == "env_steps") s = i; if ($i == "wall_time_s") w = i }; next }
           { steps = $s; wall = $w } END { printf "%.0f", steps / wall }' "$1/metrics.csv"
}

# The learner and both actors on <config>, into <run dir>.
start_run() {  # <config> <run dir>
  start_learner "$1" "$2"
  start_actor 1 "$1"
  start_actor 2 "$1"
}
# A run of <iterations> to its end: the learner exits 0 by itself, every iteration is in
# metrics.csv and the audit is clean.
train_to_end() {  # <scenario> <config> <run dir> <iterations>
  start_run "$2" "$3"
  wait_exit "$LEARNER_PID" 900 || fail "$1: $4 iterations not done in $(scaled 900) s"
  [[ "$EXIT_CODE" == 0 ]] || fail "$1: the learner exited with $EXIT_CODE"
  LEARNER_PID=""
  stop_all
  [[ "$(rows "$3")" == "$4" ]] || fail "$1: $(rows "$3") iterations, expected $4"
  audit "$3" 32
}

# ---- scenarios -----------------------------------------------------------------------------
scenario_learn() {
  local run="$WORK/learn" config="$ROOT/tests/dist/netns.pbtxt"
  train_to_end learn "$config" "$run" 150
  # The learning test's thresholds: the start below 70 steps and a return of 2, the last ten
  # iterations' mean above 115 steps and a return of 9.
  awk -F, '
    NR == 1 { for (i = 1; i <= NF; ++i) { if ($i == "episode_length_mean") l = i; if ($i == "return_mean") r = i }; next }
    NR == 2 { l0 = $l; r0 = $r }
    NR > 141 { L += $l / 10; R += $r / 10 }
    END { printf "netns_test: learn: first iteration length %.1f return %.2f; last 10 length %.1f return %.2f\n", l0, r0, L, R;
          exit !(l0 < 70 && r0 < 2.0 && L > 115 && R > 9.0) }' "$run/metrics.csv" \
    || fail "learn: below the learning test's thresholds"
  say "learn: passed (150 iterations over three hosts, $(throughput "$run") env steps/s)"
}

scenario_loss() {
  for ns in "${HOSTS[@]}"; do
    ip netns exec "$ns" nft -f - << 'EOF'
table inet truav_loss {
  chain input {
    type filter hook input priority 0; policy accept;
    meta l4proto udp numgen random mod 100 < 10 counter drop
  }
}
EOF
  done
  local run="$WORK/loss" config
  config="$(config_with loss 'dist { max_iterations: 20 }')"
  train_to_end loss "$config" "$run" 20
  local dropped=0 n
  for ns in "${HOSTS[@]}"; do
    n="$(ip netns exec "$ns" nft list table inet truav_loss | grep -o 'packets [0-9]*' | grep -o '[0-9]*' | head -1)"
    dropped=$((dropped + ${n:-0}))
    ip netns exec "$ns" nft delete table inet truav_loss
  done
  ((dropped > 0)) || fail "loss: nftables dropped nothing"
  say "loss: passed (20 iterations with 10 % UDP loss on every link, $dropped datagrams dropped," \
      "$(throughput "$run") env steps/s)"
}

scenario_partition() {
  local run="$WORK/partition" config
  config="$(config_with partition 'dist { max_iterations: 100000 }')"
  start_run "$config" "$run"
  wait_rows "$run" 3 300
  ip -n "$NS_SW" link set sw-a2 down
  local cut_at
  cut_at="$(rows "$run")"
  say "partition: actor 2 cut off at iteration $cut_at"
  # The cut lasts past DDS's lease duration (10 s), so that the learner loses actor 2 for good,
  # and until the learner has made two iterations without it (within a scaled bound: a slow build
  # gets the time it needs instead of failing).
  local cut_until=$((SECONDS + 15)) deadline=$((SECONDS + $(scaled 120)))
  while ((SECONDS < cut_until || $(rows "$run") < cut_at + 2)); do
    ((SECONDS < deadline)) \
      || fail "partition: $(($(rows "$run") - cut_at)) iterations without actor 2 in $(scaled 120) s"
    kill -0 "$LEARNER_PID" 2> /dev/null || fail "partition: the learner exited"
    sleep 0.5
  done
  local during=$(($(rows "$run") - cut_at)) cut_s=$((SECONDS - cut_until + 15))
  ip -n "$NS_SW" link set sw-a2 up
  local back_at
  back_at="$(rows "$run")"
  # Actor 2 rejoins: its segments are used again after the link came back.
  local deadline=$((SECONDS + $(scaled 120)))
  until awk -F, -v after="$back_at" '$2 == 2 && $1 > after { found = 1 } END { exit !found }' \
      "$run/segments.csv"; do
    ((SECONDS < deadline)) || fail "partition: actor 2 not back $(scaled 120) s after its link returned"
    kill -0 "${ACTOR_PID[2]}" 2> /dev/null || fail "partition: actor 2 exited"
    sleep 0.5
  done
  local rejoined_at
  rejoined_at="$(rows "$run")"
  stop_all
  audit "$run" 32
  say "partition: passed ($during iterations during the $cut_s s cut; actor 2 back by iteration $rejoined_at)"
}

scenario_resume() {
  local run="$WORK/resume" config
  config="$(config_with resume 'dist { max_iterations: 100000 }')"
  start_run "$config" "$run"
  wait_rows "$run" 6 300
  kill -9 "$LEARNER_PID"
  wait "$LEARNER_PID" 2> /dev/null || true
  local killed_at
  killed_at="$(rows "$run")"
  start_learner "$config" "$run" --resume
  # Both remote actors (not restarted) are used by the resumed learner.
  local deadline=$((SECONDS + $(scaled 180)))
  until awk -F, -v after="$killed_at" '$1 > after + 1 { a[$2] = 1 } END { exit !(1 in a && 2 in a) }' \
      "$run/segments.csv"; do
    ((SECONDS < deadline)) || fail "resume: the resumed learner did not get both actors back in $(scaled 180) s"
    kill -0 "$LEARNER_PID" 2> /dev/null || fail "resume: the resumed learner exited"
    for id in 1 2; do kill -0 "${ACTOR_PID[$id]}" 2> /dev/null || fail "resume: actor $id exited"; done
    sleep 0.5
  done
  stop_all
  # The iterations redone after the resume appear once in metrics.csv, in order.
  awk -F, 'NR > 1 && $1 != NR - 1 { bad = 1 } END { exit bad }' "$run/metrics.csv" \
    || fail "resume: metrics.csv iterations not 1, 2, 3, ... after the resume"
  say "resume: passed (killed at iteration $killed_at; resumed with both actors)"
}

scenario_secure() {
  SECURITY="$WORK/security"
  "$ROOT/deploy/security/make_identities.sh" "$SECURITY" "$DOMAIN" "$TAG" learner actor-1 actor-2 \
    > "$WORK/make_identities.log" 2>&1 || fail "secure: make_identities.sh failed"
  local run="$WORK/secure" config
  config="$(config_with secure 'dist { max_iterations: 20 }')"
  train_to_end secure "$config" "$run" 20
  SECURITY=""
  grep -q "CYCLONEDDS_URI=file://$WORK/$P-l.xml,file://$WORK/security/learner.xml" \
    "$WORK/learner.log" || fail "secure: the learner did not run with its Security file"
  say "secure: passed (20 iterations with DDS Security, $(throughput "$run") env steps/s)"
}

for s in "${SCENARIOS[@]}"; do
  case "$s" in
    learn|loss|partition|resume|secure) : > "$WORK/learner.log"; : > "$WORK/actor1.log"; : > "$WORK/actor2.log"
                                 "scenario_$s" ;;
    *) fail "unknown scenario '$s' (learn, loss, partition, resume, secure)" ;;
  esac
done
say "all passed: ${SCENARIOS[*]}"
