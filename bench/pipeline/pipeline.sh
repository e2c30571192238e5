#!/usr/bin/env bash
# Helpers of `make reproduce-all` (the Makefile's "reproduce-all" part): stage
# progress and timing, the commands each stage ran, the training's content
# stamp, the runs a figure uses, and the index page results/<scale>/README.md.
# Run from the repository root. Every subcommand's arguments are positional:
#
#   pipeline.sh begin STATE K N NAME     a stage starts: "stage K of N", time spent, estimate left
#   pipeline.sh end STATE K N NAME       it finished: its wall time and its command list are kept
#   pipeline.sh run STATE NAME CMD...    run one command of a stage, recording it for the index
#   pipeline.sh report STATE T0          which stages ran since T0 and which were up to date
#   pipeline.sh stamp STATE OUT          rewrite STATE/train.sum only if the training's outputs changed
#   pipeline.sh winner OUT STAGE         the folder of STAGE's selected setting
#   pipeline.sh setting OUT STAGE SUFFIX the folder of STAGE's setting whose id ends in SUFFIX (e.g. _k2):
#                                        the selected one's with its last part replaced, if it was run
#   pipeline.sh runs OUT STAGE           the selected setting's run folders, comma-separated
#   pipeline.sh first OUT STAGE          the first of them (lowest seed)
#   pipeline.sh routes OUT HRL PATH...   the route test of every sweep under OUT/sweeps on the paths:
#                                        OUT/sweeps/routes.md (and .csv)
#   pipeline.sh index OUT SCALE EXPERIMENT STATE   write OUT/README.md
#
# STATE is results/<scale>/.pipeline; the environment gives PIPELINE_T0 (the
# pipeline's start, seconds since the epoch) and PIPELINE_STAGES (the stage
# names in order) for the estimate.
set -euo pipefail

die() { echo "pipeline.sh: $*" >&2; exit 2; }

fmt_s() {  # seconds -> "1h02m03s" / "4m05s" / "6s"
  local s=$1
  if ((s >= 3600)); then printf '%dh%02dm%02ds' $((s / 3600)) $((s % 3600 / 60)) $((s % 60))
  elif ((s >= 60)); then printf '%dm%02ds' $((s / 60)) $((s % 60))
  else printf '%ds' "$s"; fi
}

