#!/usr/bin/env python3
"""Runs bench_sac_update (the C++ engine) and the same SAC update in PyTorch, same sizes and thread
counts, and prints JSON lines: one per engine and configuration, then one ratio line each.

PyTorch is a benchmark-only dependency (Debian's python3-torch, for /usr/bin/python3). It is
measured at its best: OpenBLAS (libopenblas0-pthread) as the BLAS, OPENBLAS_NUM_THREADS and
torch.set_num_threads equal to the thread count, OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE unset for
the PyTorch process only, critic weights frozen during the actor loss (no wasted gradients),
fused foreach Polyak update. Without torch the script runs the C++ benchmark, says it skipped
PyTorch and exits 0.

  bench/sac_update/compare_pytorch.py [--bench PATH] [--seconds S | --long] [--threads 1 2]
                                      [--rounds 3] [--configs 256x256/256 512x512/1024]

The engines alternate --rounds times per configuration (same machine load for both); each printed
figure is the median of its rounds, with the individual runs beside it.
"""
import argparse
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import time

OBS, ACT = 60, 22
DEFAULT_CONFIGS = ["256x256/256", "512x512/1024"]
SYSTEM_PYTHON = "/usr/bin/python3"


def parse_config(spec):
    widths, batch = spec.split("/")
    return [int(w) for w in widths.split("x")], int(batch)


def find_bench(explicit):
    if explicit:
        return explicit
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(os.path.dirname(here))
    candidates = [os.environ.get("BUILD_DIR", ""), "build", "build-sac"]
    for build in candidates:
        if not build:
            continue
        path = os.path.join(build if os.path.isabs(build) else os.path.join(root, build),
                            "bench", "sac_update", "bench_sac_update")
        if os.access(path, os.X_OK):
            return path
    found = shutil.which("bench_sac_update")
    if found:
        return found
    sys.exit("bench_sac_update not found: build it (cmake --build $BUILD_DIR --target "
             "bench_sac_update) or pass --bench PATH")


def torch_python():
    """The interpreter that can import torch, or None."""
    for exe in [sys.executable, SYSTEM_PYTHON]:
        if exe and os.access(exe, os.X_OK):
            ok = subprocess.run([exe, "-c", "import torch"], stdout=subprocess.DEVNULL,
                                stderr=subprocess.DEVNULL).returncode == 0
            if ok:
                return exe
    return None


