#!/usr/bin/env bash
# Statistics of an earlier vibrobed (tests/data/layout5: one intruder, 12 cycles, statistics layout 5, whose
# maps hold n and K_x but not K_z): `analyze` reads them and says K_z is absent; `--resume` is refused before
# any work, naming why and what to do; `merge` with a run of this vibrobed is refused the same way; and the
# folder is left as it was.
set -uo pipefail
bin=$1; work=$2
data=$(dirname "$0")/../data/layout5
rm -rf "$work"; mkdir -p "$work"; cp -r "$data" "$work/old"
fail() { echo "FAIL: $*"; exit 1; }
sum() { (cd "$work/old" && find . -type f ! -path './fields/*' ! -name summary.json ! -name run.lock | sort | xargs md5sum); }
"$bin" analyze "$work/old" > "$work/analyze.log" 2>&1 || { cat "$work/analyze.log"; fail "analyze of layout-5 statistics"; }
grep -q "K̄z maps are absent" "$work/analyze.log" || fail "analyze did not say K_z is absent"
[ -f "$work/old/fields/n1.npy" ] && [ -f "$work/old/fields/k1.npy" ] || fail "n1 or k1 missing"
[ -e "$work/old/fields/kz1.npy" ] && fail "kz1 written from statistics that have no K_z"
before=$(sum)
if "$bin" run --out "$work/old" --resume --cycles 15 -q > "$work/resume.log" 2>&1; then fail "resume accepted"; fi
grep -q "cannot be continued: extend the run with the vibrobed that made it" "$work/resume.log" ||
  { cat "$work/resume.log"; fail "resume refused without the reason"; }
[ "$(grep -c 'error' "$work/resume.log")" -eq 1 ] || { cat "$work/resume.log"; fail "not one error"; }
[ "$(sum)" = "$before" ] || fail "the refused resume changed the folder"
"$bin" run "$data/scene.toml" --out "$work/new" --set run.seed=2 -q || fail "a new run of the same scene"
if "$bin" merge "$work/merged" "$work/old" "$work/new" > "$work/merge.log" 2>&1; then fail "merge accepted"; fi
grep -q "merge runs made by one version" "$work/merge.log" || { cat "$work/merge.log"; fail "merge refused without the reason"; }
[ -e "$work/merged/fields" ] && fail "a refused merge left fields"
[ -f "$work/new/fields/kz1.npy" ] || fail "the new run has no kz1"
echo "ok: layout-5 statistics analyse without K_z; resume and merge refused with the reason"
