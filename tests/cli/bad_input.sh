#!/usr/bin/env bash
# Bad input gets one clear error (exit 2) naming what is wrong, and never touches data already computed.
set -uo pipefail
bin=$1; work=$2
scene=$(dirname "$0")/../data/small.toml
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
expect_error() {  # expect_error PATTERN ARGS...
  local pat=$1; shift
  out=$("$bin" "$@" 2>&1); rc=$?
  [ $rc -eq 2 ] || fail "'$*' exited $rc, expected 2: $out"
  echo "$out" | grep -q -- "$pat" || fail "'$*' error lacks '$pat': $out"
  [ "$(echo "$out" | grep -c 'error')" -eq 1 ] || fail "'$*' printed more than one error: $out"
}
printf '[bed]\nhost = 3\n' > "$work/typo.toml"
expect_error "did you mean bed.hosts" run "$work/typo.toml" --out "$work/typo"
[ ! -e "$work/typo" ] || fail "a refused scene created its output folder"
expect_error "contact.restitution" run "$scene" --out "$work/x" --set contact.restitution=2
expect_error "cannot read scene file" run "$work/missing.toml"
expect_error "overdamped" run "$scene" --out "$work/x" --set contact.damping_host_host=1000
"$bin" run "$scene" --out "$work/run" --cycles 2 -q || fail "good run failed"
sum=$(sha256sum "$work/run/summary.json" "$work/run/checkpoint/state.ckpt")
expect_error "already holds a run" run "$scene" --out "$work/run" --cycles 2
expect_error "different physics" run "$scene" --out "$work/run" --resume --cycles 4 --set contact.restitution=0.8
[ "$sum" = "$(sha256sum "$work/run/summary.json" "$work/run/checkpoint/state.ckpt")" ] || fail "refusal touched the run"
# A corrupt checkpoint is refused and left as it is.
printf '\x01' | dd of="$work/run/checkpoint/state.ckpt" bs=1 seek=100 conv=notrunc status=none
before=$(sha256sum "$work/run/checkpoint/state.ckpt")
expect_error "corrupt" run --out "$work/run" --resume --cycles 4
[ "$before" = "$(sha256sum "$work/run/checkpoint/state.ckpt")" ] || fail "corrupt checkpoint was overwritten"
head -c 50 "$work/run/checkpoint/state.ckpt" > "$work/trunc.ckpt" && cp "$work/trunc.ckpt" "$work/run/checkpoint/state.ckpt"
expect_error "checkpoint" run --out "$work/run" --resume --cycles 4
# bench accuracy checks its options before any simulation.
expect_error "choose sweep" bench accuracy --only bogus
expect_error "stats-seconds" bench accuracy --only stats --stats-seconds -3
expect_error "drop --only sweep" bench accuracy --only sweep --stats-plot "$work/s.png"
# claims names a folder that is no run before reading any; a folder without runs says how to make one.
expect_error "is not a folder" claims "$work/nowhere"
mkdir -p "$work/empty"
expect_error "holds no analysed run" claims "$work/empty"
# check refuses unstable settings with exit 1 and names the key.
out=$("$bin" check "$scene" --set run.tc_over_dt=2); rc=$?
[ $rc -eq 1 ] && echo "$out" | grep -q "run.tc_over_dt" || fail "check did not refuse tc_over_dt=2: $out"
echo "ok"
