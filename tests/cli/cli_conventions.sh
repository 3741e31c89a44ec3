#!/usr/bin/env bash
# Issue 28 §6, the command line's conventions (and §3's figure file names): usage errors exit 2 with one line
# naming the flag and where help is, an unknown command is named, `check --strict`, Ctrl-C while settling
# checkpoints, a resumed run keeps its name, DIR/log.csv survives a resume byte for byte, and a figure is
# never written as PNG under another extension.
set -uo pipefail
bin=$1; work=$2
here=$(cd "$(dirname "$0")" && pwd)
scene=$here/../data/small.toml
rm -rf "$work"; mkdir -p "$work"
cd "$work" || exit 1
FAIL_CHARS=600
source "$here/probe_lib.sh"
# Stricter than probe_lib's: the whole output is the one line 'vibrobed: error: …PATTERN…'.
expect_error() {  # expect_error PATTERN ARGS...
  local pat=$1; shift
  out=$(timeout 60 "$bin" "$@" 2>&1); rc=$?
  [ $rc -eq 2 ] || { fail "'$*' exited $rc, expected 2: $out"; return; }
  [ "$(echo "$out" | wc -l)" -eq 1 ] || { fail "'$*' printed more than one line: $out"; return; }
  case $out in "vibrobed: error: "*) ;; *) fail "'$*' does not start 'vibrobed: error: ': $out"; return ;; esac
  echo "$out" | grep -qF -- "$pat" || fail "'$*' error lacks '$pat': $out"
}
expect_usage() {  # expect_usage PATTERN ARGS...: exit 2, one line 'vibrobed: error: …PATTERN… --help'
  local pat=$1; shift
  out=$(timeout 60 "$bin" "$@" 2>&1); rc=$?
  [ $rc -eq 2 ] || { fail "'$*' exited $rc, expected 2: $out"; return; }
  [ "$(echo "$out" | wc -l)" -eq 1 ] || { fail "'$*' printed more than one line: $out"; return; }
  case $out in "vibrobed: error: "*) ;; *) fail "'$*' does not start 'vibrobed: error: ': $out"; return ;; esac
  echo "$out" | grep -qF -- "$pat" || { fail "'$*' error lacks '$pat': $out"; return; }
  echo "$out" | grep -qF -- "--help" || fail "'$*' error gives no --help hint: $out"
}

# 1. Usage errors CLI11 finds exit 2 (not 104, 106, 109, …), naming the flag; help and version exit 0.
expect_usage "--bogus" run --bogus
expect_usage "did you mean --field?" render somewhere --feild dn1
expect_usage "dir is required" render
expect_usage "--rms = abc" compare a.png b.png --rms abc
expect_usage "--replicas = x" run --replicas x
expect_usage "--out" run --out
expect_usage "a command is required" bench
expect_usage "vibrobed run --help" run --set
"$bin" --help > help.txt 2>&1 || fail "--help exited $?"
"$bin" run --help > help.txt 2>&1 || fail "run --help exited $?"
"$bin" --version > help.txt 2>&1 || fail "--version exited $?"
[ ! -e out ] || fail "a usage error created out/"

# 2. An unknown command is named, with the nearest and the list of commands.
expect_usage "unknown command 'frobnicate'" frobnicate
echo "$out" | grep -qF "(commands: run, plan," || fail "the unknown command's error does not list the commands: $out"
expect_usage "unknown command 'rn'; did you mean run?" rn --out x
expect_usage "unknown command 'thruput' of vibrobed bench; did you mean throughput?" bench thruput
expect_usage "a command is required (commands: run," # no arguments at all

# 3. check --strict exits 1 when there are warnings (the overlap guard nearly reached); without it, as before.
out=$("$bin" check "$scene" --set contact.stiffness=3e4 2>&1); rc=$?
[ $rc -eq 0 ] && echo "$out" | grep -q "^warning: .*near the guard" && echo "$out" | grep -q "^ok: the settings are stable" ||
  fail "check without --strict changed (exit $rc): $out"
