#!/usr/bin/env bash
# SIGTERM stops a run promptly with its checkpoint (exit 130), also in a scene whose every step rebuilds the
# neighbour list: a 1000 m wide bed with a particle shot up at 1000 m/s (issue #14.6: each rebuild allocated a
# cell grid over the full width and height, the run grew without bound and ignored SIGTERM).
set -uo pipefail
bin=$1; work=$2
rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
scene=$work/fast.toml
{
  printf '[bed]\nwidth = 1000\n'
  awk 'BEGIN { for (i = 0; i < 2000; i++) printf "[[particle]]\nx = %.4f\nz = 0.002\n", 1 + 0.0025 * i }'
  printf '[[particle]]\nx = 600\nz = 0.002\nvz = 1000\n'
} > "$scene"
# 2 GB of address space is far more than the run needs, and far less than the old grid took.
( ulimit -v 2000000; exec "$bin" run "$scene" --out "$work/run" --cycles 100000 ) > "$work/log" 2>&1 &
pid=$!
sleep 3
kill -0 $pid 2>/dev/null || fail "the run ended before SIGTERM: $(cat "$work/log")"
kill -TERM $pid
start=$(date +%s%N)
for _ in $(seq 300); do kill -0 $pid 2>/dev/null || break; sleep 0.1; done
if kill -0 $pid 2>/dev/null; then kill -KILL $pid; fail "still running 30 s after SIGTERM"; fi
wait $pid; rc=$?
took_ms=$(( ($(date +%s%N) - start) / 1000000 ))
[ $rc -eq 130 ] || fail "exit $rc after SIGTERM, expected 130: $(tail -5 "$work/log")"
grep -q "checkpoint written" "$work/log" || fail "no checkpoint message: $(tail -5 "$work/log")"
[ -s "$work/run/checkpoint/state.ckpt" ] || fail "no checkpoint"
echo "ok (stopped ${took_ms} ms after SIGTERM)"
