#!/usr/bin/env bash
# How hard a path's shape is for the paper's high level itself: generated
# left-then-right paths (`hrl path generate`) over a grid of turn angles, and
# the shipped paths, each with its geometry (`hrl path check`: turning of the
# centreline and of the tautest curve through the region, the right-turn
# demand) and the env steps until the goal of ARS on the paper's high level
# over an ideal steering low level (`hrl path unicycle`, seeds 1-5, at most
# 300 iterations), over the pose (the paper's input) and over the path frame
# (`--input path`, not the paper's: offset, arc length, heading error).
#
#   bench/path_grid.sh [OUT_DIR]      (from the repository root; default
#                                      results/path_grid; about 3 minutes)
#
# Writes OUT_DIR/path_grid.csv (one row per path) and OUT_DIR/paths/*.yaml
# (the generated files). The generated paths have path 1's shape: straight
# 0.3 m; the left turn at 0.75 /m with 0.5 m ramps; straight 0.1 m; the right
# turn at 0.79 /m with 0.4 m ramps; straight 0.1 m; 0.55 m wide.
set -euo pipefail
hrl=${HRL:-build/hrl}
out=${1:-results/path_grid}
[[ -x $hrl ]] || { echo "path_grid.sh: $hrl not found: build first (make)" >&2; exit 2; }
mkdir -p "$out/paths"
tmp=$(mktemp "$out/path_grid.csv.XXXXXX")
trap 'rm -f "$tmp"' EXIT
echo "path,first_turn_deg,second_turn_deg,length_m,left_deg,right_deg,taut_left_deg,taut_right_deg,right_demand_per_m,unicycle_reached,unicycle_median_env_steps,path_frame_reached,path_frame_median_env_steps" > "$tmp"
# Seeds reached and median env steps until the goal ("never" when the median
# seed did not reach it) from `hrl path unicycle --csv`'s rows.
unicycle() {  # FILE [FLAGS...]
  local f=$1 csv
  shift
  csv=$(mktemp "$out/unicycle.csv.XXXXXX")
  "$hrl" path unicycle "$f" --threads "${THREADS:-0}" --iterations 300 --csv "$csv" "$@" > /dev/null
  awk -F, 'NR > 1 { n++; if ($6 == 1) { r++; s[n] = $8 } else s[n] = "inf" }
    END {
      # sort the steps (inf last), then take the median
      for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++)
        if (s[j] != "inf" && (s[i] == "inf" || s[j] + 0 < s[i] + 0)) { t = s[i]; s[i] = s[j]; s[j] = t }
      m = n % 2 ? s[(n + 1) / 2] : (s[n / 2] == "inf" || s[n / 2 + 1] == "inf" ? "inf" : (s[n / 2] + s[n / 2 + 1]) / 2)
      printf "%d/%d,%s", r, n, m == "inf" ? "never" : sprintf("%.0f", m) }' "$csv"
  rm -f "$csv"
}
row() {  # FILE FIRST SECOND
  local f=$1 check uni frame
  check=$("$hrl" path check "$f")
  uni=$(unicycle "$f")
  frame=$(unicycle "$f" --input path)
  awk -v name="$(basename "$f" .yaml)" -v first="$2" -v second="$3" -v uni="$uni" -v frame="$frame" '
    /^length_m:/ { len = $2 }
    /^turning_deg:/ { gsub(",", ""); l = $3; r = $5 }
    /^tautest_curve:/ { gsub(",", ""); tl = $6; tr = $9 }
    /^turn_demand:/ { for (i = 1; i <= NF; i++) if ($i == "right") { dr = $(i + 1); break } }
    END { printf "%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,%s\n", name, first, second, len, l, r, tl, tr, dr, uni, frame }' <<< "$check"
}
for first in 45 60 75 90; do
  for second in 45 65 90; do
    f=$out/paths/l${first}_r${second}.yaml
    "$hrl" path generate --segment straight:0.3 --segment "left:$first:0.75:0.5" --segment straight:0.1 \
      --segment "right:$second:0.79:0.4" --segment straight:0.1 --out "$f" > /dev/null
    row "$f" "$first" "$second" >> "$tmp"
    echo "l${first}_r${second}: $(tail -n 1 "$tmp")"
  done
done
for f in paths/path1.yaml paths/path1_l75.yaml paths/path1_lr.yaml paths/path2.yaml paths/path3.yaml; do
  row "$f" "" "" >> "$tmp"
  echo "$(basename "$f"): $(tail -n 1 "$tmp")"
done
mv "$tmp" "$out/path_grid.csv"
trap - EXIT
echo "wrote $out/path_grid.csv"
