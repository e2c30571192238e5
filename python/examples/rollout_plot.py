#!/usr/bin/python3
"""Run a committed policy in hrlq.PathEnv and plot its rollout on the path.

PYTHONPATH=build/python /usr/bin/python3 python/examples/rollout_plot.py [--policy P] [--path Y] [--out PNG]
The default: the quick reference's flat policy (seed 1) on path 1. Needs matplotlib.
"""
import argparse
import os

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import hrlq

SRC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--policy", default=os.path.join(SRC, "results/reference/quick_v2/flat_path1/N8_b4_lr0.015_nu0.03/seed1/policy.json"))
    ap.add_argument("--path", default=os.path.join(SRC, "paths/path1.yaml"))
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default="rollout.png")
    a = ap.parse_args()
    policy = hrlq.Policy(a.policy)
    if policy.method != "flat":
        raise SystemExit(f"{a.policy}: a {policy.method} policy; this example steps the flat method")
    env = hrlq.PathEnv(a.path, pmtg=policy)
    obs, info = env.reset(seed=a.seed)
    xy, done = [info["position"][:2]], False
    while not done:
        obs, _, terminated, truncated, info = env.step(policy.flat_outputs(obs))
        xy.append(info["position"][:2])
        done = terminated or truncated
    xy = np.array(xy)
    g = hrlq.path_geometry(a.path)
    fig, ax = plt.subplots(figsize=(6, 5), dpi=120)
    ax.plot(g["left"][:, 0], g["left"][:, 1], color="0.5", lw=1, label="path region")
    ax.plot(g["right"][:, 0], g["right"][:, 1], color="0.5", lw=1)
    ax.plot(g["centreline"][:, 0], g["centreline"][:, 1], color="0.7", lw=0.8, ls="--")
    ax.add_patch(plt.Circle(g["goal"], g["goal_radius_m"], color="tab:green", alpha=0.2, label="goal"))
    ax.plot(xy[:, 0], xy[:, 1], lw=1.5, color="tab:blue", label="base (x, y)")
    ax.plot(*xy[0], "ko", ms=4, label="start")
    ax.plot(*xy[-1], "rx", label=info["termination"])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"{os.path.basename(a.path)}: progress {info['progress']:.2f}, return {info['episode_return']:.2f} m, "
                 f"{info['time_s']:.1f} s", fontsize=9)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out)
    print(f"wrote {a.out}: {info['termination']} after {info['steps']} steps, progress {info['progress']:.3f}")


if __name__ == "__main__":
    main()
