#!/usr/bin/env bash
# scripts/run-sim supervises its processes (issue 8). Inside a private network namespace
# (scripts/netns-run), a short pincer run is started and, while it trains:
#   1. rt_controller is SIGKILLed -> expected: restarted by the supervisor within 5 s, the host
#      reconnects in a new session (no host restart), training goes on;
#   2. host_learner is SIGKILLed  -> expected: restarted within 5 s, resumes from its checkpoint;
# and the run still ends by itself (exit 0) with every policy step done and no reset used.
# Bounded: the run is 1500 steps; every wait has a deadline.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
[ "${MTRF_IN_NETNS:-0}" = 1 ] || { echo "SKIP: not inside scripts/netns-run"; exit 0; }
run="$(mktemp -d)/run"
out="$(dirname "$run")/run-sim.out"
fail() { echo "FAIL: $*" >&2; echo "--- run-sim output:" >&2; tail -n 40 "$out" >&2; exit 1; }
# wait_for FILE PATTERN SECONDS [FROM_LINE]: waits until FILE has a line matching PATTERN.
wait_for() {
  local deadline=$((SECONDS + $3)) from="${4:-1}"
  while [ $SECONDS -lt $deadline ]; do
    tail -n +"$from" "$1" 2>/dev/null | grep -q -- "$2" && return 0
    kill -0 "$sim_pid" 2>/dev/null || fail "run-sim exited early while waiting for '$2'"
    sleep 0.2
  done
  fail "no '$2' in $1 within $3 s"
}
lines() { wc -l <"$1"; }

"$root/scripts/run-sim" --stack processes --steps 1500 --run-dir "$run" --eval-trials 0 --no-render \
  -- --random-steps 50 --checkpoint-every 100 --sac-config \
  "$root/tests/integration/fixtures/small_sac.yaml" >"$out" 2>&1 &
sim_pid=$!
wait_for "$out" "train: step 200/" 120

# 1. The controller dies.
mark=$(lines "$out")
kill -KILL "$(cat "$run/pids/rt_controller.pid")"
wait_for "$out" "rt_controller exited (137); restarting it" 5 "$mark"
wait_for "$out" "waiting up to" 30 "$mark"
wait_for "$out" "pincer0 session" 90 "$mark"
mark=$(lines "$out")
wait_for "$out" "train: step " 60 "$mark"

# 2. The host dies.
mark=$(lines "$out")
kill -KILL "$(cat "$run/pids/host_learner.pid")"
wait_for "$out" "host_learner exited (137); restarting it" 5 "$mark"
wait_for "$out" "resumed from" 30 "$mark"

deadline=$((SECONDS + 300))
while kill -0 "$sim_pid" 2>/dev/null; do
  [ $SECONDS -lt $deadline ] || { kill -TERM "$sim_pid"; fail "run did not end within 300 s"; }
  sleep 0.5
done
wait "$sim_pid" || fail "run-sim exited with $?"
last="$(grep '"type": "summary"' "$run/metrics.jsonl" | tail -n 1)"
echo "$last" | grep -q '"env_step": 1500' || fail "last summary is not at step 1500: $last"
grep '"resets_used"' "$run/metrics.jsonl" | grep -v '"resets_used": 0' && fail "a reset was used"
echo "$last" | grep -q '"reconnects": 0' && fail "the host did not count its reconnect: $last"
echo "PASS: controller and host restarted, run completed ($last)"