out=$("$bin" check "$scene" --set contact.stiffness=3e4 --strict 2>&1); rc=$?
[ $rc -eq 1 ] || fail "check --strict with warnings exited $rc, expected 1: $out"
echo "$out" | grep -q "^ok:" && fail "check --strict says ok with warnings: $out"
echo "$out" | grep -q "not ok under --strict: 3 warnings" || fail "check --strict does not say why: $out"
out=$("$bin" check "$scene" --strict 2>&1) || fail "check --strict of a scene without warnings exited $?: $out"
out=$("$bin" check "$scene" --strict --set run.tc_over_dt=2 2>&1); rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q "cannot be stable" || fail "check --strict of a refused scene: exit $rc: $out"

# 4. Ctrl-C while the bed settles (undriven) writes a checkpoint and says so (there was no checkpoint and no
# message: --resume found none); --resume then continues bit for bit.
settle=(--set run.settle_seconds=4)
"$bin" run "$scene" --out settle "${settle[@]}" --cycles 2 -q > settle.log 2>&1 &
pid=$!
for _ in $(seq 300); do [ -s settle/run.lock ] && break; sleep 0.1; done  # the handler is installed by now
sleep 1
kill -INT $pid
wait $pid; rc=$?
[ $rc -eq 130 ] || fail "exit $rc after SIGINT while settling, expected 130: $(tail -3 settle.log)"
grep -q "interrupted while the bed settles (undriven): checkpoint written at step" settle.log ||
  fail "no checkpoint message after SIGINT while settling: $(tail -3 settle.log)"
[ -s settle/checkpoint/state.ckpt ] || fail "no checkpoint after SIGINT while settling"
grep -q '"complete": false' settle/summary.json || fail "the interrupted run's summary is missing or complete"
"$bin" run --out settle --resume -q > settle.log 2>&1 || fail "--resume after settling failed: $(tail -3 settle.log)"
"$bin" run "$scene" --out settle_whole "${settle[@]}" --cycles 2 -q > /dev/null 2>&1 || fail "the whole run failed"
h1=$(grep '"state_hash"' settle_whole/summary.json); h2=$(grep '"state_hash"' settle/summary.json 2>/dev/null)
[ -n "$h1" ] && [ "$h1" = "$h2" ] || fail "the run resumed from settling differs: $h2 vs $h1"

# 5. A resumed run keeps its scene's name: the built-in scene's run is "default", resumed from DIR/scene.toml
# alone as well (it became "scene", the file's name, in summary.json and the report).
tiny=(--set bed.hosts=200 bed.width=0.04 run.settle_seconds=0.05 run.settle_cycles=2)
"$bin" run --out named "${tiny[@]}" --cycles 2 > named.log 2>&1 || fail "the run for the name failed: $(tail -3 named.log)"
grep -q '"scene": "default"' named/summary.json || fail "the first run is not named default: $(grep '"scene"' named/summary.json)"
"$bin" run --out named --resume --cycles 3 > named.log 2>&1 || fail "the resume failed: $(tail -3 named.log)"
grep -q '"scene": "default"' named/summary.json || fail "the resumed run lost its name: $(grep '"scene"' named/summary.json)"
grep -q "vibrobed: default → named" named.log || fail "the resumed run's report has another name: $(grep 'vibrobed:' named.log)"

# 6. DIR/log.csv: a header with units and one row per measured cycle (time, cycle, floor force / weight,
# energy, centre-of-mass height), the same bytes whether the run went through at once, was extended with
# --resume, had a torn row appended (a crash while writing), or was stopped by Ctrl-C in its window and resumed.
"$bin" run "$scene" --out log_whole --cycles 6 -q > /dev/null 2>&1 || fail "the run for log.csv failed"
[ "$(head -1 log_whole/log.csv 2>/dev/null)" = "time_s,cycle,floor_force_over_weight,energy_J,com_height_m" ] ||
  fail "log.csv lacks its header: $(head -2 log_whole/log.csv 2>&1)"
