#!/usr/bin/env bash
# N cycles in one process == N/2 cycles, then --resume --cycles N in a fresh process, bit for bit.
set -euo pipefail
bin=$1; work=$2
scene=$(dirname "$0")/../data/small.toml
rm -rf "$work"; mkdir -p "$work"
"$bin" run "$scene" --out "$work/whole" --cycles 6 -q
"$bin" run "$scene" --out "$work/split" --cycles 3 -q
"$bin" run --out "$work/split" --resume --cycles 6 -q
h1=$(grep '"state_hash"' "$work/whole/summary.json")
h2=$(grep '"state_hash"' "$work/split/summary.json")
echo "uninterrupted: $h1"; echo "resumed:       $h2"
[ "$h1" = "$h2" ] || { echo "FAIL: resumed run differs"; exit 1; }
# The floor-force series survived the resume too.
c1=$(grep -A6 '"floor_force_balance"' "$work/whole/summary.json" | grep '"mean_floor_force_N"')
c2=$(grep -A6 '"floor_force_balance"' "$work/split/summary.json" | grep '"mean_floor_force_N"')
[ "$c1" = "$c2" ] || { echo "FAIL: floor force series differs: $c1 vs $c2"; exit 1; }
# Same seed, same hash, in a fresh process.
"$bin" run "$scene" --out "$work/again" --cycles 6 -q
h3=$(grep '"state_hash"' "$work/again/summary.json")
[ "$h1" = "$h3" ] || { echo "FAIL: same seed gave another state"; exit 1; }
echo "ok (small)"
# A member of a replica set extended from its own folder (no SCENE: its scene.toml holds the member's seed,
# which must not be seeded again) gives the member run for the whole length at once.
member=(--set stats.enabled=true --replica 1 --of 3 -q)
"$bin" run "$scene" "${member[@]}" --out "$work/member_whole" --cycles 6
"$bin" run "$scene" "${member[@]}" --out "$work/member_split" --cycles 3
"$bin" run --out "$work/member_split" --resume "${member[@]}" --cycles 6
m1=$(grep '"state_hash"' "$work/member_whole/summary.json")
m2=$(grep '"state_hash"' "$work/member_split/summary.json")
[ "$m1" = "$m2" ] || { echo "FAIL: member 1 of 3 extended from its folder differs: $m1 vs $m2"; exit 1; }
echo "ok (replica member)"
# A bed kept sorted by cell (≥ 8192 disks, stepped a tile at a time): its storage order is part of the saved
# state, and the statistics see the particles in the given order on both sides of the resume.
wide=(--set bed.hosts=9000 bed.width=1.8 intruders.count=1 stats.enabled=true)
"$bin" run "$scene" "${wide[@]}" --out "$work/wide_whole" --cycles 2 -q
"$bin" run "$scene" "${wide[@]}" --out "$work/wide_split" --cycles 1 -q
"$bin" run --out "$work/wide_split" --resume --cycles 2 -q
w1=$(grep '"state_hash"' "$work/wide_whole/summary.json")
w2=$(grep '"state_hash"' "$work/wide_split/summary.json")
echo "wide, uninterrupted: $w1"; echo "wide, resumed:       $w2"
[ "$w1" = "$w2" ] || { echo "FAIL: resumed wide run differs"; exit 1; }
for f in "$work"/wide_whole/fields/*.npy; do
  cmp -s "$f" "$work/wide_split/fields/$(basename "$f")" || { echo "FAIL: wide field $(basename "$f") differs"; exit 1; }
done
echo "ok (wide)"
# A one-intruder run whose Δ figure made it a reference (a plan's cached one, named only in its summary.json),
# extended from its own folder: the longer run is analysed against that reference again and keeps its Δ
# fields (it used to drop them: no scene named a reference). One whose recorded reference is gone is refused
# before it simulates, and its fields stay.
{ cat "$scene"; printf '[[figure]]\nfield = "dn1"\n'; } > "$work/one.toml"
"$bin" run "$work/one.toml" --set intruders.count=1 --out "$work/one" --cycles 3 -q
n1=$(ls "$work/one/fields" | grep -c '^dband1' || true)
[ "$n1" -gt 0 ] || { echo "FAIL: the one-intruder run wrote no Δ band fields"; exit 1; }
"$bin" run --out "$work/one" --resume --cycles 6 -q
n2=$(ls "$work/one/fields" | grep -c '^dband1' || true)
[ "$n2" = "$n1" ] || { echo "FAIL: extended from its folder, the run has $n2 Δ band files, not $n1"; exit 1; }
grep -q '"reference": "\.\./\.cache/reference/' "$work/one/summary.json" ||
  { echo "FAIL: the extended run was not analysed against its reference"; exit 1; }
mv "$work/.cache/reference" "$work/.cache/gone"
before=$(ls "$work/one/fields" | wc -l)
set +e
out=$("$bin" run --out "$work/one" --resume --cycles 9 -q 2>&1); rc=$?
set -e
mv "$work/.cache/gone" "$work/.cache/reference"
[ $rc -eq 2 ] && echo "$out" | grep -q "which is gone" ||
  { echo "FAIL: a gone reference was not refused (exit $rc): $out"; exit 1; }
[ "$(ls "$work/one/fields" | wc -l)" = "$before" ] || { echo "FAIL: the refused run changed its fields"; exit 1; }
echo "ok (a resumed run keeps its reference)"
# A replica set analysed against a reference (stats.reference on the command line), resumed with its scene but
# without that key: each replica and the merged set are analysed against the recorded reference again and keep
# their Δ fields (they used to be dropped, 193 → 150 fields on this bed); one recorded but gone is refused.
set=(--set stats.enabled=true --replicas 2 -q)
"$bin" run "$scene" --out "$work/set_ref" --cycles 6 --set intruders.count=0 stats.enabled=true -q
"$bin" run "$scene" "${set[@]}" --out "$work/set" --cycles 6 --set stats.reference="$work/set_ref"
dirs=("$work/set" "$work/set/replicas/r0" "$work/set/replicas/r1")
declare -A before
for d in "${dirs[@]}"; do before[$d]=$(ls "$d/fields" | grep -c '^dn' || true); done
"$bin" run "$scene" "${set[@]}" --out "$work/set" --resume --cycles 9
for d in "${dirs[@]}"; do
  after=$(ls "$d/fields" | grep -c '^dn' || true)
  [ "$after" -ge "${before[$d]}" ] && [ "${before[$d]}" -gt 0 ] ||
    { echo "FAIL: $d has $after Δn fields after the resume, ${before[$d]} before"; exit 1; }
done
mv "$work/set_ref" "$work/set_gone"
set +e
out=$("$bin" run "$scene" "${set[@]}" --out "$work/set" --resume --cycles 12 2>&1); rc=$?
set -e
[ "$rc" -ne 0 ] && grep -q "which is gone" <<< "$out" ||
  { echo "FAIL: a replica set whose reference is gone was not refused (exit $rc): $out"; exit 1; }
echo "ok (a resumed replica set keeps its reference)"
