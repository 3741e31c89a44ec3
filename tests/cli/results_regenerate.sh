#!/usr/bin/env bash
# The published results redraw themselves (issue 15): `vibrobed render` on a copy of docs/results/SYSTEM (its
# fields and summary.json only, with the render arguments it was drawn with) gives every committed figure pixel for pixel
# (`vibrobed compare`, tolerance 0). Fig 5 with its e = 0.7 inset and the Fig 3 map: two09 (and two07 beside it).
set -uo pipefail
bin=$1; results=$2; work=$3; shift 3
systems=("$@")
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
[ -d "$results" ] || { echo "skipped: $results does not exist (no campaign published yet)"; exit 77; }
export GALLIUM_DRIVER=llvmpipe
for s in "${systems[@]}"; do
  [ -f "$results/$s/render.json" ] || fail "$results/$s has no render.json (scripts/publish-results writes it)"
  # Copy the fields of the system and of every folder its render arguments name, with the summary.json each
  # figure's footer reads (simulated time, blocks, replicas), nothing else.
  mkdir -p "$work/$s" && cp -r "$results/$s/fields" "$results/$s/summary.json" "$work/$s/" || fail "copy $s"
  mapfile -t args < <(/usr/bin/python3 -c 'import json,sys; [print(a) for a in json.load(open(sys.argv[1]))["render_args"]]' "$results/$s/render.json")
  for a in "${args[@]}"; do
    case "$a" in ../*) t=${a#../}; mkdir -p "$work/$t" && cp -r "$results/$t/fields" "$results/$t/summary.json" "$work/$t/" ;; esac
  done
  (cd "$work/$s" && "$bin" render . "${args[@]}") > "$work/$s.log" 2>&1 || { cat "$work/$s.log"; fail "render $s"; }
  mapfile -t figs < <(/usr/bin/python3 -c 'import json,sys; [print(f) for f in json.load(open(sys.argv[1]))["figures"]]' "$results/$s/render.json")
  [ ${#figs[@]} -gt 0 ] || fail "$s lists no figures"
  for f in "${figs[@]}"; do
    "$bin" compare "$work/$s/figures/$f" "$results/$s/figures/$f" --diff "$work/$s-$f-diff.png" ||
      fail "$s/figures/$f differs from the published figure (diff in $work)"
    echo "ok: $s/figures/$f redrawn pixel for pixel"
  done
done
# The held-pair sweep (issue 24): drawn from copies of the sweep's folders and the free pairs beside them.
if [ -f "$results/held_sweep.png" ]; then
  h9=(); h7=(); free=()
  for d in "$results"/held0[79]_s[0-9][0-9][0-9]; do
    s=$(basename "$d"); mkdir -p "$work/$s" && cp -r "$d/fields" "$d/summary.json" "$work/$s/" || fail "copy $s"
    case $s in held09_*) h9+=("$work/$s") ;; *) h7+=("$work/$s") ;; esac
  done
  for t in two09 two07; do
    [ -d "$results/$t" ] && mkdir -p "$work/sweep-$t" && cp -r "$results/$t/fields" "$results/$t/summary.json" "$work/sweep-$t/"
  done
  args=(--held "${h9[@]}"); [ -d "$work/sweep-two09" ] && args+=(--free "$work/sweep-two09")
  [ ${#h7[@]} -gt 0 ] && args+=(--held-with "${h7[@]}") && [ -d "$work/sweep-two07" ] && args+=(--free-with "$work/sweep-two07")
  "$bin" render-sweep "${args[@]}" --out "$work/held_sweep.png" > "$work/sweep.log" 2>&1 || { cat "$work/sweep.log"; fail "render-sweep"; }
  "$bin" compare "$work/held_sweep.png" "$results/held_sweep.png" --diff "$work/held_sweep-diff.png" ||
    fail "held_sweep.png differs from the published figure (diff in $work)"
  echo "ok: held_sweep.png redrawn pixel for pixel"
fi
