# shellcheck shell=bash
# Process supervision for sim runs (scripts/run-sim), the same policy as the systemd units of the
# robot PC and the host (config/systemd/, docs/operations.md): a process that dies is restarted
# after a back-off (1 s, doubling, at most 30 s); a process that dies SUPERVISE_MAX_CRASHES times
# within SUPERVISE_WINDOW_S seconds is not restarted again and the run is stopped with a message.
# Each supervised process's current PID is in $SUPERVISE_PID_DIR/<name>.pid (for operators and the
# kill tests). Source after lib/common.sh; the caller traps USR1 to stop the run.

SUPERVISE_MAX_CRASHES="${SUPERVISE_MAX_CRASHES:-5}"
SUPERVISE_WINDOW_S="${SUPERVISE_WINDOW_S:-120}"
SUPERVISE_PID_DIR="${SUPERVISE_PID_DIR:-/tmp}"
SUPERVISE_MAIN_PID=$$

# supervise_crashed NAME RC: records a crash; returns 1 when the window's budget is spent.
# Uses the caller's array `crash_times`.
supervise_crashed() {
  local now t kept=()
  now=$(date +%s)
  for t in "${crash_times[@]}"; do
    [ $((now - t)) -lt "$SUPERVISE_WINDOW_S" ] && kept+=("$t")
  done
  kept+=("$now")
  crash_times=("${kept[@]}")
  if [ "${#crash_times[@]}" -ge "$SUPERVISE_MAX_CRASHES" ]; then
    mtrf_log "$1 died $SUPERVISE_MAX_CRASHES times within ${SUPERVISE_WINDOW_S} s (last exit $2): not restarting it; stopping the run"
    return 1
  fi
  return 0
}

# supervise_backoff: doubles the caller's `delay` (seconds), at most 30.
supervise_backoff() {
  delay=$((delay * 2 > 30 ? 30 : delay * 2))
}

# supervise NAME LOG CMD...: runs CMD in the background (stderr appended to LOG) and restarts it
# whenever it exits, until the supervisor gets SIGTERM. Appends the supervisor's PID to `pids`.
supervise() {
  local name="$1" log="$2"
  shift 2
  (
    set +e  # a child's failure is what this loop handles, not a reason to exit
    child=""
    trap '[ -n "$child" ] && kill -TERM "$child" 2>/dev/null; [ -n "$child" ] && wait "$child"; exit 0' TERM INT
    crash_times=()
    delay=1
    while :; do
      "$@" 2>>"$log" &
      child=$!
      echo "$child" >"$SUPERVISE_PID_DIR/$name.pid"
      wait "$child"
      rc=$?
      if ! supervise_crashed "$name" "$rc"; then
        kill -USR1 "$SUPERVISE_MAIN_PID" 2>/dev/null
        exit 1
      fi
      mtrf_log "$name exited ($rc); restarting it in ${delay} s"
      sleep "$delay"
      supervise_backoff
    done
  ) &
  pids+=($!)
}