# ----------------------------------------------------------------------------- PyTorch worker
def torch_worker(hidden, batch, threads, seconds):
    import torch
    from torch import nn

    torch.set_num_threads(threads)
    torch.manual_seed(0)
    gamma, tau, lr = 0.99, 5e-3, 3e-4
    target_entropy = -float(ACT)
    half_log_2pi = 0.5 * math.log(2.0 * math.pi)

    def mlp(inp, out):
        layers, last = [], inp
        for width in hidden:
            layers += [nn.Linear(last, width), nn.ReLU()]
            last = width
        layers.append(nn.Linear(last, out))
        return nn.Sequential(*layers)

    actor = mlp(OBS, 2 * ACT)
    q1, q2 = mlp(OBS + ACT, 1), mlp(OBS + ACT, 1)
    q1t, q2t = mlp(OBS + ACT, 1), mlp(OBS + ACT, 1)
    q1t.load_state_dict(q1.state_dict())
    q2t.load_state_dict(q2.state_dict())
    for p in list(q1t.parameters()) + list(q2t.parameters()):
        p.requires_grad_(False)
    critic_params = list(q1.parameters()) + list(q2.parameters())
    target_params = list(q1t.parameters()) + list(q2t.parameters())
    log_alpha = torch.zeros(1, requires_grad=True)
    opt_actor = torch.optim.Adam(actor.parameters(), lr=lr)
    opt_critic = torch.optim.Adam(critic_params, lr=lr)
    opt_alpha = torch.optim.Adam([log_alpha], lr=lr)

    def sample(obs):
        mu, log_std = actor(obs).chunk(2, dim=-1)
        log_std = log_std.clamp(-20.0, 2.0)
        eps = torch.randn_like(mu)
        u = mu + log_std.exp() * eps
        log_prob = (-0.5 * eps.pow(2) - log_std - half_log_2pi).sum(-1) - (
            2.0 * (math.log(2.0) - u - nn.functional.softplus(-2.0 * u))).sum(-1)
        return torch.tanh(u), log_prob

    obs = torch.rand(batch, OBS) * 2 - 1
    next_obs = torch.rand(batch, OBS) * 2 - 1
    act = torch.rand(batch, ACT) * 2 - 1
    rew = -torch.rand(batch)
    done = torch.zeros(batch)

    def update():
        alpha = log_alpha.exp().detach()
        with torch.no_grad():
            a_next, logp_next = sample(next_obs)
            x_next = torch.cat([next_obs, a_next], dim=-1)
            q_next = torch.min(q1t(x_next), q2t(x_next)).squeeze(-1)
            y = rew + gamma * (1.0 - done) * (q_next - alpha * logp_next)
        x = torch.cat([obs, act], dim=-1)
        critic_loss = 0.5 * (q1(x).squeeze(-1) - y).pow(2).mean() + \
            0.5 * (q2(x).squeeze(-1) - y).pow(2).mean()
        opt_critic.zero_grad(set_to_none=True)
        critic_loss.backward()
        opt_critic.step()

        for p in critic_params:
            p.requires_grad_(False)
        a_new, logp = sample(obs)
        x_new = torch.cat([obs, a_new], dim=-1)
        actor_loss = (alpha * logp - torch.min(q1(x_new), q2(x_new)).squeeze(-1)).mean()
        opt_actor.zero_grad(set_to_none=True)
        actor_loss.backward()
        opt_actor.step()
        for p in critic_params:
            p.requires_grad_(True)

        alpha_loss = -(log_alpha * (logp.detach() + target_entropy)).mean()
        opt_alpha.zero_grad(set_to_none=True)
        alpha_loss.backward()
        opt_alpha.step()

        with torch.no_grad():
            torch._foreach_mul_(target_params, 1.0 - tau)
            torch._foreach_add_(target_params, critic_params, alpha=tau)

    for _ in range(3):
        update()
    updates, t0 = 0, time.perf_counter()
    while True:
        update()
        updates += 1
        elapsed = time.perf_counter() - t0
        if elapsed >= seconds and updates >= 5:
            break

    one = torch.rand(1, OBS)
    per_call = []
    with torch.no_grad():
        for _ in range(200):
            sample(one)
        for _ in range(51):
            t0 = time.perf_counter()
            for _ in range(200):
                sample(one)
            per_call.append((time.perf_counter() - t0) * 1e6 / 200)
    per_call.sort()
    blas = "openblas" if "openblas" in open("/proc/self/maps").read() else "other"
    print(json.dumps({"engine": "pytorch", "version": torch.__version__, "blas": blas,
                      "obs": OBS, "act": ACT, "hidden": hidden[0], "layers": len(hidden),
                      "batch": batch, "threads": threads,
                      "updates_per_s": round(updates / elapsed, 2),
                      "inference_us": round(per_call[len(per_call) // 2], 2)}), flush=True)


# ----------------------------------------------------------------------------- driver
def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--bench", help="path of bench_sac_update (default: $BUILD_DIR, build/)")
    parser.add_argument("--seconds", type=float, default=1.5, help="timing per run")
    parser.add_argument("--long", action="store_true", help="10 s per run")
    parser.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--rounds", type=int, default=3, help="alternating runs per engine")
    parser.add_argument("--configs", nargs="+", default=DEFAULT_CONFIGS)
    parser.add_argument("--torch-worker", nargs=3, metavar=("CONFIG", "THREADS", "SECONDS"),
                        help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.torch_worker:
        hidden, batch = parse_config(args.torch_worker[0])
        torch_worker(hidden, batch, int(args.torch_worker[1]), float(args.torch_worker[2]))
        return 0
    seconds = 10.0 if args.long else args.seconds
    load = open("/proc/loadavg").read().split()[0]
    print(json.dumps({"note": "machine load before the run", "loadavg_1m": float(load),
                      "cpus": os.cpu_count()}), flush=True)

    bench = find_bench(args.bench)
    python = torch_python()
    if python is None:
        print(json.dumps({"skipped": "pytorch", "reason": "torch is not importable (install "
                          "Debian's python3-torch and libopenblas0-pthread to compare)"}),
              flush=True)
    torch_env = dict(os.environ)
    torch_env.pop("OPENBLAS_CORETYPE", None)
    torch_env.pop("OPENBLAS_L2_SIZE", None)

    # The two engines alternate, `rounds` times per configuration, so both see the same machine
    # load; the figures are the medians over the rounds.
    for spec in args.configs:
        hidden, batch = parse_config(spec)
        for threads in args.threads:
            rows = {"mtrf_sac": [], "pytorch": []}
            for _ in range(args.rounds):
                out = subprocess.run([bench, "--seconds", str(seconds), "--threads", str(threads),
                                      "--configs", spec], check=True, capture_output=True,
                                     text=True).stdout
                rows["mtrf_sac"].append(json.loads(out.strip().splitlines()[-1]))
                if python is not None:
                    torch_env["OPENBLAS_NUM_THREADS"] = str(threads)
                    torch_env["OMP_NUM_THREADS"] = str(threads)
                    out = subprocess.run([python, os.path.abspath(__file__), "--torch-worker",
                                          spec, str(threads), str(seconds)], check=True,
                                         capture_output=True, text=True, env=torch_env).stdout
                    rows["pytorch"].append(json.loads(out.strip().splitlines()[-1]))
            medians = {}
            for engine, runs in rows.items():
                if not runs:
                    continue
                row = dict(runs[0])
                for key in ("updates_per_s", "inference_us"):
                    row[key] = statistics.median(r[key] for r in runs)
                    row[key + "_runs"] = [r[key] for r in runs]
                medians[engine] = row
                print(json.dumps(row), flush=True)
            if len(medians) == 2:
                mine, theirs = medians["mtrf_sac"], medians["pytorch"]
                print(json.dumps({
                    "ratio": "mtrf_sac / pytorch", "hidden": hidden[0], "batch": batch,
                    "threads": threads,
                    "updates_per_s_ratio": round(mine["updates_per_s"] / theirs["updates_per_s"], 2),
                    "inference_speedup": round(theirs["inference_us"] / mine["inference_us"], 2)}),
                    flush=True)
    load = open("/proc/loadavg").read().split()[0]
    print(json.dumps({"note": "machine load after the run", "loadavg_1m": float(load)}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
