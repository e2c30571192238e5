#!/usr/bin/python3
"""Speed of the Python environment against the C++ rollout, in one process, back to back.

Low-level steps per second of hrlq.PathEnv driven from Python by a flat policy
(policy.flat_outputs, then env.step: two calls into C++ per step) against
hrlq.evaluate of the same policy (the C++ rollout of hrl eval), on path 1 with
the default physics: the same episodes, each side's simulation built inside
its timing. Ratios of one run (the machine is shared and noisy).
Usage: PYTHONPATH=build/python /usr/bin/python3 bench/python_env.py [--policy FILE] [--repeat N]
"""
import argparse
import os
import time

import hrlq

SRC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")


def python_steps(policy, path, seed, episodes):
    """Episodes 0..n-1 of seed `seed` through PathEnv (its construction included, as evaluate's)."""
    t0 = time.perf_counter()
    env = hrlq.PathEnv(path, pmtg=policy)
    steps = 0
    for e in range(episodes):
        obs, _ = env.reset(seed=seed) if e == 0 else env.reset()
        done = False
        while not done:
            obs, _, terminated, truncated, _ = env.step(policy.flat_outputs(obs))
            steps += 1
            done = terminated or truncated
    return steps, time.perf_counter() - t0


def cpp_steps(policy, path, seed, episodes):
    t0 = time.perf_counter()
    r = hrlq.evaluate(policy, path, episodes=episodes, seed=seed)
    return sum(e["steps"] for e in r["per_episode"]), time.perf_counter() - t0


def vector_steps(path, num_envs, threads, steps, seed):
    """Low-level steps per second of a VectorPathEnv under zero actions (the PMTG's default gait), autoreset."""
    import numpy as np
    env = hrlq.VectorPathEnv(path, num_envs, threads=threads)
    env.reset(seed=seed)
    a = np.zeros((num_envs, 16))
    t0 = time.perf_counter()
    for _ in range(steps):
        env.step(a)
    return num_envs * steps / (time.perf_counter() - t0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--policy", default=os.path.join(SRC, "results/reference/quick_v2/flat_path1/N8_b4_lr0.015_nu0.03/seed1/policy.json"))
    ap.add_argument("--path", default=os.path.join(SRC, "paths/path1.yaml"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--episodes", type=int, default=5)
    ap.add_argument("--envs", type=int, default=8, help="vector env size")
    ap.add_argument("--vector-steps", type=int, default=500, help="vector env steps per pass")
    a = ap.parse_args()
    policy = hrlq.Policy(a.policy)
    rows = []
    for k in range(a.repeat):
        ns, ts = cpp_steps(policy, a.path, k, a.episodes)
        np_, tp = python_steps(policy, a.path, k, a.episodes)
        assert ns == np_, "the same episode"
        rows.append((ns, ns / ts, np_ / tp))
    print("| pass | steps | C++ rollout steps/s | Python env steps/s | Python / C++ |")
    print("|---|---|---|---|---|")
    for i, (n, c, p) in enumerate(rows, 1):
        print(f"| {i} | {n} | {c:,.0f} | {p:,.0f} | {p / c:.2f} |")
    c = sum(r[1] for r in rows) / len(rows)
    p = sum(r[2] for r in rows) / len(rows)
    print(f"| mean | | {c:,.0f} | {p:,.0f} | {p / c:.2f} |")
    print(f"real-time factor of the Python env: {p * policy.control_period_s:.1f} (the public pybullet env: 5.2 on one core)")
    print()
    print(f"| pass | vector env ({a.envs} envs), 1 thread, steps/s | 2 threads, steps/s | 2 / 1 |")
    print("|---|---|---|---|")
    ratios = []
    for k in range(a.repeat):
        one = vector_steps(a.path, a.envs, 1, a.vector_steps, k)
        two = vector_steps(a.path, a.envs, 2, a.vector_steps, k)
        ratios.append(two / one)
        print(f"| {k + 1} | {one:,.0f} | {two:,.0f} | {two / one:.2f} |")
    print(f"| mean | | | {sum(ratios) / len(ratios):.2f} |")


if __name__ == "__main__":
    main()
