#!/usr/bin/env bash
# Static archives link whatever the final executable supplies, so a back edge
# between layers would link silently. This check reads the built archives:
# a layer may leave undefined only symbols that it, a layer it declares, or an
# outside library defines; a symbol it needs that only an undeclared layer
# defines is a back edge.
#   check_layer_links.sh NM name:archive:dep1,dep2 ...
set -euo pipefail
nm_tool=$1; shift
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
names=()
for spec in "$@"; do
  IFS=: read -r name archive deps <<<"$spec"
  names+=("$name")
  echo "$deps" >"$tmp/$name.deps"
  # Defined (strong or weak) and strongly defined global symbols; undefined ones.
  "$nm_tool" -g --defined-only "$archive" 2>/dev/null | awk 'NF>=3 {print $3}' | sort -u >"$tmp/$name.def"
  "$nm_tool" -g --defined-only "$archive" 2>/dev/null | awk 'NF>=3 && $2 ~ /^[TDBRGS]$/ {print $3}' |
    sort -u >"$tmp/$name.strong"
  "$nm_tool" -g --undefined-only "$archive" 2>/dev/null | awk '{print $NF}' | sort -u >"$tmp/$name.undef"
  [ -s "$tmp/$name.def" ] || { echo "$archive: no symbols (is it built?)" >&2; exit 1; }
done
status=0
for name in "${names[@]}"; do
  cat "$tmp/$name.def" >"$tmp/allowed"
  IFS=, read -r -a deps <"$tmp/$name.deps" || true
  for dep in "${deps[@]}"; do [ -n "$dep" ] && cat "$tmp/$dep.def" >>"$tmp/allowed"; done
  sort -u "$tmp/allowed" -o "$tmp/allowed"
  comm -23 "$tmp/$name.undef" "$tmp/allowed" >"$tmp/missing"
  for other in "${names[@]}"; do
    [ "$other" = "$name" ] && continue
    comm -12 "$tmp/missing" "$tmp/$other.strong" >"$tmp/edge"
    if [ -s "$tmp/edge" ]; then
      status=1
      echo "back edge: layer $name needs $(wc -l <"$tmp/edge") symbol(s) of layer $other, which it does not declare:"
      c++filt <"$tmp/edge" | head -5 | sed 's/^/  /'
    fi
  done
done
[ $status -eq 0 ] && echo "layers link separately: ${names[*]}"
exit $status
