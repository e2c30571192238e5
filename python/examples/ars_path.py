#!/usr/bin/python3
"""ARS (V2-t, Mania et al. 2018) on the path task in a page of numpy, beside `hrl train` of the same config.

PYTHONPATH=build/python /usr/bin/python3 python/examples/ars_path.py [--iterations 10] [--out DIR]

The flat method: a linear map from the 16 normalised observations to the
PMTG's 16 inputs, zero at the start; each iteration perturbs it along N
Gaussian directions, runs each +/- pair for one episode (hrlq.PathEnv), and
steps along the best b directions' return differences, scaled by their
standard deviation. The observation statistics are updated from every
training episode (V2). The same settings go to `hrl train` (written to
DIR/config.yaml). The two do not give the same numbers, and cannot: hrl
train draws its directions and episode seeds from its own streams
(core/random.h: SplitMix64 and xoshiro256** under DeriveSeed), numpy from
PCG64, and hrl train evaluates the policy with unperturbed episodes of its
own seeds. What is comparable is the scale: both start at the zero policy's
return and move by similar amounts in the same number of iterations.
"""
import argparse
import os
import subprocess

import numpy as np

import hrlq

SRC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")


def episode(env, W, mean, std, seed, stats=None):
    obs, _ = env.reset(seed=seed)
    total, done = 0.0, False
    while not done:
        if stats is not None:
            stats.append(obs)
        obs, r, terminated, truncated, _ = env.step(W @ ((obs - mean) / std))
        total += r
        done = terminated or truncated
    return total


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--path", default=os.path.join(SRC, "paths/path1.yaml"))
    ap.add_argument("--iterations", type=int, default=10)
    ap.add_argument("--directions", type=int, default=8)
    ap.add_argument("--top", type=int, default=4)
    ap.add_argument("--step-size", type=float, default=0.015)
    ap.add_argument("--noise", type=float, default=0.03)
    ap.add_argument("--episode-s", type=float, default=2.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default="ars_example")
    ap.add_argument("--hrl", default=os.path.join(SRC, "build", "hrl"))
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    env = hrlq.PathEnv(a.path, time_limit_s=a.episode_s)
    W = np.zeros((16, 16))
    mean, std, seen = np.zeros(16), np.ones(16), []
    for it in range(1, a.iterations + 1):
        deltas = rng.standard_normal((a.directions, 16, 16))
        plus, minus = np.zeros(a.directions), np.zeros(a.directions)
        for k in range(a.directions):
            seed = int(rng.integers(2**31))
            plus[k] = episode(env, W + a.noise * deltas[k], mean, std, seed, seen)
            minus[k] = episode(env, W - a.noise * deltas[k], mean, std, seed, seen)
        top = np.argsort(-np.maximum(plus, minus))[: a.top]
        sigma = np.concatenate([plus[top], minus[top]]).std() or 1.0
        W += a.step_size / (a.top * sigma) * np.tensordot(plus[top] - minus[top], deltas[top], axes=1)
        stats = np.array(seen)
        mean, std = stats.mean(axis=0), np.maximum(stats.std(axis=0), 1e-2)
        ev = episode(env, W, mean, std, seed=0)
        print(f"numpy ARS iter {it}: eval return {ev:.3f} m (perturbed mean {np.concatenate([plus, minus]).mean():.3f})")
    os.makedirs(a.out, exist_ok=True)
    cfg = os.path.join(a.out, "config.yaml")
    with open(cfg, "w") as f:
        f.write(f"name: ars_example\nmethod: flat\npath: {a.path}\nepisode_time_limit_s: {a.episode_s}\n"
                f"ars: {{num_directions: {a.directions}, top_directions: {a.top}, step_size: {a.step_size}, "
                f"noise_std: {a.noise}, seed: {a.seed}}}\nmax_iterations: {a.iterations}\ncheckpoint_every: 0\n")
    if os.path.exists(a.hrl):
        subprocess.run([a.hrl, "train", cfg, "--out", os.path.join(a.out, "hrl_run"), "--quiet", "--restart"],
                       check=True)
        p = hrlq.read_progress(os.path.join(a.out, "hrl_run"))
        print(f"hrl train, same settings: eval return {p['eval_return'][-1]:.3f} m after {len(p['iteration'])} "
              f"iterations (numpy: {ev:.3f} m; the random streams differ, see the top of this file)")


if __name__ == "__main__":
    main()
