#!/usr/bin/env bash
# Where a training run spends its time: the share of CPU samples inside
# Bullet (the physics) and outside it (motor model, sensors, policies, PMTG,
# task, ARS, I/O), measured with perf on bench_train's workload.
#
#   bench/profile_train.sh [bench_train flags...]     (from the repository root)
#
# Needs perf (Debian: linux-perf) and a build in build/. Target: under 10% of
# the time outside physics.
set -euo pipefail
bin=build/bench_train
[[ -x $bin ]] || { echo "profile_train.sh: $bin not found: run make first" >&2; exit 2; }
command -v perf >/dev/null || { echo "profile_train.sh: perf not found (apt-get install linux-perf)" >&2; exit 2; }
data=$(mktemp /tmp/hrlq_perf.XXXXXX)
trap 'rm -f "$data"' EXIT
perf record -q -F 999 -g -o "$data" -- "$bin" --threads-max 1 "$@" >/dev/null
# Self time per shared object: libBulletDynamics/Collision/LinearMath are the
# physics; everything else (our code, libc, libm, libgomp, the kernel) is not.
perf report -i "$data" --no-children --sort dso --stdio 2>/dev/null |
  awk '/^ *[0-9.]+%/ { gsub("%", "", $1); share[$2] += $1 }
       END {
         for (d in share) { printf "%7.2f%%  %s\n", share[d], d; if (d ~ /libBullet|libLinearMath/) phys += share[d]; else other += share[d] }
         printf "physics (Bullet) %.1f%%, outside physics %.1f%%\n", phys, other
       }' | sort -rn
