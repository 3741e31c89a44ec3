#!/usr/bin/env bash
# What the outputs say about themselves (issue 27): a run extended and killed at every rename leaves the old
# run or the new one, or a pair every reader refuses, never a mixed set accepted (item 2); temporaries and
# staging folders of dead writers go from every subfolder (14); a shortened block length stays the run's own
# (3); --seconds of no cycle is refused and a merge with an unfinished member says so (6); analyze keeps the
# reference a run recorded and refuses rather than drop its fields (11).
#   probe_fields.sh VIBROBED WORKDIR KILL_AT_RENAME_SO
set -uo pipefail
bin=$1; work=$2; shim=$3
here=$(cd "$(dirname "$0")" && pwd)
scene=$here/../data/small.toml
py=/usr/bin/python3
[ -f "$shim" ] || { echo "FAIL: the shim $shim is not built: cmake --build build --target kill_at_rename"; exit 1; }
rm -rf "$work"; mkdir -p "$work"
cd "$work" || exit 1
FAIL_CHARS=900
source "$here/probe_lib.sh"
have_numpy=1
$py -c 'import numpy' 2>/dev/null || { have_numpy=0; echo "note: $py has no numpy: the Python loader's probes are skipped"; }

# --- Item 2: one extended run (3 → 6 cycles), killed at its 1st, 2nd, … rename until it runs through. --------
# The oracle: what is on disk is the old run (fields/ and summary.json's analysis those of the 3-cycle run), the
# new one, or mixed. A reader may accept only a pure state, and then must give what it gives for that run.
"$bin" run "$scene" --out base --cycles 3 --set stats.enabled=true -q || fail "the base run failed"
cp -a base new
"$bin" run --resume --out new --cycles 6 -q || fail "the extension failed"
# classify DIR: old / new / mixed (fields byte for byte and the summary's analysis)
classify() {
  $py - "$1" <<'EOF'
import filecmp, json, os, sys
d = sys.argv[1]
def same_tree(a, b):
    c = filecmp.dircmp(a, b)
    if c.left_only or c.right_only or c.funny_files:
        return False
    return all(filecmp.cmp(os.path.join(a, f), os.path.join(b, f), shallow=False) for f in c.common_files)
def analysis(x):
    try:
        return json.load(open(os.path.join(x, "summary.json")))["stats"]["fields_hash"]
    except Exception:
        return None
for ref in ("base", "new"):
    if os.path.isdir(os.path.join(d, "fields")) and same_tree(os.path.join(d, "fields"), os.path.join(ref, "fields")) \
            and analysis(d) is not None and analysis(d) == analysis(ref):
        print("old" if ref == "base" else "new"); break
else:
    print("mixed")
EOF
}
# load DIR with the Python loader: prints old / new (the arrays equal that run's), refused, or other
pyload() {
  $py - "$1" "$here/../../python" <<'EOF'
import sys
sys.path.insert(0, sys.argv[2])
import numpy as np
import vibrobed
def arrays(d):
    r = vibrobed.load_run(d)
    return {f.name: (f.value, f.error) for f in r}
try:
    got = arrays(sys.argv[1])
except vibrobed.InconsistentRun as e:
    print("refused"); print(e, file=sys.stderr); sys.exit(0)
def equal(a, b):
    if a.keys() != b.keys():
        return False
    for k in a:
        for x, y in zip(a[k], b[k]):
            if (x is None) != (y is None) or (x is not None and not np.array_equal(x, y, equal_nan=True)):
                return False
    return True
for ref, name in (("base", "old"), ("new", "new")):
    if equal(got, arrays(ref)):
        print(name); break
else:
    print("other")
EOF
}
claims_of() { "$bin" claims "$1" --json 2>&1 | sed "s#\"$1\"#\"RUN\"#g"; }
claims_old=$(claims_of base); claims_new=$(claims_of new)
"$bin" render base --out old.png >/dev/null 2>&1 || fail "render of the base run failed"
"$bin" render new --out new.png >/dev/null 2>&1 || fail "render of the extended run failed"
cmp -s old.png new.png && fail "the old and new runs render alike: the probe cannot tell them apart"
# check_readers WHAT DIR: claims, render and the Python loader accept DIR only when it is the old or the new
# run, and then give what they give for that run; else they refuse naming the repair.
check_readers() {
  local what=$1 d=$2 state out crc got want
  state=$(classify "$d")
  out=$("$bin" claims "$d" --json 2>&1); crc=$?
  if [ $crc -eq 0 ]; then
    [ "$state" != mixed ] || fail "$what: claims accepted a mixed run folder"
    got=$(echo "$out" | sed "s#\"$d\"#\"RUN\"#g")
    want=$claims_old; [ "$state" = new ] && want=$claims_new
    [ "$got" = "$want" ] || fail "$what: claims on the $state run differs from the $state run's claims"
  else
    echo "$out" | grep -q "vibrobed analyze $d" || fail "$what: claims refused without naming the repair: $out"
  fi
  if "$bin" render "$d" --out k.png >/dev/null 2>render.err; then
    [ "$state" != mixed ] || fail "$what: render accepted a mixed run folder"
    cmp -s k.png "$([ "$state" = new ] && echo new.png || echo old.png)" ||
      fail "$what: render of the $state run differs from the $state run's figure"
  else
    grep -q "vibrobed analyze $d" render.err || fail "$what: render refused without naming the repair: $(cat render.err)"
  fi
  if [ $have_numpy = 1 ]; then
    got=$(pyload "$d" 2>py.err)
    case "$got" in
      refused) ;;
      old | new) [ "$state" = "$got" ] || fail "$what: the Python loader read the $got run from a $state folder" ;;
      *) fail "$what: the Python loader accepted a mixed run folder ($got): $(cat py.err)" ;;
    esac
  fi
}
# kill_extension NO_EXCHANGE: the extension killed at its 1st, 2nd, … rename (NO_EXCHANGE=1: as on a file
# system without renameat2's RENAME_EXCHANGE, where the fields' swap is two renames).
kill_extension() {
  local mode=$1 how="rename"
  [ "$mode" = 1 ] && how="rename without RENAME_EXCHANGE"
  n=0; finished=0
  while [ $n -lt 200 ]; do
    n=$((n + 1)); rm -rf k; cp -a base k
    VB_NO_RENAME_EXCHANGE=$mode LD_PRELOAD=$shim VB_KILL_AT_RENAME=$n "$bin" run --resume --out k --cycles 6 -q \
      >/dev/null 2>kill.err; rc=$?
    if [ $rc -ne 137 ]; then
      [ $rc -eq 0 ] || fail "the extension with the shim ($how $n) exited $rc: $(cat kill.err)"
      finished=1; break
    fi
    check_readers "$how $n" k
    # The run goes on from wherever it was killed (the stale lock, the staging folder and temporaries go).
    VB_NO_RENAME_EXCHANGE=$mode LD_PRELOAD=$shim "$bin" run --resume --out k --cycles 6 -q >/dev/null 2>resume.err ||
      fail "$how $n: --resume after the kill failed: $(cat resume.err)"
    [ "$(classify k)" = new ] || fail "$how $n: --resume after the kill did not give the new run"
    left=$(find k -name '*.tmp.*')
    [ -z "$left" ] || fail "$how $n: temporaries left after --resume: $left"
  done
  [ $finished = 1 ] || fail "the extension never ran through under the shim ($how)"
  [ $n -ge 3 ] || fail "the extension made only $((n - 1)) renames: the probe killed nothing of interest"
  echo "item 2: killed at each of $((n - 1)) renames ($how)"
}
kill_extension 0
kill_extension 1
# analyze killed at each of its renames, from what a kill at the fields' swap leaves (the checkpoint of 6
# cycles and its scene.toml, fields and summary of 3): analyze writes the 6-cycle analysis.
rm -rf a0; cp -a base a0; cp new/checkpoint/state.ckpt a0/checkpoint/state.ckpt; cp new/scene.toml a0/scene.toml
m=0; finished=0
while [ $m -lt 50 ]; do
  m=$((m + 1)); rm -rf a; cp -a a0 a
  LD_PRELOAD=$shim VB_KILL_AT_RENAME=$m "$bin" analyze a >/dev/null 2>kill.err; rc=$?
  if [ $rc -ne 137 ]; then
    [ $rc -eq 0 ] || fail "analyze with the shim (rename $m) exited $rc: $(cat kill.err)"
    finished=1; break
  fi
  check_readers "analyze, rename $m" a
