#!/usr/bin/env bash
# scripts/reproduce --quick regenerates every table and plot of docs/results.md and
# docs/performance.md in CI-sized time (issue 9). Behaviour checked, not the learning result
# (a 300-step run learns nothing; docs/results.md has the real runs):
#   - it exits 0 within the test's timeout;
#   - results_table.md has a row per method (mtrf, sac, reset_controller, perturbation) with
#     2 seeds each and 0 resets used in every row;
#   - the comparison plots of grasp (evaluation and training success) and every method's
#     task-frequency plot are non-empty PNGs;
#   - hand_arm.md reports a throughput > 0 and the projection to the paper's budget;
#   - the performance table has the controller cycle, the action-to-torque latency, the
#     lockstep throughput and the training throughput (both stacks) rows.
# Each training run starts its own private network namespace (scripts/run-sim), so this test is
# not itself run inside one.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
out="$(mktemp -d)/reproduce"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$root/scripts/reproduce" --quick --out "$out" >"$out.log" 2>&1 ||
  { tail -n 40 "$out.log" >&2; fail "scripts/reproduce --quick exited $?"; }

table="$out/results_table.md"
for method in mtrf sac reset_controller perturbation; do
  row=$(grep -m1 "^| $method | " "$table") || fail "no row for $method in $table"
  seeds=$(echo "$row" | cut -d'|' -f3 | tr -d ' ')
  resets=$(echo "$row" | awk -F'|' '{print $(NF-1)}' | tr -d ' ')
  [ "$seeds" = 2 ] || fail "$method: $seeds seeds, expected 2"
  [ "$resets" = 0 ] || fail "$method: $resets resets used, expected 0"
  png="$out/img/pincer_task_frequency_$method.png"
  [ -s "$png" ] || fail "missing $png"
done
[ -s "$out/img/pincer/success_grasp.png" ] || fail "missing the grasp comparison plot"
[ -s "$out/img/pincer/training_grasp.png" ] || fail "missing the grasp training-success plot"
[ -s "$out/img/basketball_success.png" ] || fail "missing the basketball success plot"
grep -Eq "= [0-9]+\.[0-9] steps/s" "$out/hand_arm.md" || fail "no throughput in hand_arm.md"
grep -q "M steps takes" "$out/hand_arm.md" || fail "no projection in hand_arm.md"
perf="$out/perf/performance_table.md"
for figure in "controller cycle compute, 23 joints" "LCM action-to-torque latency" \
  "lockstep full stack vs raw mj_step" "training throughput, pincer, in-process stack" \
  "training throughput, pincer, processes stack"; do
  grep -q "$figure" "$perf" || fail "no '$figure' row in $perf"
done
echo "ok: $(grep -c '^| ' "$table") table rows, $(ls "$out"/img/*.png "$out"/img/pincer/*.png | wc -l) plots"
rm -rf "$(dirname "$out")"
