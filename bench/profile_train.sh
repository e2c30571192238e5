#!/usr/bin/env bash
# Where a training run spends its time: the share of CPU samples inside
# Bullet's stepSimulation (the physics, with the libm calls it makes) and
# outside it (motor model, sensors, policies, PMTG, task, ARS, I/O), measured
# with perf on bench_train's workload, one thread.
#
#   bench/profile_train.sh [bench_train flags...]     (from the repository root)
#
# Needs perf (Debian: linux-perf) and a build in build/. Call stacks are
# unwound with DWARF (Debian's Bullet has no frame pointers), so keep the
# workload short (default: 20,000 training steps). Target: under 10% of the
# time outside physics.
set -euo pipefail
bin=build/bench_train
[[ -x $bin ]] || { echo "profile_train.sh: $bin not found: run make bench first" >&2; exit 2; }
command -v perf >/dev/null || { echo "profile_train.sh: perf not found (apt-get install linux-perf)" >&2; exit 2; }
data=$(mktemp /tmp/hrlq_perf.XXXXXX)
trap 'rm -f "$data"' EXIT
args=("$@")
[[ " $* " == *" --steps "* ]] || args+=(--steps 20000)
perf record -q -F 499 --call-graph dwarf,16384 -o "$data" -- "$bin" --threads-max 1 "${args[@]}" >/dev/null
echo "self time by shared object:"
perf report -i "$data" --no-children --sort dso --stdio 2>/dev/null | grep -E '^ +[0-9.]+%' | head -8
echo "inclusive time (children included):"
perf report -i "$data" --children --sort sym --stdio -g none 2>/dev/null |
  grep -E 'RunTraining$|btDiscreteDynamicsWorld::stepSimulation$|MinitaurSim::Step$|PolicyStep|HierarchicalPolicy::' | head -8
perf report -i "$data" --children --sort sym --stdio -g none 2>/dev/null |
  awk '/btDiscreteDynamicsWorld::stepSimulation$/ { gsub("%", "", $1); p = $1 }
       END { if (p == "") { print "profile_train.sh: no samples in stepSimulation" > "/dev/stderr"; exit 1 }
             printf "physics (stepSimulation, inclusive) %.1f%%, outside physics %.1f%%\n", p, 100 - p }'