cmd_begin() {
  local state=$1 k=$2 n=$3 name=$4 now t0 left=0 unknown=() i=0
  mkdir -p "$state"
  now=$(date +%s)
  t0=${PIPELINE_T0:-$now}
  echo "$now" > "$state/$name.start"
  : > "$state/$name.cmds.tmp"
  # Estimate: the stages from this one on, at their wall time of the last
  # time they ran to the end (kept in STATE/<stage>.time).
  for s in ${PIPELINE_STAGES:-$name}; do
    i=$((i + 1))
    ((i < k)) && continue
    if [[ -f $state/$s.time ]]; then left=$((left + $(cat "$state/$s.time")))
    else unknown+=("$s"); fi
  done
  local est="about $(fmt_s "$left") (this stage and the later ones at their last wall times)"
  if ((${#unknown[@]})) && ((left == 0)); then
    est="unknown (no earlier wall time of: ${unknown[*]})"
  elif ((${#unknown[@]})); then
    est="at least $(fmt_s "$left") (no earlier wall time of: ${unknown[*]})"
  fi
  printf '\n==== [reproduce-all %s] stage %d of %d: %s; %s spent; left: %s\n' \
    "${PIPELINE_SCALE:-?}" "$k" "$n" "$name" "$(fmt_s $((now - t0)))" "$est"
}

cmd_end() {
  local state=$1 k=$2 n=$3 name=$4 now start
  now=$(date +%s)
  start=$(cat "$state/$name.start")
  echo $((now - start)) > "$state/$name.time"
  # The sum over the invocations that finished the stage: for the training,
  # which resumes, the wall time its results cost (a rerun that finds every
  # run done adds its seconds of checking; an interrupted one adds nothing).
  if [[ $name == train ]]; then
    echo $(( $(cat "$state/$name.total" 2>/dev/null || echo 0) + now - start )) > "$state/$name.total"
  fi
  mv "$state/$name.cmds.tmp" "$state/$name.cmds"
  date -u +%Y-%m-%dT%H:%M:%SZ > "$state/$name.finished"
  # The hrl that ran the stage (its version names the commit it was built from).
  if [[ -n ${PIPELINE_HRL:-} && -x $PIPELINE_HRL ]]; then "$PIPELINE_HRL" --version > "$state/$name.version" 2>/dev/null || true; fi
  printf '==== [reproduce-all %s] stage %d of %d: %s done in %s (%s since the start)\n' \
    "${PIPELINE_SCALE:-?}" "$k" "$n" "$name" "$(fmt_s $((now - start)))" "$(fmt_s $((now - ${PIPELINE_T0:-$start})))"
}

quote() {  # a command line as one would type it: plain words bare, others in single quotes
  local out="" a
  for a in "$@"; do
    if [[ $a =~ ^[A-Za-z0-9_./=,:+@%-]+$ ]]; then out+="$a "
    else out+="'${a//\'/\'\\\'\'}' "; fi
  done
  echo "${out% }"
}

cmd_run() {
  local state=$1 name=$2
  shift 2
  local line
  line=$(quote "$@")
  echo "$line" >> "$state/$name.cmds.tmp"
  echo "+ $line"
  "$@"
}

cmd_report() {  # after the stages: which ran in this invocation, which were up to date
  local state=$1 t0=$2 k=0 n now
  n=$(wc -w <<< "${PIPELINE_STAGES:-}")
  now=$(date +%s)
  printf '\n==== [reproduce-all %s] %s in all:\n' "${PIPELINE_SCALE:-?}" "$(fmt_s $((now - t0)))"
  for s in ${PIPELINE_STAGES:-}; do
    k=$((k + 1))
    if [[ -f $state/$s.start && $(cat "$state/$s.start") -ge $t0 && -f $state/$s.time ]]; then
      printf '  stage %d of %d  %-8s ran, %s\n' "$k" "$n" "$s" "$(fmt_s "$(cat "$state/$s.time")")"
    elif [[ -f $state/$s.done ]]; then
      printf '  stage %d of %d  %-8s up to date (last run %s, %s)\n' "$k" "$n" "$s" "$(cat "$state/$s.finished")" \
        "$(fmt_s "$(cat "$state/$s.time")")"
    else
      printf '  stage %d of %d  %-8s not done\n' "$k" "$n" "$s"
    fi
  done
}

cmd_stamp() {
  local state=$1 out=$2 tmp
  tmp=$state/train.sum.tmp
  # What later stages read: the aggregates, the selections, the final policies
  # and evaluation trajectories.
  (cd "$out" && find . -path ./.pipeline -prune -o -type f \( -name 'curves_*.csv' -o -name summary.csv \
      -o -name ratios.csv -o -name summary.md -o -name 'selection.*' -o -name policy.json \
      -o -name eval_trajectory.csv \) -print | LC_ALL=C sort | xargs -r sha256sum) > "$tmp"
  [[ -s $tmp ]] || die "$out: no training outputs (summary.csv, policies) to stamp"
  if cmp -s "$tmp" "$state/train.sum"; then rm -f "$tmp"; else mv "$tmp" "$state/train.sum"; fi
}

cmd_winner() {
  local out=$1 stage=$2 w
  [[ -f $out/$stage/selection.json ]] || die "$out/$stage/selection.json: missing (stage $stage not trained)"
  w=$(sed -n 's/.*"winner": *"\([^"]*\)".*/\1/p' "$out/$stage/selection.json" | head -n 1)
  [[ -n $w && -d $out/$stage/$w ]] || die "$out/$stage/selection.json: winner: no such setting folder '$w'"
  echo "$out/$stage/$w"
}

cmd_setting() {
  local out=$1 stage=$2 suffix=$3 d w
  # The selected setting's hyper-parameters with the id's last part replaced
  # (N16_b4_lr0.015_nu0.03_k4 -> ..._k2), else the first setting ending so.
  w=$(cmd_winner "$out" "$stage")
  d=${w%_*}$suffix
  [[ -d $d ]] || d=$(ls -d "$out/$stage"/*"$suffix" 2>/dev/null | head -n 1 || true)
  [[ -n $d ]] || die "$out/$stage: no setting whose id ends in $suffix"
  echo "$d"
}

cmd_first() {
  local runs
  runs=$(cmd_runs "$1" "$2")
  echo "${runs%%,*}"
}

cmd_runs() {
  local w
  w=$(cmd_winner "$1" "$2")
  ls -d "$w"/seed* | sort -V | paste -sd, -
}

# --- the route test ------------------------------------------------------------

# Turning rates (rad/s) at steering inputs -1, 0, +1 of a 1-D (expert) sweep's
# slice; empty for a latent sweep (it has a latent_1 column).
expert_rates() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; if ("latent_1" in col) exit }
    $1 == "slice" { v = $col["latent_0"] + 0; r = $col["turning_rate_radps"]
      if (v == -1) a = r; else if (v == 0) b = r; else if (v == 1) c = r }
    END { if (!("latent_1" in col) && a != "" && b != "" && c != "") printf "%+.3f / %+.3f / %+.3f", a, b, c }' "$1"
}

cmd_routes() {
  local out=$1 hrl=$2
  shift 2
  local sweeps=() f tmp i=0 n
  while IFS= read -r f; do sweeps+=("$f"); done < <(cd "$out" && find sweeps -name sweep.csv | LC_ALL=C sort -V)
  ((${#sweeps[@]})) || die "$out/sweeps: no sweep.csv to test"
  local args=()
  for f in "${sweeps[@]}"; do args+=(--sweep "$out/$f"); done
  tmp=$out/sweeps/routes.tmp.$$
  rm -rf "$tmp"
  mkdir -p "$tmp"
  trap "rm -rf '$tmp'" EXIT
  # One CSV per path (hrl path check --csv: one row per sweep, in order);
  # routes.csv is all of them, routes.md the table of them.
  for f in "$@"; do
    "$hrl" path check "$f" "${args[@]}" --csv "$tmp/$i.csv" > /dev/null
    n=$(($(wc -l < "$tmp/$i.csv") - 1))
    ((n == ${#sweeps[@]})) || die "$hrl path check $f: $n rows for ${#sweeps[@]} sweeps"
    i=$((i + 1))
  done
  # The sweep column relative to OUT, as the table's.
  { head -n 1 "$tmp/0.csv"; for ((k = 0; k < i; k++)); do tail -n +2 "$tmp/$k.csv"; done; } |
    awk -F, -v OFS=, -v pre="$out/" 'NR > 1 && index($2, pre) == 1 { $2 = substr($2, length(pre) + 1) } 1' \
      > "$tmp/routes.csv"
  {
    printf '# The route test of the swept low levels\n\n'
    printf 'For each low level swept under `sweeps/` (its seed'"'"'s `sweep.csv`), `hrl path check PATH --sweep`:\n'
    printf 'the curvature band of its steady commands, and whether some sequence of those commands follows the\n'
    printf 'path inside its region before the time limit (the fastest such route), or not. Rates at steering\n'
    printf 'inputs -1 / 0 / +1 for the expert'"'"'s 1-D low levels (positive: left). The same, one row per low\n'
    printf 'level and path: `routes.csv`.\n\n'
    printf '| low level | seed | rates at -1 / 0 / +1 (rad/s) | curvature (1/m) |'
    for f in "$@"; do printf ' %s |' "$(basename "$f" .yaml)"; done
    printf '\n|---|---|---|---|'
    for f in "$@"; do printf -- '---|'; done
    printf '\n'
    local k=0 d seed
    for f in "${sweeps[@]}"; do
      d=$(dirname "$f"); seed=$(basename "$d")
      printf '| %s | %s | %s |' "$(basename "$(dirname "$d")")" "${seed#seed}" "$(expert_rates "$out/$f")"
      # Row k + 2 of every path's CSV is this sweep: the band from the first.
      awk -F, -v row=$((k + 2)) 'FNR == 1 { for (c = 1; c <= NF; c++) col[$c] = c; next }
        FNR != row { next }
        { v = $col["verdict"]; n = $col["commands"]; fell = $col["fallen"] }
        FNR == row && FILENAME == ARGV[1] {
          if (v == "all_fall") printf " none (%d of %d fall) |", n, n
          else printf " %+.3f .. %+.3f (%d of %d fall) |", $col["curvature_min_per_m"], $col["curvature_max_per_m"], fell, n }
        { t = $col["fastest_route_s"] + 0; lim = $col["time_limit_s"] + 0
          if (v == "reachable") printf " %.1f s of %g s |", t, lim
          else if (v == "too_slow") printf " %.1f s: over the %g s limit |", t, lim
          else if (v == "no_route") printf " no route |"
          else printf " every command falls |" }' $(for ((j = 0; j < i; j++)); do echo "$tmp/$j.csv"; done)
      printf '\n'
      k=$((k + 1))
    done
  } > "$tmp/routes.md"
  mv "$tmp/routes.csv" "$out/sweeps/routes.csv"
  mv "$tmp/routes.md" "$out/sweeps/routes.md"
  rm -rf "$tmp"
  trap - EXIT
  echo "wrote $out/sweeps/routes.md and routes.csv (${#sweeps[@]} low levels, $# paths)"
}

# --- the index page ----------------------------------------------------------

md_images() {  # every PNG under a folder (relative to OUT), as Markdown images
  local out=$1 dir=$2 max=${3:-1000}
  [[ -d $out/$dir ]] || return 0
  (cd "$out" && find "$dir" -name '*.png' ! -name 'frame_*' | LC_ALL=C sort -V | head -n "$max") |
    while read -r f; do printf '![%s](%s)\n\n' "$f" "$f"; done
}

md_stage() {  # a stage's heading, wall time, commands
  local state=$1 name=$2 title=$3
  printf '## %s\n\n' "$title"
  if [[ -f $state/$name.cmds ]]; then
    printf 'Stage `%s`, %s wall time, finished %s. Commands (from the repository root):\n\n```\n' \
      "$name" "$(fmt_s "$(cat "$state/$name.time")")" "$(cat "$state/$name.finished")"
    cat "$state/$name.cmds"
    printf '```\n\n'
  else
    printf 'Stage `%s` has not run to the end.\n\n' "$name"
  fi
}

cmd_index() {
  local out=$1 scale=$2 exp=$3 state=$4 total=0 commit dirty host cpu tmp
  commit=$(git rev-parse HEAD 2>/dev/null || echo unknown)
  dirty=$( (git status --porcelain --untracked-files=no 2>/dev/null || true) | head -c 1)
  host=$(hostname 2>/dev/null || echo unknown)
  cpu=$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo 2>/dev/null | head -n 1)
  tmp=$out/README.md.tmp.$$
  trap 'rm -f "$tmp"' EXIT
  for s in ${PIPELINE_STAGES:-}; do
    [[ $s == index || ! -f $state/$s.time ]] && continue
    if [[ $s == train && -f $state/train.total ]]; then total=$((total + $(cat "$state/train.total")))
    else total=$((total + $(cat "$state/$s.time"))); fi
  done
  {
    printf '# Results of `make reproduce-all SCALE=%s`\n\n' "$scale"
    printf 'Written by `bench/pipeline/pipeline.sh index` (the last stage); every figure and table below names\n'
    printf 'the command that made it. Experiment file: [`%s`](../../%s) (its runs'"'"' configs: `<stage>/<setting>/seed<k>/config.yaml`).\n\n' "$exp" "$exp"
    printf '## Manifest\n\n| | |\n|---|---|\n'
    printf '| commit | `%s`%s (the checkout at indexing; each stage'"'"'s hrl below) |\n' "$commit" "${dirty:+ with uncommitted changes}"
    printf '| date (UTC) | %s |\n' "$(date -u +%Y-%m-%dT%H:%M:%SZ)"
    printf '| machine | %s: %s, %s cores, %s |\n' "$host" "${cpu:-unknown CPU}" "$(nproc)" "$(uname -sr)"
    printf '| experiment file | `%s`, sha256 `%s` |\n' "$exp" "$(sha256sum "$exp" | cut -c1-16)"
    printf '| wall time | %s: the sum of the stages'"'"' last complete runs (below; training: every invocation that finished it) |\n\n' "$(fmt_s "$total")"
    printf '| stage | wall time | finished (UTC) | hrl version (commit) |\n|---|---|---|---|\n'
    for s in ${PIPELINE_STAGES:-}; do
      [[ $s == index ]] && continue
      if [[ -f $state/$s.time ]]; then
        local wall; wall=$(fmt_s "$(cat "$state/$s.time")")
        [[ $s == train && -f $state/train.total ]] &&
          wall="$(fmt_s "$(cat "$state/train.total")") over the invocations that finished it (the last: $wall)"
        printf '| %s | %s | %s | %s |\n' "$s" "$wall" "$(cat "$state/$s.finished")" \
          "$(cat "$state/$s.version" 2>/dev/null || echo unknown)"
      else printf '| %s | not run to the end | | |\n' "$s"; fi
    done
    printf '\n'
    if [[ -f $out/compare.txt ]]; then
      printf '## Against the reference results\n\n'
      if [[ $(cat "$state/compare.status" 2>/dev/null) == 1 ]]; then
        printf '**A claim that held in the reference no longer holds.** '
      fi
      printf 'Full report: [compare.txt](compare.txt) (`%s`).\n\n```\n' "$(cat "$state/compare.cmds" 2>/dev/null)"
      sed -n '/^Claims/,$p' "$out/compare.txt"
      printf '```\n\n'
    fi
    md_stage "$state" train "Training and summary tables (\`hrl batch\`)"
    printf 'Every stage'"'"'s selection: '
    for d in "$out"/*/selection.md; do
      [[ -f $d ]] || continue
      local st; st=$(basename "$(dirname "$d")")
      printf '[%s](%s/selection.md) ' "$st" "$st"
    done
    printf '\n\nLearning curves as CSV: '
    for f in "$out"/curves_*.csv; do [[ -f $f ]] && printf '[%s](%s) ' "$(basename "$f")" "$(basename "$f")"; done
    printf '; tables as CSV: [summary.csv](summary.csv), [ratios.csv](ratios.csv).\n\n'
    if [[ -f $out/claims.txt ]]; then printf '### Claims\n\n```\n'; cat "$out/claims.txt"; printf '```\n\n'; fi
    if [[ -f $out/summary.md ]]; then sed -e '1s/^# /### /' "$out/summary.md"; printf '\n'; fi
    md_stage "$state" curves "Learning curves (\`hrl figure curves\`)"
    md_images "$out" curves
    md_stage "$state" sweeps "Latent-space sweeps (\`hrl latent sweep\`) and the route test: the selected latent setting (and a 2-D one), the expert's low levels"
    if [[ -f $out/sweeps/routes.md ]]; then sed -e '1s/^# /### /' "$out/sweeps/routes.md"; printf '\n'; fi
    for d in "$out"/sweeps/*/; do
      [[ -f $d/stage_summary.txt ]] || continue
      printf '### %s\n\n```\n' "$(basename "$d")"
      cat "$d/stage_summary.txt"
      printf '```\n\n'
      md_images "$out" "sweeps/$(basename "$d")" 4
    done
    md_stage "$state" figures "Rollouts on the paths, the high-level timeline (claim 4), the expert (\`hrl figure\`)"
    if [[ -f $out/figures/claim4_latent_path1.csv ]]; then
      printf 'Claim 4 per seed: [figures/claim4_latent_path1.csv](figures/claim4_latent_path1.csv)\n\n'
    fi
    md_images "$out" figures
    md_stage "$state" render "3-D render, composite still and video (\`hrl render\`)"
    if [[ -d $out/render ]]; then
      for v in "$out"/render/*.mp4; do [[ -f $v ]] && printf 'Video: [render/%s](render/%s)\n\n' "$(basename "$v")" "$(basename "$v")"; done
      md_images "$out" render
      local first; first=$(cd "$out" && ls render/frame_*.png 2>/dev/null | head -n 1 || true)
      [[ -n $first ]] && printf 'First frame of %s: ![%s](%s)\n\n' "$(ls "$out"/render/frame_*.png | wc -l)" "$first" "$first"
    fi
    md_stage "$state" replay "Real versus sim on path 1, SYNTHETIC hardware (\`hrl emulate-hardware\`, \`hrl sysid\`, \`hrl replay\`)"
    printf '**SYNTHETIC.** No real robot ran: the "real" runs are the policies on a perturbed simulated robot\n'
    printf 'recorded as a robot log and a C3D motion capture (`hrl emulate-hardware`: its perturbation in each\n'
    printf '`emulated/truth.yaml`). The replay reconstructs the high level'"'"'s decisions from the capture and compares\n'
    printf 'the runs with simulated ones under the nominal simulation and under the one `hrl sysid` identified from\n'
    printf 'the robot log (analysis/replay/README.md).\n\n'
    for d in "$out"/replay/*_path1; do
      [[ -d $d/comparison ]] || continue
      local m; m=$(basename "$d")
      printf '### %s\n\n' "$m"
      printf 'Files: '
      for f in emulated/truth.yaml sysid.yaml identified_sim.yaml comparison/comparison.csv comparison/metrics.csv \
               comparison/spread.csv comparison/decisions.csv comparison/alignment.yaml comparison/summary.txt; do
        [[ -f $d/$f ]] && printf '[%s](replay/%s/%s) ' "$f" "$m" "$f"
      done
      printf '\n\n'
      if [[ -f $d/sysid.yaml ]]; then printf 'Identified (`hrl sysid`; 1 sigma: block bootstrap, and assuming independent residuals):\n\n```\n'; cat "$d/sysid.yaml"; printf '```\n\n'; fi
      if [[ -f $d/comparison/summary.txt ]]; then printf 'Real against sim:\n\n```\n'; cat "$d/comparison/summary.txt"; printf '```\n\n'; fi
      md_images "$out" "replay/$m/comparison"
    done
    if [[ -d $out/replay/sample ]]; then
      printf '### The shipped SYNTHETIC sample (3 s, two segments)\n\n'
      md_images "$out" replay/sample
    fi
  } > "$tmp"
  mv "$tmp" "$out/README.md"
  trap - EXIT
  echo "wrote $out/README.md"
}

[[ $# -ge 1 ]] || die "usage: pipeline.sh begin|end|run|stamp|winner|setting|runs|index ..."
sub=$1
shift
case $sub in
  begin) [[ $# -eq 4 ]] || die "begin STATE K N NAME"; cmd_begin "$@" ;;
  end) [[ $# -eq 4 ]] || die "end STATE K N NAME"; cmd_end "$@" ;;
  run) [[ $# -ge 3 ]] || die "run STATE NAME CMD..."; cmd_run "$@" ;;
  report) [[ $# -eq 2 ]] || die "report STATE T0"; cmd_report "$@" ;;
  stamp) [[ $# -eq 2 ]] || die "stamp STATE OUT"; cmd_stamp "$@" ;;
  winner) [[ $# -eq 2 ]] || die "winner OUT STAGE"; cmd_winner "$@" ;;
  setting) [[ $# -eq 3 ]] || die "setting OUT STAGE SUFFIX"; cmd_setting "$@" ;;
  first) [[ $# -eq 2 ]] || die "first OUT STAGE"; cmd_first "$@" ;;
  runs) [[ $# -eq 2 ]] || die "runs OUT STAGE"; cmd_runs "$@" ;;
  routes) [[ $# -ge 3 ]] || die "routes OUT HRL PATH..."; cmd_routes "$@" ;;
  index) [[ $# -eq 4 ]] || die "index OUT SCALE EXPERIMENT STATE"; cmd_index "$@" ;;
  *) die "unknown subcommand '$sub'" ;;
esac