done
[ $finished = 1 ] || fail "analyze never ran through under the shim"
[ "$(classify a)" = new ] || fail "analyze of the 6-cycle checkpoint did not give the new run's fields"
echo "item 2: analyze killed at each of $((m - 1)) renames"

# --- Item 14: dead writers' temporaries and staging folders in every subfolder go; live ones stay. ----------
for sub in fields figures frames export/npy checkpoint; do
  mkdir -p "new/$sub"; touch "new/$sub/x.tmp.4194303" "new/$sub/y.tmp.$$"
done
mkdir -p new/fields.tmp.4194303 new/replicas/r0; touch new/fields.tmp.4194303/n1.npy new/replicas/r0/run.lock
touch new/replicas/r0/z.tmp.4194303   # another run's folder: cleaned when that run's lock is taken
"$bin" run --resume --out new --cycles 6 -q 2>/dev/null || fail "the run over planted temporaries failed"
left=$(find new -name '*.tmp.4194303' -not -path 'new/replicas/r0/*')
[ -z "$left" ] || fail "dead writers' temporaries left: $left"
# (fields/ itself is replaced whole by the run, live temporary and all)
[ "$(find new -name "*.tmp.$$" -not -path 'new/fields/*' | wc -l)" -eq 4 ] || fail "a live process's temporary was removed"
[ -e new/replicas/r0/z.tmp.4194303 ] || fail "a nested run folder was cleaned without its lock"
find new -name "*.tmp.$$" -delete

