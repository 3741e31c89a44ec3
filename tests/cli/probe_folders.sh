#!/usr/bin/env bash
# Run folders under a hostile probe (issue 27): --out never writes into a folder that is not a run's, nor over
# the scene it reads; run.lock and temporaries are never followed through links or pipes; SIGHUP stops like
# SIGTERM; commands that write into a run folder take its lock; outputs never overwrite a run's inputs; any scene
# file name can be checked; the shared reference cache and a lost scene.toml are explained.
set -uo pipefail
bin=$1; work=$2
here=$(cd "$(dirname "$0")" && pwd)
scene=$here/../data/small.toml
rm -rf "$work"; mkdir -p "$work"
cd "$work" || exit 1
export GALLIUM_DRIVER=llvmpipe
pids=()
cleanup() { for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done; }
trap cleanup EXIT
FAIL_CHARS=600 EXPECT_SECONDS=20
source "$here/probe_lib.sh"
json() { /usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))$2)" "$1"; }
wait_lock() { for _ in $(seq 200); do [ -s "$1/run.lock" ] && return 0; sleep 0.05; done; return 1; }
stats=(--set stats.enabled=true)

# Item 7: --out must be missing, empty or a vibrobed run folder (it holds run.lock, which every command that
# writes into a folder creates first); the scene read is never written over.
mkdir own
{ echo "# my notes"; cat "$scene"; } > own/scene.toml
before=$(sha256sum own/scene.toml)
expect_error "not a vibrobed run folder" run own/scene.toml --out own --cycles 1
[ "$before" = "$(sha256sum own/scene.toml)" ] || fail "run replaced the scene file it read"
[ ! -e own/run.lock ] || fail "the refused run left a lock in the user's folder"
mkdir data; echo 1 > data/keep.txt
folder_rule=0
expect_error "not a vibrobed run folder" run "$scene" --out data --cycles 1 && folder_rule=1
expect_error "not a vibrobed run folder" plan "$scene" --out data
expect_error "not a vibrobed run folder" merge data a b
# The root folder (only probed when the rule holds: old code wrote a run into /).
[ $folder_rule = 1 ] && expect_error "not a vibrobed run folder" run "$scene" --out / --cycles 1
mkdir empty
"$bin" run "$scene" --out empty --cycles 1 -q >/dev/null 2>&1 || fail "an empty --out folder was refused"
"$bin" run "$scene" --out fresh/run --cycles 1 -q >/dev/null 2>&1 || fail "a missing --out folder was refused"
# A run folder's own scene.toml resumes in place.
"$bin" run fresh/run/scene.toml --out fresh/run --resume --cycles 2 -q >/dev/null 2>&1 ||
  fail "resuming with the folder's own scene.toml was refused"
mkdir -p set/replicas/r1; touch set/run.lock; echo 1 > set/replicas/r1/keep.txt
expect_error "set/replicas/r1 is not a vibrobed run folder" run "$scene" --out set --replicas 2 --cycles 1 \
  "${stats[@]}"
[ ! -e set/replicas/r0 ] || fail "a refused replica set made replica 0's folder"

# Item 8: run.lock is never followed (a link) nor waited on (a FIFO); an open of either is refused.
mkdir lnk; echo "precious data" > victim; ln -s ../victim lnk/run.lock
expect_error "symbolic link" run "$scene" --out lnk --cycles 1
[ "$(cat victim)" = "precious data" ] || fail "run.lock followed its link and emptied the victim"
echo "$out" | grep -q "precious" && fail "the refusal printed the link's target: $out"
mkdir fifo; mkfifo fifo/run.lock
expect_error "not a regular file" run "$scene" --out fifo --cycles 1
# A temporary planted as a link to the victim is not written through.
mkdir tmpl
"$bin" run "$scene" --out tmpl --cycles 1 -q >/dev/null 2>&1 || fail "could not make tmpl"
# The links carry the pid the run will have: the subshell's, which exec keeps.
( ln -s ../victim "tmpl/summary.json.tmp.$BASHPID"; ln -s ../../victim "tmpl/checkpoint/state.ckpt.tmp.$BASHPID"
  exec "$bin" run tmpl/scene.toml --out tmpl --resume --cycles 2 -q ) >/dev/null 2>&1 ||
  fail "the resume beside planted links failed"
[ "$(cat victim)" = "precious data" ] || fail "a temporary followed its planted link into the victim"
rm -f tmpl/summary.json.tmp.*

# Item 9: SIGHUP stops a run like SIGTERM: checkpoint, exit 130, and --resume continues.
"$bin" run "$scene" --out hup --cycles 100000 >hup.log 2>&1 &
pid=$!; pids+=($pid)
wait_lock hup || fail "the run did not take its lock"
sleep 1.5
kill -HUP $pid
for _ in $(seq 100); do kill -0 $pid 2>/dev/null || break; sleep 0.1; done
kill -0 $pid 2>/dev/null && { kill -9 $pid; fail "still running 10 s after SIGHUP"; }
wait $pid; rc=$?
[ $rc -eq 130 ] || fail "exit $rc after SIGHUP, expected 130: $(tail -3 hup.log)"
if [ -s hup/checkpoint/state.ckpt ]; then
  c=$(json hup/summary.json "['measured_cycles']")
  "$bin" run --out hup --resume --cycles $((c + 1)) -q >/dev/null 2>&1 || fail "--resume after SIGHUP failed"
  [ "$(json hup/summary.json "['complete']")" = True ] || fail "the resumed run did not complete"
