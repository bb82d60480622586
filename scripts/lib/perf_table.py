#!/usr/bin/env python3
"""Turns scripts/perf's perf.jsonl (one {"item": BENCH, ...} object per line) and the bus budget
that `rt_controller --check-config` printed into the Markdown table of docs/performance.md.

  perf_table.py PERF_JSONL BUS_BUDGET_TXT > table.md

A figure a benchmark did not produce is shown as "not measured" with the reason when known.
"""
import json
import re
import sys


def load(path):
    rows = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if line:
                rows.append(json.loads(line))
    return rows


def pick(rows, item, **match):
    for r in rows:
        if r.get("item") == item and all(r.get(k) == v for k, v in match.items()):
            return r
    return None


def us(x):
    return "n/a" if x is None else f"{x:.1f}"


def main():
    rows = load(sys.argv[1])
    budget = open(sys.argv[2]).read() if len(sys.argv) > 2 else ""
    out = ["| figure | value | measured by |", "|---|---|---|"]

    def add(figure, value, how):
        out.append(f"| {figure} | {value} | {how} |")

    for config in ("steady", "new_target"):
        r = pick(rows, "controller_cycle", config=config)
        if r:
            add(f"controller cycle compute, 23 joints, {config.replace('_', ' ')} (p50 / p99 / max µs)",
                f"{us(r['p50_us'])} / {us(r['p99_us'])} / {us(r['max_us'])}",
                "`mtrf_bench_controller_cycle` (real Controller, loopback firmware, MuJoCo gravity)")
    ctrl = pick(rows, "rt_jitter", source="rt_controller")
    cyc = pick(rows, "rt_jitter", source="cyclictest")
    if ctrl and cyc:
        add("RT wake-up latency, controller vs cyclictest (p50 / p99 / max µs)",
            f"{us(ctrl['p50_us'])} / {us(ctrl['p99_us'])} / {us(ctrl['max_us'])} vs "
            f"{us(cyc['p50_us'])} / {us(cyc['p99_us'])} / {us(cyc['max_us'])}",
            f"`scripts/rt-jitter` ({ctrl['seconds']:.0f} s each, SCHED_FIFO 80)")
    for config in ("steady", "new_target_moving", "new_target_near_stop"):
        r = pick(rows, "limiter", config=config)
        if r:
            add(f"limiter update, 23 joints, {config.replace('_', ' ')} (mean / p99 µs)",
                f"{r['mean_us']:.2f} / {r['p99_us']:.2f}", "`mtrf_bench_limiter`")
    for r in rows:
        if r.get("item") == "can_codec":
            add(f"CAN codec: {r['name']} ({r['time_unit']})", f"{r['ns']:.0f}",
                "`mtrf_bench_can_codec` (Google Benchmark)")
    for m in re.finditer(r"^(\S+)\s+(\S+)\s+(can_fd|classic)\s.*?(\d+\.\d+)%\s+(\w+)\s*$", budget,
                         re.M):
        add(f"bus load budget, bus {m.group(1)} ({m.group(2)}, {m.group(3)})",
            f"{m.group(4)} % (worst case, stuff bits)", "`rt_controller --check-config`")
    lat = pick(rows, "action_latency")
    if lat:
        for bus, fraction in lat.get("bus_load_median", {}).items():
            add(f"bus load measured, bus {bus}", f"{100 * fraction:.1f} %",
                "CTRL_STATUS bus_load (median), during `mtrf_bench_action_latency`")
        add("LCM action-to-torque latency, realtime, HMAC on (p50 / p99 / max µs)",
            f"{us(lat['p50_us'])} / {us(lat['p99_us'])} / {us(lat['max_us'])}"
            f" ({lat['actions']} actions, {lat['lost']} lost)",
            "`mtrf_bench_action_latency` in `scripts/netns-run` (publish to the end of the cycle "
            "that wrote its torques)")
    for r in rows:
        if r.get("item") == "sim_throughput" and "scene" in r:
            add(f"lockstep full stack vs raw mj_step, {r['scene']}",
                f"{r['raw_steps_per_s']:.0f} raw steps/s, {r['policy_steps_per_s']:.1f} policy "
                f"steps/s, cost ratio {r['cost_ratio']:.2f}",
                "`mtrf_bench_sim_throughput` (sim + virtual bus + controller at 1 kHz, trivial host)")
    for r in rows:
        if r.get("item") == "training_throughput" and "stack" in r:
            def fig(x, fmt):
                return "-" if x is None else format(x, fmt)
            ms = r["step_ms"]
            add(f"training throughput, {r['family']}, {r['stack']} stack: steps/s (update alone, "
                f"stack alone; ratio to the smaller)",
                f"{fig(r['steps_per_s'], '.1f')} ({fig(r['update_only_per_s'], '.0f')}, "
                f"{fig(r['stack_only_per_s'], '.0f')}; {fig(r['ratio'], '.2f')}); per step "
                f"{fig(ms['robot'], '.2f')} ms robot, {fig(ms['update'], '.2f')} ms update, "
                f"{fig(ms['other'], '.2f')} ms other; checkpoint {fig(r['checkpoint_ms'], '.0f')} "
                f"ms, evaluation pass {fig(r['eval_s_per_pass'], '.1f')} s",
                "`mtrf_bench_training_throughput` in `scripts/netns-run` (MTRF, one update per "
                "step, 256x256 batch 256, 1 thread)")
    for r in rows:
        if r.get("item") == "shm_bus" and r.get("bench") == "shm_bus_roundtrip":
            add("ShmBus round trip between processes (p50 µs)", us(r["rtt_us_p50"]),
                "`mtrf_bench_shm_bus`")
    for r in rows:
        if r.get("item") == "sac_update" and "ratio" in r:
            ours = pick(rows, "sac_update", engine="mtrf_sac", hidden=r["hidden"], batch=r["batch"],
                        threads=r["threads"])
            torch = pick(rows, "sac_update", engine="pytorch", hidden=r["hidden"], batch=r["batch"],
                         threads=r["threads"])
            if ours and torch:
                add(f"SAC updates/s, {r['hidden']}x{r['hidden']} batch {r['batch']}, "
                    f"{r['threads']} thread(s): ours vs PyTorch {torch.get('version', '')}",
                    f"{ours['updates_per_s']:.0f} vs {torch['updates_per_s']:.0f} "
                    f"(x{r['updates_per_s_ratio']:.2f})",
                    "`bench/sac_update/compare_pytorch.py` (alternating runs, medians)")
    if not any(r.get("item") == "sac_update" and r.get("engine") == "pytorch" for r in rows):
        add("SAC updates/s vs PyTorch", "not measured: python3-torch missing",
            "`bench/sac_update/compare_pytorch.py`")
    start, end = pick(rows, "machine", when="start"), pick(rows, "machine", when="end")
    if start and end:
        out.insert(0, f"One run of `scripts/perf` on {start['date']}: {start['cpus']} CPUs, kernel "
                      f"{start['kernel']}, load average {start['loadavg_1m']} at the start and "
                      f"{end['loadavg_1m']} at the end.\n")
    print("\n".join(out))


if __name__ == "__main__":
    main()