# --- Item 3: a block length shortened for a short run is that run's own. ------------------------------------
printf '[stats]\nenabled = true\nblock_cycles = 50\n[[export]]\nformat = "npy"\nfields = ["n0"]\n' > blocks.toml
"$bin" run blocks.toml --out blocks --cycles 3 --set bed.hosts=200 --set bed.width=0.04 --set intruders.count=0 -q \
  >/dev/null 2>&1 || fail "the 3-cycle run with an export failed"
grep -q '^block_cycles = 50' blocks/scene.toml || fail "scene.toml does not keep stats.block_cycles = 50: $(grep block_cycles blocks/scene.toml)"
grep -q '"block_cycles": 1' blocks/summary.json || fail "summary.json does not say the run's blocks are 1 cycle"
out=$("$bin" run --resume --out blocks --cycles 120 -q 2>&1) || fail "extending the short run failed: $out"
echo "$out" | grep -q "keeps 1-cycle blocks" || fail "extending the short run did not say it keeps 1-cycle blocks: $out"
$py -c 'import json,sys; j=json.load(open(sys.argv[1])); n=" ".join(j.get("notes", []))
sys.exit(0 if "keeps 1-cycle blocks" in n and "--out NEW" in n else 1)' blocks/summary.json ||
  fail "summary.json of the extended run has no note about its 1-cycle blocks"

# --- Item 6: --seconds of no cycle; a merge with an interrupted member. -------------------------------------
out=$("$bin" run "$scene" --out zero --seconds 0.001 -q 2>&1); rc=$?
[ $rc -eq 2 ] || fail "--seconds 0.001 exited $rc, expected 2: $out"
for w in "--seconds 0.001" "rounds to 0" "period T =" "at least"; do
  echo "$out" | grep -qF -- "$w" || fail "the --seconds refusal lacks '$w': $out"
done
[ ! -e zero ] || fail "the --seconds refusal created its folder"
"$bin" run "$scene" --out m1 --cycles 3 --set stats.enabled=true --set run.seed=21 -q || fail "merge member 1 failed"
"$bin" run "$scene" --out m2 --cycles 100000 --set stats.enabled=true --set run.seed=22 -q 2>/dev/null &
pid=$!
for _ in $(seq 200); do [ -s m2/run.lock ] && break; sleep 0.05; done
sleep 1.5; kill -INT $pid; wait $pid; rc=$?
[ $rc -eq 130 ] || fail "the interrupted member exited $rc, expected 130"
"$bin" merge merged m1 m2 >/dev/null 2>merge.err || fail "merging an interrupted member failed: $(cat merge.err)"
$py -c 'import json,sys; j=json.load(open(sys.argv[1]))
sys.exit(0 if j["complete"] is False and j.get("incomplete_members") == ["../m2"] else 1)' merged/summary.json ||
  fail "the merge of an interrupted member says complete or does not name it: $(grep -A3 -E 'complete' merged/summary.json)"
grep -q "m2 is not a finished run" merge.err || fail "merge did not say m2 is unfinished: $(cat merge.err)"

# --- Item 11: analyze keeps the reference the run recorded (a plan's cached one) and never drops fields. -----
printf '[stats]\nenabled = true\nblock_cycles = 2\n[[export]]\nformat = "npy"\nfields = ["dn1"]\n' > one.toml
"$bin" run one.toml --out out/one --cycles 4 --set bed.hosts=200 --set bed.width=0.04 --set intruders.count=1 -q \
  >/dev/null 2>&1 || fail "the run with a cached reference failed"
grep -q '"reference": "../.cache/reference/' out/one/summary.json || fail "summary.json does not record the cached reference"
names() { $py -c 'import json,sys; print(" ".join(sorted(e["name"] for e in json.load(open(sys.argv[1]))["fields"])))' "$1/fields/index.json"; }
before=$(names out/one)
echo "$before" | grep -qw dn1 || fail "the run has no dn1 to keep"
out=$("$bin" analyze out/one 2>&1) || fail "analyze with the recorded reference failed: $out"
[ "$(names out/one)" = "$before" ] || fail "analyze changed the fields: $before → $(names out/one)"
echo "$out" | grep -q "reference" || fail "analyze did not say which reference it used: $out"
mv out/.cache out/cache.moved
sum_before=$(sha256sum out/one/summary.json out/one/fields/index.json)
out=$("$bin" analyze out/one 2>&1); rc=$?
[ $rc -eq 2 ] || fail "analyze without its recorded reference exited $rc, expected 2: $out"
for w in "is gone" "--reference"; do echo "$out" | grep -qF -- "$w" || fail "analyze's refusal lacks '$w': $out"; done
[ "$sum_before" = "$(sha256sum out/one/summary.json out/one/fields/index.json)" ] || fail "the refused analyze wrote"
out=$("$bin" analyze out/one --reference out/cache.moved/reference/* 2>&1) || fail "analyze --reference failed: $out"
[ "$(names out/one)" = "$before" ] || fail "analyze --reference changed the fields"

probes_done
