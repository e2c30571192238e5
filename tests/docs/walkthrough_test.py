#!/usr/bin/python3
"""Runs the README's "Your first study" and the example configs at a tiny budget.

  walkthrough_test.py readme   SOURCE_DIR HRL   the README walkthrough's ```sh blocks, in order
  walkthrough_test.py examples SOURCE_DIR HRL   every examples/*.yaml config

Each runs in a clean temporary folder laid out as a fresh checkout is: build/hrl
(the built program), the committed paths/, examples/ and results/reference/
(read only), nothing else. The budgets are cut by the rules of TINY (fewer
iterations, directions, shorter episodes and sweeps), applied alike to the
code blocks and to the example files, so the commands are the README's own:
a command or file the README names that does not exist, a flag that changed,
an output that is not where the next command reads it, all fail here.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

# (pattern, replacement): the budget knobs the walkthrough and examples use.
TINY = [
    (r"max_iterations: \d+", "max_iterations: 1"),
    (r"num_directions: \d+", "num_directions: 1"),
    (r"top_directions: \d+", "top_directions: 1"),
    (r"checkpoint_every: \d+", "checkpoint_every: 1"),
    (r"episode_time_limit_s: [0-9.]+", "episode_time_limit_s: 0.5"),
    (r"--grid \d+", "--grid 2"),
    (r"--starts \d+", "--starts 1"),
    (r"--steps \d+", "--steps 30"),
    (r"--fps \d+", "--fps 2"),
    (r"--episodes \d+", "--episodes 2"),
    (r"hrl eval ", "hrl eval --time-limit 0.5 "),
]


def tiny(text):
    for pattern, replacement in TINY:
        text = re.sub(pattern, replacement, text)
    return text


def clean_folder(source, hrl):
    d = tempfile.mkdtemp(prefix="hrlq_walkthrough_")
    os.makedirs(os.path.join(d, "build"))
    os.symlink(hrl, os.path.join(d, "build", "hrl"))
    os.symlink(os.path.join(source, "paths"), os.path.join(d, "paths"))
    os.makedirs(os.path.join(d, "results"))
    os.symlink(os.path.join(source, "results", "reference"), os.path.join(d, "results", "reference"))
    os.makedirs(os.path.join(d, "examples"))
    for name in sorted(os.listdir(os.path.join(source, "examples"))):
        with open(os.path.join(source, "examples", name)) as f:
            text = f.read()
        with open(os.path.join(d, "examples", name), "w") as f:
            f.write(tiny(text) if name.endswith(".yaml") else text)
    return d


def run(script, cwd, what):
    t0 = time.monotonic()
    r = subprocess.run(["bash", "-euo", "pipefail", "-c", script], cwd=cwd, capture_output=True, text=True)
    dt = time.monotonic() - t0
    print(f"--- {what} ({dt:.1f} s)\n{script}")
    if r.returncode != 0:
        print(r.stdout[-4000:])
        print(r.stderr[-4000:], file=sys.stderr)
        raise SystemExit(f"FAILED: {what} exited {r.returncode}")
    return r.stdout


def readme_blocks(source):
    """The ```sh blocks of the README's "Your first study" section, in order."""
    with open(os.path.join(source, "README.md")) as f:
        text = f.read()
    m = re.search(r"^## Your first study\n(.*?)(?=^## )", text, re.S | re.M)
    if not m:
        raise SystemExit("README.md has no '## Your first study' section")
    blocks = re.findall(r"^```sh\n(.*?)^```", m.group(1), re.S | re.M)
    if len(blocks) < 8:
        raise SystemExit(f"the walkthrough has {len(blocks)} sh blocks, expected the 8 steps at least")
    return blocks


def main():
    mode, source, hrl = sys.argv[1], os.path.abspath(sys.argv[2]), os.path.abspath(sys.argv[3])
    d = clean_folder(source, hrl)
    try:
        if mode == "readme":
            for i, block in enumerate(readme_blocks(source)):
                run(tiny(block), d, f"README walkthrough block {i + 1}")
            # What the walkthrough says it makes is there.
            for f in ["my_path.yaml", "results/train/my_flat/policy.json", "results/train/my_transfer/policy.json",
                      "my_curves.png", "my_path.png", "my_sweep/sweep.csv", "my_render/composite.png"]:
                if not os.path.exists(os.path.join(d, f)):
                    raise SystemExit(f"FAILED: the walkthrough did not make {f}")
        elif mode == "examples":
            configs = sorted(n for n in os.listdir(os.path.join(source, "examples")) if n.endswith(".yaml"))
            covered = {"flat.yaml", "transfer.yaml", "two_stages.yaml", "right_left.yaml"}
            if set(configs) != covered:
                raise SystemExit(f"FAILED: examples/ holds {configs}; this test runs {sorted(covered)}")
            run("build/hrl path check examples/right_left.yaml", d, "the example path")
            out = run("build/hrl train examples/flat.yaml --quiet", d, "examples/flat.yaml")
            if "results/train/flat:" not in out:
                raise SystemExit("FAILED: examples/flat.yaml did not train into results/train/flat")
            run("build/hrl train examples/flat.yaml --seed 2 --quiet && test -f results/train/flat_seed2/policy.json",
                d, "examples/flat.yaml --seed 2")
            run("build/hrl train examples/transfer.yaml --quiet && test -f results/train/transfer/policy.json", d,
                "examples/transfer.yaml")
            run("build/hrl batch examples/two_stages.yaml --dry-run", d, "examples/two_stages.yaml --dry-run")
            run("build/hrl batch examples/two_stages.yaml --quiet && test -f results/two_stages/summary.csv", d,
                "examples/two_stages.yaml")
        else:
            raise SystemExit(f"unknown mode {mode}")
    finally:
        shutil.rmtree(d, ignore_errors=True)
    print("OK")


if __name__ == "__main__":
    main()
