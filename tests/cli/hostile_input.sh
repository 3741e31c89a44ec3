#!/usr/bin/env bash
# Hostile input (issue 14): every probe gets one clear error (exit 2) before any work starts, naming the key or
# flag, and leaves no folder or file behind; two runs never share a folder; a dead run's lock and temporaries
# are recognised.
set -uo pipefail
bin=$1; work=$2
here=$(cd "$(dirname "$0")" && pwd)
scene=$here/../data/small.toml
rm -rf "$work"; mkdir -p "$work"
cd "$work" || exit 1
FAIL_CHARS=600
source "$here/probe_lib.sh"

# Defect 2: one key must not size an allocation beyond memory; refused before the run with the key and the size.
expect_error "stats.pixel" run --out mem --set stats.enabled=true --set stats.pixel=1e-5 --cycles 1
echo "$out" | grep -q "GB" || fail "memory refusal does not say how much: $out"
[ ! -e mem ] || fail "the memory refusal created its folder"
expect_error "stats.pixel" plan --set stats.enabled=true --set stats.pixel=1e-5
expect_error "memory" run --out mem --set stats.enabled=true --set stats.height=5 --set stats.pixel=0.0005 --cycles 1

# Defect 3: flags are checked like the keys they stand for, naming the flag.
for v in nan inf 1e300 -1; do expect_error "--seconds $v" run --out flags --seconds "$v"; done
expect_error "--cycles -5" run --out flags --cycles -5
expect_error "--cycles 99999999999999999999" run --out flags --cycles 99999999999999999999
expect_error "--cycles 1.5" run --out flags --cycles 1.5
[ ! -e flags ] || fail "a refused flag created its folder"
expect_error "--seconds nan" serve --seconds nan --port 0
expect_error "--seconds 1e300 (movie.seconds)" movie --seconds 1e300 --out mv

# Defect 10: names and paths. A name cannot leave out/; a folder or a device is not a scene.
printf '[scene]\nname = "../../escape"\n[run]\ncycles = 1\n' > escape.toml
expect_error "cannot name a run folder" run escape.toml
[ ! -e ../escape ] && [ ! -e ../../escape ] && [ ! -e out ] || fail "a scene name made a folder outside out/"
mkdir -p adir
expect_error "it is a folder" run adir --out d
expect_error "not a regular file" run /dev/zero --out z
expect_error "not a regular file" check /dev/zero

# Defect 11: compare reads at most a bounded image, refuses folders, never overwrites its inputs.
/usr/bin/python3 "$here/make_pngs.py" . || fail "could not write the test PNGs"
expect_error "claims 65535×65535" compare huge.png small.png
expect_error "claims 9000×9000" compare bomb.png small.png
# Issue 27, item 17: a small file inflating to the reader's 64 Mpixel made compare take about 1 GB; its
# default is 16 Mpixel, the refusal names the file, its sizes and the flag that raises it.
expect_error "claims 4096×4097" compare big.png small.png
echo "$out" | grep -q "big.png (.* bytes)" || fail "the pixel refusal does not name the file and its size: $out"
echo "$out" | grep -qF -- "--max-pixels" || fail "the pixel refusal does not name --max-pixels: $out"
out=$(timeout 60 "$bin" compare big.png big.png --max-pixels 20000000 2>&1) ||
  fail "compare --max-pixels 20000000 did not read a 16.8 Mpixel image: $out"
expect_error "--max-pixels 0" compare small.png small.png --max-pixels 0
expect_error "--max-pixels 99999999999" compare small.png small.png --max-pixels 99999999999
expect_error "it is a folder" compare adir small.png
cp small.png b.png
before=$(sha256sum b.png)
expect_error "would overwrite it" compare small.png b.png --diff b.png
expect_error "would overwrite it" compare small.png b.png --diff ./b.png
[ "$before" = "$(sha256sum b.png)" ] || fail "compare --diff overwrote its input"

# Defect 12: messages name what the user wrote.
expect_error "--set contact.restitution=2: contact.restitution" run "$scene" --out m1 --set contact.restitution=2
echo "$out" | grep -q "small.toml" && fail "a --set error blames the scene file: $out"
expect_error "spans several lines" run "$scene" --out m2 --set $'bed.hosts=40\n[foo]'
expect_error "bed.hosts = 400000 (1.155e+05 layers)" run --out m3 --set intruders.count=0 --set bed.hosts=400000 --set bed.width=0.006
echo "$out" | grep -q "intruders" && fail "a bed without intruders blames intruders: $out"
expect_error "--set intruders.positions=[[100,-100]]: intruders.positions[0]" run --out m4 --set 'intruders.positions=[[100,-100]]'
printf '[[particle]]\nspecies = "host"\nx = 0.01\nz = 0.01\nvz = 1e300\n' > fast.toml
expect_error "vz = 1e+300 is out of range" run fast.toml --out m5
[ "$(echo "$out" | wc -c)" -lt 300 ] || fail "the particle error prints a 300-digit number: $out"
printf '[scene]\nname = "rate"\n[[movie]]\nseconds = 0.05\nrate = 7\nsize = "320x240"\n' > rate.toml
expect_error "movie[0].rate = 7" run rate.toml --out m6
echo "$out" | grep -q -- "--rate" && fail "the movie.rate error names --rate: $out"

# Defect 4: a second run into a folder in use is refused, naming the holder; a killed run's lock is stale.
"$bin" run "$scene" --out busy --cycles 100000 -q 2>/dev/null &
holder=$!
for _ in $(seq 100); do [ -s busy/run.lock ] && break; sleep 0.1; done
[ -s busy/run.lock ] || { fail "the first run did not take its lock"; sleep 3; }
expect_error "in use by another run (pid $holder" run "$scene" --out busy --cycles 2 --set run.seed=2
kill -9 $holder; wait $holder 2>/dev/null
touch busy/checkpoint/state.ckpt.tmp.4194303     # a dead writer's temporary (no such pid)
touch "busy/checkpoint/state.ckpt.tmp.$$"        # a live process's: left alone
out=$("$bin" run "$scene" --out busy --cycles 2 -q 2>&1) || fail "the run after kill -9 was refused: $out"
echo "$out" | grep -q "no longer running" || fail "the stale lock was not reported: $out"
[ ! -e busy/checkpoint/state.ckpt.tmp.4194303 ] || fail "a dead writer's temporary was left behind"
[ -e "busy/checkpoint/state.ckpt.tmp.$$" ] || fail "a live process's temporary was removed"
[ ! -s busy/run.lock ] || fail "a finished run left its lock: $(cat busy/run.lock)"
probes_done
