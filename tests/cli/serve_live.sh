#!/usr/bin/env bash
# vibrobed serve on a live scene: frames and statistics arrive while the run goes on, the panel's button pauses
# the simulation, SIGINT stops cleanly with a checkpoint that --resume continues; bad targets are refused; a
# run folder the viewer cannot write is refused unless --save-to sends the saves elsewhere.
set -uo pipefail
bin=$1; work=$2
scene=$(dirname "$0")/../data/small.toml
chmod -R u+w "$work" 2>/dev/null; rm -rf "$work"; mkdir -p "$work"
fail() { echo "FAIL: $*"; [ -n "${pid:-}" ] && kill -9 "$pid" 2>/dev/null; exit 1; }
export GALLIUM_DRIVER=llvmpipe

# A small JSON client (python3 is installed by scripts/setup).
api() {  # api PORT PATH [POST-BODY] → response body
  python3 - "$@" <<'PY'
import sys, urllib.request
port, path = sys.argv[1], sys.argv[2]
data = sys.argv[3].encode() if len(sys.argv) > 3 else None
req = urllib.request.Request(f"http://127.0.0.1:{port}{path}", data=data, method="POST" if data is not None else "GET")
with urllib.request.urlopen(req, timeout=10) as r:
    sys.stdout.write(r.read().decode("utf-8", "replace"))
PY
}
jq_py() {  # jq_py EXPR < json
  python3 -c "import json,sys; j=json.load(sys.stdin); print($1)"
}

"$bin" serve "$scene" --out "$work/live" --port 0 --size 480x360 --seconds 200 --stats-interval 0.3 >"$work/out.txt" 2>&1 &
pid=$!
port=""
for _ in $(seq 1 100); do
  port=$(grep -o 'http://127.0.0.1:[0-9]*' "$work/out.txt" | head -1 | sed 's/.*://')
  [ -n "$port" ] && break
  sleep 0.1
done
[ -n "$port" ] || fail "no URL printed: $(cat "$work/out.txt")"

# Statistics arrive: the viewer gets fields and shows the run's status.
ok=0
for _ in $(seq 1 300); do
  st=$(api "$port" /api/state) || fail "state request failed"
  if echo "$st" | jq_py "'available' in j and j['available']['slices'] > 0 and j['live']['running']" | grep -q True; then ok=1; break; fi
  sleep 0.2
done
[ $ok -eq 1 ] || fail "no live fields after 60 s: $st"
echo "$st" | jq_py "j['live']['lines'][0]" | grep -q "measuring" || fail "status does not say measuring: $st"

# The panel's "Pause simulation" button, clicked through forwarded input, stops the clock.
read -r x y < <(echo "$st" | jq_py "'%d %d' % (j['widgets']['simulation'][0] + 5, j['widgets']['simulation'][1] + 5)")
api "$port" /api/input "[{\"type\":\"move\",\"x\":$x,\"y\":$y},{\"type\":\"down\",\"x\":$x,\"y\":$y},{\"type\":\"up\",\"x\":$x,\"y\":$y}]" >/dev/null ||
  fail "input refused"
sleep 1
st=$(api "$port" /api/state)
echo "$st" | jq_py "j['live']['running']" | grep -q False || fail "the button did not pause the run: $st"
t1=$(echo "$st" | jq_py "j['live']['lines'][0].split()[2]")
sleep 1
t2=$(api "$port" /api/state | jq_py "j['live']['lines'][0].split()[2]")
[ "$t1" = "$t2" ] || fail "the paused run advanced from $t1 to $t2 s"

# SIGINT: the run writes its checkpoint, the server stops, the exit status is 130 (as vibrobed run's).
kill -INT "$pid"
for _ in $(seq 1 150); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
kill -0 "$pid" 2>/dev/null && fail "still running 15 s after SIGINT"
wait "$pid"; rc=$?; pid=""
[ $rc -eq 130 ] || fail "exit status $rc after SIGINT: $(cat "$work/out.txt")"
[ -f "$work/live/checkpoint/state.ckpt" ] || fail "no checkpoint after SIGINT"
grep -q -- "--resume" "$work/out.txt" || fail "no resume hint: $(cat "$work/out.txt")"

# The folder now holds a run: refused without --resume, shown as a run folder, continued with --resume.
out=$("$bin" serve "$scene" --out "$work/live" --port 0 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "already holds a run" || fail "second live serve into the run: $rc $out"
out=$("$bin" serve "$work/nope" 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "does not exist" || fail "missing target: $rc $out"
out=$("$bin" serve "$work/live" --host 0.0.0.0 --port 0 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q -- "--allow-remote" || fail "0.0.0.0 without --allow-remote: $rc $out"
done_cycles=$(jq_py "j['measured_cycles']" < "$work/live/summary.json")
"$bin" run --out "$work/live" --resume --cycles $((done_cycles + 2)) -q || fail "resuming the run the viewer stopped failed"
[ "$(jq_py "j['measured_cycles']" < "$work/live/summary.json")" -eq $((done_cycles + 2)) ] || fail "the resumed run did not continue"
# A run folder the viewer cannot write (a read-only campaign; here the run as an unprivileged user sees it) is
# refused before serving, naming --save-to; with --save-to the saved views and exports go there.
[ -f "$work/live/fields/index.json" ] || fail "the resumed run wrote no fields"
as_user=()
if [ "$(id -u)" -eq 0 ]; then
  command -v setpriv >/dev/null || { echo "serve_live: ok (read-only part skipped: no setpriv)"; exit 0; }
  as_user=(setpriv --reuid=65534 --regid=65534 --clear-groups env HOME=/tmp MESA_SHADER_CACHE_DISABLE=true)
else
  chmod -R a-w "$work/live"
fi
out=$("${as_user[@]}" "$bin" serve "$work/live" --port 0 2>&1); rc=$?
[ $rc -eq 2 ] && echo "$out" | grep -q "is not writable" && echo "$out" | grep -q -- "--save-to" ||
  fail "a read-only run folder was not refused with the fix: $rc $out"
saves="$work/saves"; mkdir -p "$saves"; chmod 777 "$saves"
"${as_user[@]}" "$bin" serve "$work/live" --port 0 --size 480x360 --save-to "$saves" >"$work/ro.txt" 2>&1 &
pid=$!
port=""
for _ in $(seq 1 100); do
  port=$(grep -o 'http://127.0.0.1:[0-9]*' "$work/ro.txt" | head -1 | sed 's/.*://')
  [ -n "$port" ] && break
  sleep 0.1
done
[ -n "$port" ] || fail "read-only folder with --save-to: no URL printed: $(cat "$work/ro.txt")"
grep -q "saves to $saves" "$work/ro.txt" || fail "the server does not say where it saves: $(cat "$work/ro.txt")"
path=$(api "$port" /api/save-view '{}' | jq_py "j['path']") || fail "save-view refused"
[ "$path" = "$saves/view.toml" ] && [ -f "$saves/view.toml" ] || fail "Save view wrote $path, not into --save-to"
api "$port" /api/export '{}' >/dev/null || fail "export refused"
[ -f "$saves/exports/view_001.png" ] || fail "Export wrote nothing into --save-to: $(ls -R "$saves")"
[ ! -e "$work/live/view.toml" ] && [ ! -e "$work/live/exports" ] || fail "the viewer wrote into the run folder"
kill -INT "$pid"; wait "$pid"; rc=$?; pid=""
[ $rc -eq 130 ] || fail "exit status $rc after SIGINT with --save-to"
[ "$(id -u)" -eq 0 ] || chmod -R u+w "$work/live"
echo "serve_live: ok"