[ "$(wc -l < log_whole/log.csv)" -eq 7 ] || fail "log.csv of 6 cycles has $(wc -l < log_whole/log.csv) lines"
[ "$(sed -n 7p log_whole/log.csv | cut -d, -f2)" = 6 ] || fail "the last row is not cycle 6: $(tail -1 log_whole/log.csv)"
# The last row's height is the summary's centre of mass; the rows' mean force ratio the summary's.
com=$(grep '"center_of_mass_height_m"' log_whole/summary.json | sed 's/.*: //; s/,$//')
[ "$(tail -1 log_whole/log.csv | cut -d, -f5)" = "$com" ] || fail "log.csv's last height is not summary's $com"
/usr/bin/python3 - log_whole <<'PY' || fail "log.csv's force ratios do not average to summary.json's"
import csv, json, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/log.csv")))
ratio = json.load(open(d + "/summary.json"))["floor_force_balance"]["ratio"]
mean = sum(float(r["floor_force_over_weight"]) for r in rows) / len(rows)
sys.exit(0 if abs(mean - ratio) <= 1e-12 * abs(ratio) else 1)
PY
expect_error "is the run's own log.csv" claims log_whole --markdown log_whole/log.csv
"$bin" run "$scene" --out log_split --cycles 3 -q > /dev/null 2>&1 || fail "the first half failed"
[ "$(wc -l < log_split/log.csv)" -eq 4 ] || fail "log.csv of 3 cycles has $(wc -l < log_split/log.csv) lines"
printf '0.25,4,0.99' >> log_split/log.csv  # a torn row, as a crash in a plain append would leave
"$bin" run --out log_split --resume --cycles 6 -q > /dev/null 2>&1 || fail "the resume for log.csv failed"
cmp -s log_whole/log.csv log_split/log.csv || fail "log.csv of the resumed run differs: $(diff log_whole/log.csv log_split/log.csv | head -5)"
"$bin" run "$scene" --out log_long --cycles 600 -q > /dev/null 2>&1 &
pid=$!
for _ in $(seq 300); do [ -s log_long/run.lock ] && break; sleep 0.1; done
sleep 1
kill -INT $pid
wait $pid; rc=$?
rows=$(($(wc -l < log_long/log.csv 2>/dev/null || echo 1) - 1))
[ $rc -eq 130 ] && [ "$rows" -gt 0 ] && [ "$rows" -lt 600 ] ||
  fail "Ctrl-C in the window: exit $rc, $rows rows in log.csv (the probe wants 0 < rows < 600)"
"$bin" run --out log_long --resume -q > /dev/null 2>&1 || fail "the resume of the stopped run failed"
"$bin" run "$scene" --out log_long_whole --cycles 600 -q > /dev/null 2>&1 || fail "the long run failed"
cmp -s log_long/log.csv log_long_whole/log.csv || fail "log.csv after Ctrl-C and --resume differs from the whole run's"

# 7 (§3). An image is PNG, so a name with another extension is refused before anything is drawn (it used to
# get PNG bytes: render -o x.pdf wrote a PNG named x.pdf); a figure's file too, at scene load.
export GALLIUM_DRIVER=llvmpipe
"$bin" run "$scene" --out fig --set stats.enabled=true intruders.count=1 --cycles 2 -q > /dev/null 2>&1 ||
  fail "the run for the figure probes failed"
for name in x.pdf x.svg x.jpg noext; do
  expect_error "--out $name: " render fig --field n1 -o "$name"
  echo "$out" | grep -q "PNG only" || fail "the refusal of $name does not say PNG: $out"
  [ ! -e "$name" ] || fail "render -o $name wrote $name"
done
# A --field that is no figure, or a map the run lacks, is one line before any drawing (the GL context).
expect_error "is not a field vibrobed draws: choose a map (n, k, p, kz" render fig --field kz9
expect_error "no field 'p0' in fig/fields (needed for --field p0)" render fig --field p0
expect_error "--diff d.svg: " compare a.png b.png --diff d.svg
printf '[stats]\nenabled = true\n[[figure]]\nfield = "n1"\nfile = "x.pdf"\n' > pdf.toml
out=$("$bin" check pdf.toml --set intruders.count=1 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "figure\[0\].file .* must be a PNG file name" ||
  fail "[[figure]] file = \"x.pdf\" is not refused at load (exit $rc): $out"

probes_done