else
  fail "no checkpoint after SIGHUP"
fi

# Item 23: serve stops with exit 130 on SIGINT (as run does), and on SIGHUP with a checkpoint.
for sig in INT HUP; do
  "$bin" serve "$scene" --out "serve_$sig" --port 0 --size 480x360 >"serve_$sig.log" 2>&1 &
  pid=$!; pids+=($pid)
  for _ in $(seq 200); do grep -q 'http://' "serve_$sig.log" && break; sleep 0.1; done
  wait_lock "serve_$sig"; sleep 1
  kill -$sig $pid
  for _ in $(seq 150); do kill -0 $pid 2>/dev/null || break; sleep 0.1; done
  kill -0 $pid 2>/dev/null && { kill -9 $pid; fail "serve still running 15 s after SIG$sig"; }
  wait $pid; rc=$?
  [ $rc -eq 130 ] || fail "serve exited $rc after SIG$sig, expected 130: $(tail -3 "serve_$sig.log")"
  [ -s "serve_$sig/checkpoint/state.ckpt" ] || fail "serve left no checkpoint after SIG$sig"
done

# Item 23: --resume of a folder that lost its scene.toml says so.
"$bin" run "$scene" --out lost --cycles 1 -q >/dev/null 2>&1 || fail "could not make lost"
rm lost/scene.toml
expect_error "lost/scene.toml is missing" run --out lost --resume
expect_error "lost/scene.toml is missing" run "$scene" --out lost --resume --set bed.hosts=120

# Items 10 and 13 need finished runs with fields.
"$bin" run "$scene" --out s1 --cycles 2 -q "${stats[@]}" >/dev/null 2>&1 || fail "could not make s1"
"$bin" run "$scene" --out s2 --cycles 2 -q "${stats[@]}" --set run.seed=3 >/dev/null 2>&1 || fail "no s2"

# Item 10: merge, analyze and render refuse a folder whose run is going, naming it.
"$bin" run "$scene" --out busy --cycles 100000 -q "${stats[@]}" 2>/dev/null &
holder=$!; pids+=($holder)
wait_lock busy || fail "the busy run did not take its lock"
expect_error "in use by another run (pid $holder" merge busy s1 s2
expect_error "in use by another run (pid $holder" analyze busy
expect_error "in use by another run (pid $holder" render busy
kill -9 $holder; wait $holder 2>/dev/null

# Item 13: outputs never overwrite a run's inputs; output names are plain file names, checked at load.
[ -f s1/fields/index.json ] || fail "s1 has no fields"
before=$(sha256sum s1/fields/index.json s1/fields/n2_b3.npy)
expect_error "s1/fields, which holds the run's fields" render s1 --field n2 --bin 3 -o s1/fields/n2_b3.npy
expect_error "s1/fields, which holds the run's fields" claims s1 --markdown s1/fields/index.json
expect_error "s1/summary.json is the run's own summary.json" claims s1 --markdown s1/summary.json
[ "$before" = "$(sha256sum s1/fields/index.json s1/fields/n2_b3.npy)" ] || fail "an output overwrote s1's fields"
for f in '..' '.' 'a/b.png' 'x.txt' 'a\u0000b.png' 'a\nb.png'; do
  { cat "$scene"; printf '[[figure]]\nfield = "dn2"\nfile = "%s"\n' "$f"; } > fig.toml
  expect_error "figure[0].file" check fig.toml
done
expect_error "--out" run "$scene" --out $'bad\tname' --cycles 1
printf '[stats]\nreference = "a\\u0000b"\n' > ctl.toml
expect_error "control character" check ctl.toml

# Item 18: any scene file name can be checked; the run folder gets a safe name derived from it.
for name in "my scene.toml" ".hidden.toml" "été.toml"; do
  grep -v '^name' "$scene" > "$name"
  out=$("$bin" check "$name" 2>&1) || fail "check '$name' failed: $out"
done
out=$("$bin" run "my scene.toml" --cycles 1 -q 2>&1) || fail "run 'my scene.toml' failed: $out"
[ -f out/my_scene/summary.json ] || fail "run 'my scene.toml' did not write out/my_scene: $(ls out)"

# Item 21: two runs needing one cached reference; a corrupt cached reference names the entry to delete.
{ cat "$scene"; printf '[[figure]]\nfield = "dn2"\nslices = [0]\n'; } > fig.toml
"$bin" run fig.toml --out refs/a --cycles 100000 -q 2>/dev/null &
holder=$!; pids+=($holder)
# (The first run measures this machine's throughput first: a few seconds.)
for _ in $(seq 600); do [ -s "$(ls refs/.cache/reference/*/run.lock 2>/dev/null | head -1)" ] && break; sleep 0.1; done
expect_error "being computed by another run (pid $holder" run fig.toml --out refs/b --cycles 100000 -q
echo "$out" | grep -q "another --out" && fail "the shared-reference refusal advises another --out: $out"
kill -9 $holder; wait $holder 2>/dev/null
rm -rf refs/a refs/b refs/.cache/reference
"$bin" run fig.toml --out refs/a --cycles 2 -q >/dev/null 2>&1 || fail "could not make the cached reference"
entry=$(ls -d refs/.cache/reference/*)
head -c 100 "$entry/checkpoint/state.ckpt" > x && mv x "$entry/checkpoint/state.ckpt"
expect_error "delete $entry" run fig.toml --out refs/b --cycles 2 -q

probes_done
