#!/usr/bin/env bash
# Runs each libFuzzer target of BUILD_DIR for SECONDS on its corpus, one at a
# time, niced (the machine is shared): `make fuzz FUZZ_SECONDS=60`, or
#   tests/fuzz/run_all.sh build-fuzz 60 [target ...]
# Each target's corpus grows in BUILD_DIR/corpus/<target>/, seeded from the
# globs of tests/fuzz/corpus.txt; crashing inputs go to
# BUILD_DIR/artifacts/<target>/. Prints, and appends to
# BUILD_DIR/fuzz_summary.txt, one line per target: CPU seconds, runs,
# coverage, result. Exit status 1 if any target found something.
set -uo pipefail
build=${1:?usage: run_all.sh BUILD_DIR SECONDS [target ...]}
seconds=${2:?usage: run_all.sh BUILD_DIR SECONDS [target ...]}
shift 2
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "$build" && pwd)
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in "$build"/tests/fuzz/fuzz_*; do [ -x "$f" ] && targets+=("${f##*/fuzz_}"); done
fi
status=0
for t in "${targets[@]}"; do
  exe=$build/tests/fuzz/fuzz_$t
  [ -x "$exe" ] || { echo "no fuzz target $exe" >&2; status=1; continue; }
  corpus=$build/corpus/$t artifacts=$build/artifacts/$t/ log=$build/fuzz_$t.log
  mkdir -p "$corpus" "$artifacts"
  globs=$(awk -v t="$t" '$1 == t { $1 = ""; print }' "$root/tests/fuzz/corpus.txt")
  (cd "$root" && for g in $globs; do for f in $g; do [ -f "$f" ] && cp -n "$f" "$corpus/"; done; done)
  # -timeout: an input parsing for longer than 10 s is a finding (a hang).
  TIMEFORMAT="%U %S"
  cpu=$( { time nice -n 15 "$exe" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
             -print_final_stats=1 -artifact_prefix="$artifacts" "$corpus" >"$log" 2>&1; \
           echo "rc=$?" >>"$log"; } 2>&1 )
  cpu_s=$(echo "$cpu" | awk '{printf "%.0f", $1 + $2}')
  rc=$(sed -n 's/^rc=//p' "$log")
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  if [ "$rc" = 0 ]; then result=clean; else
    result="FINDING (exit $rc): $(ls "$artifacts" | head -3 | tr '\n' ' ')see $log"; status=1; fi
  line="$(date -u +%Y-%m-%dT%H:%MZ) $t: ${cpu_s} CPU s, ${runs:-?} runs, cov ${cov:-?}, corpus $(ls "$corpus" | wc -l) files: $result"
  echo "$line" | tee -a "$build/fuzz_summary.txt"
done
exit $status
