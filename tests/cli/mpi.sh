#!/usr/bin/env bash
# MPI ensembles (issue 13 §2): `mpirun -np 2 vibrobed run … --replicas R` merges bit for bit what the same replicas
# give on threads and as array-job members (`--replica K --of R` + `vibrobed merge`, in any order); a member
# missing or given twice is refused by name; kill −9 mid-job then --resume gives the uninterrupted result; a rank
# given a bad scene, or another scene than rank 0, fails the whole job with that error.
# Usage: mpi.sh VIBROBED WORKDIR. Exit 77 (skipped) without mpirun or without MPI built in.
set -uo pipefail
bin=$(realpath "$1"); work=$2
scene=$(realpath "$(dirname "$0")/../data/small.toml")
command -v mpirun >/dev/null || { echo "SKIPPED: mpirun not found (apt-get install openmpi-bin)"; exit 77; }
mpi=(mpirun --oversubscribe -np 2)
[ "$(id -u)" -eq 0 ] && mpi=(mpirun --allow-run-as-root --oversubscribe -np 2)
rm -rf "$work"; mkdir -p "$work"; cd "$work"
fail() { echo "FAIL: $*"; exit 1; }
fields() { (cd "$1/fields" && cat $(ls *.npy | sort) | md5sum | cut -d' ' -f1); }
# summary.json without what names folders or measures wall time
stats_of() {
  /usr/bin/python3 -c 'import json,sys; j=json.load(open(sys.argv[1]))
for k in ("merged_from","wall_seconds"): j.pop(k,None)
j.get("stats",{}).pop("fields_dir",None); print(json.dumps(j,sort_keys=True))' "$1/summary.json" | md5sum | cut -d' ' -f1
}
S=("$scene" --set stats.enabled=true --cycles 40 -q)

"${mpi[@]}" "$bin" run "${S[@]}" --out mpi --replicas 3 > mpi.log 2>&1
rc=$?
if grep -q "built without MPI" mpi.log; then echo "SKIPPED: this vibrobed was built without MPI"; exit 77; fi
[ $rc -eq 0 ] || { cat mpi.log; fail "mpirun -np 2 --replicas 3 exited $rc"; }
"$bin" run "${S[@]}" --out threads --replicas 3 || fail "threaded replicas"
for k in 2 0 1; do "$bin" run "${S[@]}" --out member$k --replica $k --of 3 || fail "member $k"; done
"$bin" merge array member2 member0 member1 > /dev/null || fail "merge of the members"
f=$(fields threads)
for d in mpi array; do
  [ "$(fields $d)" = "$f" ] || fail "$d: fields differ from the threaded replicas"
  [ "$(stats_of $d)" = "$(stats_of threads)" ] || fail "$d: summary differs from the threaded replicas"
done
for k in 0 1 2; do
  a=$(grep '"state_hash"' mpi/replicas/r$k/summary.json); b=$(grep '"state_hash"' member$k/summary.json)
  [ "$a" = "$b" ] || fail "replica $k: state $a under MPI, $b as an array member"
done
echo "ok: MPI, threads and array members merge bit for bit ($f)"

out=$("$bin" merge bad member0 member2 2>&1) && fail "an incomplete set merged"
echo "$out" | grep -q "member(s) 1 missing" || fail "missing member not named: $out"
out=$("$bin" merge bad member0 member1 member1 member2 2>&1) && fail "a duplicated member merged"
echo "$out" | grep -q "replica 1 of 3 is given twice" || fail "duplicate not named: $out"
echo "ok: incomplete and duplicated sets refused by name"

# kill −9 mid-job, then --resume: the uninterrupted result. Checkpoints every 0.6 s of wall time.
K=("$scene" --set stats.enabled=true run.checkpoint_minutes=0.01 --cycles 300 -q)
"$bin" run "${K[@]}" --out whole --replicas 2 || fail "uninterrupted run"
setsid "${mpi[@]}" "$bin" run "${K[@]}" --out killed --replicas 2 > killed.log 2>&1 &
pid=$!
for _ in $(seq 1 300); do
  [ -f killed/replicas/r0/checkpoint/state.ckpt ] && [ -f killed/replicas/r1/checkpoint/state.ckpt ] && break
  sleep 0.1
done
sleep 1.5
kill -9 -- -$pid 2>/dev/null; wait $pid 2>/dev/null
# Open MPI may start the ranks outside mpirun's process group; a scheduler kills the whole job, so kill every rank
# of it (those running in this folder) and wait until none holds the run folder's lock.
ranks() { for p in $(pgrep -f -- "--out killed --replicas 2"); do
  [ "$(readlink /proc/$p/cwd 2>/dev/null)" = "$PWD" ] && echo "$p"; done; }
for _ in $(seq 1 100); do r=$(ranks); [ -z "$r" ] && break; kill -9 $r 2>/dev/null; sleep 0.1; done
[ -z "$(ranks)" ] || fail "the killed job's ranks did not exit"
[ -f killed/summary.json ] && grep -q '"complete": true' killed/summary.json && fail "the job finished before it was killed: lengthen it"
"${mpi[@]}" "$bin" run "${K[@]}" --out killed --replicas 2 --resume > resumed.log 2>&1 || { cat resumed.log; fail "--resume after kill -9"; }
[ "$(fields killed)" = "$(fields whole)" ] || fail "resumed after kill -9: fields differ from the uninterrupted run"
echo "ok: kill -9 then --resume equals the uninterrupted run"

# A rank given a bad scene ends the job with its error; so does a rank given another scene than rank 0.
printf '[bed]\nhosts = -4\n' > bad.toml
one=(-np 1)
base=("${mpi[@]:0:${#mpi[@]}-2}")
"${base[@]}" "${one[@]}" "$bin" run "${S[@]}" --out badjob --replicas 2 : "${one[@]}" "$bin" run bad.toml --set stats.enabled=true --out badjob --replicas 2 -q > bad.log 2>&1 && fail "a job with a bad scene on rank 1 succeeded"
grep -q "bed.hosts" bad.log || { cat bad.log; fail "the bad rank's error (bed.hosts) is not in the job's output"; }
"${base[@]}" "${one[@]}" "$bin" run "${S[@]}" --out mixed --replicas 2 : "${one[@]}" "$bin" run "${S[@]}" --set contact.restitution=0.8 --out mixed --replicas 2 > mixed.log 2>&1 && fail "ranks with different scenes ran"
grep -q "rank 1 of this MPI job was given another scene" mixed.log || { cat mixed.log; fail "mismatched ranks not named"; }
out=$("${mpi[@]}" "$bin" run "${S[@]}" --out single 2>&1) && fail "a single run under mpirun -np 2 ran"
echo "$out" | grep -q "give --replicas N" || fail "single run under MPI: $out"
echo "ok: bad and mismatched ranks end the job with their error"
