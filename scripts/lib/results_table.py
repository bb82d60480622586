#!/usr/bin/env python3
"""Tables of docs/results.md from training run folders (config.json + metrics.jsonl).

  results_table.py pincer RUN_DIR...   final evaluation per method and task (mean and range over
                                       the seeds), training success over the last phases, resets
  results_table.py ablation RUN_DIR... the same tables with one row per configuration: the run
                                       folder's name without its "-sSEED" (scripts/reproduce
                                       --ablation names them so)
  results_table.py hand RUN_DIR        a hand-arm run: steps, wall time, throughput, success per
                                       task, projected time to the paper's budget on this machine

Evaluation is the newest "eval" line of each task (host_learner eval, the paper's protocol);
a task a method trains no policy for has none and is shown as "no policy", as is a task with no
archived start state to evaluate from (no trial).
"""
import json
import os
import statistics
import sys

PAPER_BUDGET_STEPS = (3_500_000, 4_000_000)
LAST_PHASES = 20
PINCER_CYCLE = ("grasp", "fill_drawer", "pull_open")  # training success: over each task's last N phases


def read_run(run):
    with open(os.path.join(run, "config.json")) as f:
        config = json.load(f)
    lines = []
    with open(os.path.join(run, "metrics.jsonl")) as f:
        for line in f:
            line = line.strip()
            if line:
                lines.append(json.loads(line))
    return config, lines


def final_eval(lines):
    """task -> (rate, successes, trials) of the newest eval line per task."""
    out = {}
    for r in lines:
        if r.get("type") == "eval" and r.get("trials", 0) > 0:
            out[r["task"]] = (r["rate"], r["successes"], r["trials"])
    return out


def phase_outcomes(lines):
    """task -> [(1.0 if the phase ended in success else 0.0, env_step)] in run order."""
    per_task = {}
    for r in lines:
        if r.get("type") == "phase":
            per_task.setdefault(r["task"], []).append((1.0 if r["success"] else 0.0, r["env_step"]))
    return per_task


def training_success(lines):
    """task -> success fraction over its last LAST_PHASES phases."""
    return {t: statistics.fmean(x for x, _ in v[-LAST_PHASES:])
            for t, v in phase_outcomes(lines).items()}


def training_record(lines):
    """task -> (phases that ended in success, phases, best success fraction over LAST_PHASES
    consecutive phases of the task or None when it had fewer, env_step at the end of that best
    window)."""
    out = {}
    for task, v in phase_outcomes(lines).items():
        best, at = None, None
        for end in range(LAST_PHASES, len(v) + 1):
            rate = statistics.fmean(x for x, _ in v[end - LAST_PHASES:end])
            if best is None or rate > best:
                best, at = rate, v[end - 1][1]
        out[task] = (int(sum(x for x, _ in v)), len(v), best, at)
    return out


def resets_and_steps(lines):
    """(resets used, environment steps, wall seconds of training over every process of the run).

    elapsed_s counts from each host process's start: a resumed run starts again from 0, so the
    wall time is the sum of each process's last elapsed_s."""
    resets, steps, finished, current = 0, 0, 0.0, 0.0
    for r in lines:
        if r.get("type") in ("phase", "summary"):
            resets = max(resets, r.get("resets_used", 0))
        if r.get("type") == "summary":
            if r["elapsed_s"] < current:  # a new host process (resume)
                finished += current
            steps, current = r["env_step"], r["elapsed_s"]
    return resets, steps, finished + current


def spread(values):
    if not values:
        return "no policy / no trial"
    mean = statistics.fmean(values)
    return f"{mean:.2f} [{min(values):.2f}, {max(values):.2f}]"


def configuration_name(run):
    """The run folder's name without its seed suffix: mtrf_share_data-s2 -> mtrf_share_data."""
    name = os.path.basename(os.path.normpath(run))
    stem, _, seed = name.rpartition("-s")
    return stem if stem and seed.isdigit() else name


