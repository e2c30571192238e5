#!/usr/bin/env bash
# The reliability check of `make reproduce-all` (the reliability work): kill the pipeline
# at random moments, rerun it until it finishes, and check that its final
# outputs are byte-identical to an uninterrupted run's. Minutes at the smoke
# scale; not a ctest entry (CI's time). Run from the repository root:
#
#   bench/pipeline/kill_resume.sh [KILLS] [SCALE]      (defaults: 3 smoke)
#
# It moves results/<scale> aside (to results/<scale>.before-kill-check, if
# there is one) and leaves the uninterrupted run in results/<scale>.uninterrupted
# and the killed-and-resumed one in results/<scale>; make's output goes to
# results/kill_resume_<scale>.log. Kills are SIGTERM to the
# whole make process group (what a scheduler or `kill` sends), at a uniformly
# random moment within the uninterrupted run's wall time. progress.csv is
# compared without its wall-clock column (seconds of wall time differ).
set -euo pipefail
kills=${1:-3}
scale=${2:-smoke}
out=results/$scale
[[ $kills =~ ^[0-9]+$ ]] || { echo "kill_resume.sh: KILLS must be a count, got '$kills'" >&2; exit 2; }
[[ -f Makefile && -d bench/pipeline ]] || { echo "kill_resume.sh: run from the repository root" >&2; exit 2; }

make --no-print-directory build > /dev/null
if [[ -e $out ]]; then rm -rf "$out.before-kill-check"; mv "$out" "$out.before-kill-check"; fi
rm -rf "$out.uninterrupted"

t0=$(date +%s)
log=results/kill_resume_$scale.log
: > "$log"
make --no-print-directory pipeline SCALE="$scale" >> "$log" 2>&1 || { echo "kill_resume.sh: the uninterrupted run failed: $log" >&2; exit 1; }
wall=$(( $(date +%s) - t0 ))
mv "$out" "$out.uninterrupted"
echo "uninterrupted: ${wall}s"

for ((i = 1; i <= kills; i++)); do
  delay=$(( RANDOM % (wall > 1 ? wall : 1) + 1 ))
  setsid make --no-print-directory pipeline SCALE="$scale" >> "$log" 2>&1 &
  pid=$!
  sleep "$delay"
  if kill -0 "$pid" 2>/dev/null; then
    kill -TERM -- "-$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
    echo "kill $i: SIGTERM after ${delay}s, in stage $(ls -t "$out/.pipeline"/*.start 2>/dev/null | head -n 1 | xargs -r basename | sed 's/\.start$//')"
  else
    wait "$pid" || true
    echo "kill $i: the pipeline had finished before ${delay}s"
  fi
done
make --no-print-directory pipeline SCALE="$scale" >> "$log" 2>&1 || { echo "kill_resume.sh: the resumed run failed: $log" >&2; exit 1; }
echo "resumed to the end (make's output: $log)"

same=0 differ=0
while IFS= read -r f; do
  a=$out.uninterrupted/$f b=$out/$f
  if [[ ! -f $b ]]; then echo "MISSING $f"; differ=$((differ + 1)); continue; fi
  if [[ $(basename "$f") == progress.csv ]]; then
    # Every column but wall_s (the iteration's wall time).
    col=$(head -n 1 "$a" | tr ',' '\n' | grep -nx 'wall_s' | cut -d: -f1 || true)
    if [[ -n $col ]]; then
      if cmp -s <(cut -d, -f"$col" --complement "$a") <(cut -d, -f"$col" --complement "$b"); then same=$((same + 1))
      else echo "DIFFERS $f"; differ=$((differ + 1)); fi
      continue
    fi
  fi
  if cmp -s "$a" "$b"; then same=$((same + 1)); else echo "DIFFERS $f"; differ=$((differ + 1)); fi
done < <(cd "$out.uninterrupted" && find . -type f \( -name policy.json -o -name progress.csv -o -name 'curves_*.csv' \
  -o -name summary.csv -o -name ratios.csv -o -name summary.md -o -name 'selection.*' -o -name eval_trajectory.csv \
  -o -name checkpoint.json -o -name sweep.csv -o -name stage_summary.csv -o -name 'claim4_*.csv' -o -name claims.txt \
  -o -name metrics.csv -o -name spread.csv -o -name decisions.csv \) ! -path './.pipeline/*' | LC_ALL=C sort)
echo "$same files identical, $differ differ or missing"
[[ $differ -eq 0 ]]
