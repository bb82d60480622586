#!/usr/bin/env bash
# A 2-minute soak: scripts/soak runs training (sim_bridge + rt_controller + host_learner train
# with the soak's fault policy) inside this private network namespace under a random fault
# schedule (seed SOAK_SEED, default 1) on family SOAK_FAMILY (default pincer_arm), realtime, or
# lockstep with SOAK_LOCKSTEP=1 (2 minutes of robot time), and judges it from its LCM log.
# Expected: exit 0 and a summary with violations == 0 (no measured position beyond its hard
# range, no |torque| beyond its limit), lost_transitions == 0, resets_used == 0, at least 3
# faults injected and every one "ok" (the documented reaction within its deadline, then
# reset_fault -> IDLE -> a new session RUNNING), and each process's RSS recorded. Realtime: the
# controller's cycles within 10 % of the wall time at 1 kHz; FAULTs nobody injected (this VM's
# scheduling stalls) must each be back in RUNNING within 60 s. Lockstep: at least 1000 cycles
# per second of training, and no FAULT nobody injected (the sim waits for the controller: there
# are no stalls). Bounded: the soak stops itself; `timeout` guards the rest.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
[ "${MTRF_IN_NETNS:-0}" = 1 ] || { echo "SKIP: not inside scripts/netns-run"; exit 0; }
command -v python3 >/dev/null || { echo "SKIP: python3 (reads the JSON summary) missing"; exit 0; }
for exe in sim_bridge rt_controller host_learner soak_tool; do
  [ -x "$BUILD_DIR/bin/$exe" ] || { echo "FAIL: $BUILD_DIR/bin/$exe not built" >&2; exit 1; }
done
work="$(mktemp -d)"
run="$work/run"
seed="${SOAK_SEED:-1}"
family="${SOAK_FAMILY:-pincer_arm}"
mode=()
[ "${SOAK_LOCKSTEP:-0}" = 1 ] && mode=(--lockstep)
set +e
timeout 330 "$root/scripts/soak" --minutes 2 "${mode[@]}" --family "$family" --run-dir "$run" \
  --seed "$seed" >"$work/summary.json" 2>"$work/soak.err"
rc=$?
set -e
tail -n 8 "$work/soak.err" >&2
[ -s "$work/summary.json" ] || { echo "FAIL: no summary (exit $rc)" >&2; exit 1; }
cat "$work/summary.json"
[ "$rc" -eq 0 ] || { echo "FAIL: scripts/soak exited $rc" >&2; exit 1; }
python3 - "$work/summary.json" "$run/soak_summary.json" "${SOAK_LOCKSTEP:-0}" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
lockstep = sys.argv[3] == "1"
assert s == json.load(open(sys.argv[2])), "stdout and RUN_DIR/soak_summary.json differ"
problems = []
def need(cond, what):
    if not cond:
        problems.append(what)
for key in ("minutes", "cycles", "overruns", "faults_injected", "faults", "unplanned_faults",
            "violations", "transitions_committed", "lost_transitions", "resets_used",
            "rss_kb_start", "rss_kb_end"):
    need(key in s, "key %s missing" % key)
need(s["violations"] == 0, "violations = %s: %s" % (s["violations"], s.get("violation_examples")))
need(s["lost_transitions"] == 0, "lost_transitions = %s" % s["lost_transitions"])
need(s["resets_used"] == 0, "resets_used = %s" % s["resets_used"])
need(s["faults_injected"] >= 3, "only %s faults injected" % s["faults_injected"])
need(len(s["faults"]) == s["faults_injected"], "a planned fault was never injected")
for f in s["faults"]:
    for key in ("kind", "time_s", "expected", "observed", "deadline_ms", "ok"):
        need(key in f, "fault key %s missing" % key)
    need(f["ok"] is True, "%s at %s s: expected %s; observed %s" % (f["kind"], f["time_s"], f["expected"], f["observed"]))
# A fault injected and over while an earlier FAULT held the robot is "masked" (ok: nothing to
# react to); at least two must have been judged on a reaction of their own.
need(sum(1 for f in s["faults"] if not f["masked"]) >= 2, "fewer than 2 faults judged unmasked")
need(s["transitions_committed"] > 0, "nothing was learned")
if lockstep:
    # Robot time is at least the training time (FAULTs and recoveries add to it).
    need(s["cycles"] >= 1000 * 60 * s["minutes"], "cycles %s for %s min of training" % (s["cycles"], s["minutes"]))
    need(len(s["unplanned_faults"]) == 0, "FAULTs nobody injected in lockstep: %s" % s["unplanned_faults"])
else:
    # 1 kHz for the run's wall time, minus start-up: the RT loop ran (and was counted) throughout.
    need(abs(s["cycles"] - 1000 * s["wall_s"]) < 0.1 * 1000 * s["wall_s"],
         "cycles %s for %s s of wall time" % (s["cycles"], s["wall_s"]))
for when in ("rss_kb_start", "rss_kb_end"):
    for p in ("sim_bridge", "rt_controller", "host_learner"):
        need(isinstance(s[when].get(p), int) and s[when][p] > 0, "%s.%s not recorded" % (when, p))
for u in s["unplanned_faults"]:
    need(len(u["codes"]) > 0, "an unplanned FAULT without a code")
    need(u["ok"] is True, "an unplanned FAULT at %s s not back in RUNNING within 60 s" % u["time_s"])
if problems:
    print("FAIL: " + "; ".join(problems), file=sys.stderr)
    sys.exit(1)
print("PASS: %d faults injected, all ok; %d unplanned (%s); %d cycles, %d overruns; %d transitions, none lost"
      % (s["faults_injected"], len(s["unplanned_faults"]),
         ", ".join("+".join(u["codes"]) for u in s["unplanned_faults"]) or "none",
         s["cycles"], s["overruns"], s["transitions_committed"]))
PY
rm -rf "$work"
