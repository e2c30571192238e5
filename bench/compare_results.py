#!/usr/bin/env python3
"""Compares two results folders (e.g. two runs of bench/experiments/smoke.yaml)
file by file, byte for byte, except what measures the machine rather than the
computation: the wall-clock column of progress.csv (wall_s) and, in
manifest.json, the times, wall seconds, machine, executor and git version.

  bench/compare_results.py RESULTS_A RESULTS_B

Prints one line per difference and exits 1 if there is any, 0 otherwise
(with the number of files compared).
"""
import json
import os
import sys

MANIFEST_MACHINE_KEYS = {"started_at", "finished_at", "failed_at", "wall_s_this_call", "machine", "executor",
                         "git", "version"}
WALL_COLUMNS = {"wall_s"}


def files_under(root):
    out = set()
    for d, _, names in os.walk(root):
        for n in names:
            out.add(os.path.relpath(os.path.join(d, n), root))
    return out


def normalised(path):
    name = os.path.basename(path)
    with open(path, "rb") as f:
        data = f.read()
    if name == "manifest.json":
        m = json.loads(data)
        for k in MANIFEST_MACHINE_KEYS:
            m.pop(k, None)
        return json.dumps(m, sort_keys=True).encode()
    if name == "progress.csv":
        lines = data.decode().split("\n")
        header = lines[0].split(",")
        keep = [i for i, h in enumerate(header) if h not in WALL_COLUMNS]
        return "\n".join(",".join(c for i, c in enumerate(l.split(",")) if i in keep) for l in lines).encode()
    return data


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    a, b = sys.argv[1], sys.argv[2]
    fa, fb = files_under(a), files_under(b)
    diffs = [f"only in {a}: {f}" for f in sorted(fa - fb)] + [f"only in {b}: {f}" for f in sorted(fb - fa)]
    for f in sorted(fa & fb):
        if normalised(os.path.join(a, f)) != normalised(os.path.join(b, f)):
            diffs.append(f"differs: {f}")
    for d in diffs:
        print(d)
    print(f"{len(fa & fb)} files compared, {len(diffs)} differences")
    sys.exit(1 if diffs else 0)


if __name__ == "__main__":
    main()