def pincer(runs, label="method"):
    """label: "method" groups the runs by their method, "configuration" by configuration_name."""
    by_method = {}
    for run in runs:
        config, lines = read_run(run)
        key = config["method"] if label == "method" else configuration_name(run)
        by_method.setdefault(key, []).append((config, lines))
    # The cycle's tasks; a baseline's own helpers (reset, perturb) are not part of the claim.
    family_tasks = list(PINCER_CYCLE)
    print("Final evaluation success rate per task: mean [min, max] over seeds (successes/trials "
          "per seed in the last table).\n")
    print(f"| {label} | seeds | env steps per seed | " + " | ".join(family_tasks) +
          " | resets used |")
    print("|---|---|---|" + "---|" * len(family_tasks) + "---|")
    for method, items in by_method.items():
        cells = []
        for task in family_tasks:
            rates = [final_eval(lines)[task][0] for _, lines in items if task in final_eval(lines)]
            cells.append(spread(rates))
        resets = sum(resets_and_steps(lines)[0] for _, lines in items)
        steps = sorted({resets_and_steps(lines)[1] for _, lines in items})
        print(f"| {method} | {len(items)} | {', '.join(map(str, steps))} | " + " | ".join(cells) +
              f" | {resets} |")
    print(f"\nTraining success over each task's last {LAST_PHASES} phases (phases the task graph "
          "chose), mean over seeds:\n")
    print(f"| {label} | " + " | ".join(family_tasks) + " |")
    print("|---|" + "---|" * len(family_tasks))
    for method, items in by_method.items():
        cells = []
        for task in family_tasks:
            v = [training_success(lines)[task] for _, lines in items if task in training_success(lines)]
            cells.append(f"{statistics.fmean(v):.2f}" if v else "not practised")
        print(f"| {method} | " + " | ".join(cells) + " |")
    print(f"\nPer seed, training: phases of the task that ended in success / phases of it, the "
          f"success over its last {LAST_PHASES} phases, and (in brackets) the best success over "
          f"{LAST_PHASES} consecutive phases of the task with the step it was reached at:\n")
    print(f"| {label} | seed | " + " | ".join(family_tasks) + " |")
    print("|---|---|" + "---|" * len(family_tasks))
    for method, items in by_method.items():
        for config, lines in sorted(items, key=lambda x: x[0]["seed"]):
            rec = training_record(lines)
            last = training_success(lines)
            cells = []
            for t in family_tasks:
                if t not in rec:
                    cells.append("not practised")
                    continue
                n, total, best, at = rec[t]
                cells.append(f"{n}/{total}, {last[t]:.2f}" +
                             (f" [{best:.2f} at {at}]" if best else ""))
            print(f"| {method} | {config['seed']} | " + " | ".join(cells) + " |")
    print("\nPer seed (final evaluation successes/trials per task):\n")
    print(f"| {label} | seed | " + " | ".join(family_tasks) + " | steps/s |")
    print("|---|---|" + "---|" * len(family_tasks) + "---|")
    for method, items in by_method.items():
        for config, lines in sorted(items, key=lambda x: x[0]["seed"]):
            ev = final_eval(lines)
            cells = [f"{ev[t][1]}/{ev[t][2]}" if t in ev else "—" for t in family_tasks]
            _, steps, elapsed = resets_and_steps(lines)
            rate = steps / elapsed if elapsed > 0 else 0.0
            print(f"| {method} | {config['seed']} | " + " | ".join(cells) + f" | {rate:.1f} |")


def hand(run):
    config, lines = read_run(run)
    resets, steps, elapsed = resets_and_steps(lines)
    rate = steps / elapsed if elapsed > 0 else 0.0
    print(f"Hand-arm family `{config.get('family', '?')}`, method {config['method']}, seed "
          f"{config['seed']}: {steps} environment steps in {elapsed:.0f} s = {rate:.1f} steps/s "
          f"(lockstep, SAC updates included), resets used: {resets}.\n")
    print("| task | phases | training success, last %d phases | final evaluation |" % LAST_PHASES)
    print("|---|---|---|---|")
    phases = {t: len(v) for t, v in phase_outcomes(lines).items()}
    ts, ev = training_success(lines), final_eval(lines)
    for task in phases:
        e = f"{ev[task][1]}/{ev[task][2]}" if task in ev else "—"
        print(f"| {task} | {phases[task]} | {ts[task]:.2f} | {e} |")
    if rate > 0:
        lo, hi = (b / rate / 86400.0 for b in PAPER_BUDGET_STEPS)
        print(f"\nAt this rate the paper's budget of {PAPER_BUDGET_STEPS[0] / 1e6:.1f}-"
              f"{PAPER_BUDGET_STEPS[1] / 1e6:.1f} M steps takes {lo:.1f}-{hi:.1f} days on this "
              "machine.")


def main():
    if len(sys.argv) < 3 or sys.argv[1] not in ("pincer", "ablation", "hand"):
        sys.exit(__doc__)
    if sys.argv[1] == "pincer":
        pincer(sys.argv[2:])
    elif sys.argv[1] == "ablation":
        pincer(sys.argv[2:], label="configuration")
    else:
        hand(sys.argv[2])


if __name__ == "__main__":
    main()
