#!/usr/bin/env bash
# The second hostile probe (issue 27): wrong answers from the physics attributes and the step counts, output
# collisions, disk space, flags read by their keys' readers, messages. Every probe failed before its fix.
set -uo pipefail
bin=$1; work=$2
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$work"; mkdir -p "$work"
cd "$work" || exit 1
small=(--set bed.hosts=200 bed.width=0.04 run.settle_seconds=0.05 run.settle_cycles=2)
source "$here/probe_lib.sh"
attr() {  # attr DIR NAME: the attribute NAME of the first field in DIR/fields/index.json
  /usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]+"/fields/index.json"))["fields"][0]["attrs"].get(sys.argv[2], "absent"))' "$1" "$2"
}

# 1. Γ on the fields is the effective A ω²/g, not the raw drive.gamma key; claims names every difference.
"$bin" run --out g6 --cycles 4 -q "${small[@]}" drive.amplitude=0.0017 stats.enabled=true >/dev/null 2>&1 ||
  fail "the drive.amplitude run failed"
g=$(attr g6 gamma)
/usr/bin/python3 -c "import sys; g=float(sys.argv[1]); sys.exit(0 if abs(g - 0.0017*(2*3.141592653589793*30)**2/9.81) < 1e-9 else 1)" "$g" ||
  fail "drive.amplitude = 0.0017 m is labelled Γ = $g (6.157 expected)"
[ "$(attr g6 amplitude_m)" = "0.0017" ] || fail "the fields lack amplitude_m: $(attr g6 amplitude_m)"
out=$("$bin" claims g6 2>&1)
echo "$out" | grep -q "Γ = 6.157" || fail "claims does not say the run's Γ differs: $out"
echo "$out" | grep -q "bed width 0.04 m" || fail "claims does not say the bed is narrower than the paper's: $out"
"$bin" run --out nd --cycles 4 -q "${small[@]}" drive.enabled=false stats.enabled=true >/dev/null 2>&1 ||
  fail "the undriven run failed"
[ "$(attr nd gamma)" = "0.0" ] || fail "an undriven bed is labelled Γ = $(attr nd gamma)"
[ "$(attr nd drive)" = "0.0" ] || fail "an undriven bed is not marked drive = 0"
out=$("$bin" claims nd 2>&1)
echo "$out" | grep -q "not driven" || fail "claims does not say the bed is undriven: $out"

# Claims over a folder of runs: one that cannot be read (here, fields and summary of two analyses) is skipped
# with a note and the others are judged; named itself, it is refused.
mkdir -p many && cp -r g6 many/a && cp -r g6 many/b
/usr/bin/python3 - many/b/summary.json <<'EOF'
import json, sys
p = sys.argv[1]; j = json.load(open(p)); j["stats"]["fields_hash"] = "0" * 16; json.dump(j, open(p, "w"))
EOF
out=$("$bin" claims many 2>&1) || fail "claims over a folder failed on one unreadable run: $out"
echo "$out" | grep -q "claims skips many/b" || fail "the skipped run is not named: $out"
echo "$out" | grep -q "many/a: " || fail "the readable run was not judged: $out"
expect_error "many/b" claims many/b

# 4. check bounds dt by √(m_eff/k) too, and refuses overlaps past the guard (they blew up at step 3).
out=$("$bin" check "${small[@]}" contact.restitution=1e-300 2>&1)
echo "$out" | grep -q "T/80 " && fail "restitution 1e-300 still steps at T/80: $out"
"$bin" run --out r300 --cycles 2 -q "${small[@]}" contact.restitution=1e-300 >/dev/null 2>&1 ||
  fail "a run at restitution 1e-300 does not run"
out=$("$bin" check "${small[@]}" contact.stiffness=1e-300 2>&1); rc=$?
[ $rc -ne 0 ] && echo "$out" | grep -q "compresses the bottom contacts" || fail "stiffness 1e-300 is called stable: $out"
echo "$out" | grep -q "ok: the settings are stable" && fail "check says ok for stiffness 1e-300"
out=$("$bin" check "${small[@]}" contact.stiffness=1e-300 bed.host_mass=1e-300 2>&1)
echo "$out" | grep -q "γ = 0 kg/s ≥" && fail "an underflow is reported as overdamping: $out"
echo "$out" | grep -q "outside the range of doubles" || fail "the underflow is not named: $out"
# 5. Step counts and the target error are range-checked in floating point.
expect_error "steps per phase slice" run --out dt "${small[@]}" run.dt=1e-20
expect_error "steps per phase slice" plan "${small[@]}" run.dt=1e-20
expect_error "more simulated time than run.seconds allows" plan "$here/../../assets/scenes/paper-two.toml" --target-error 1e-300
expect_error "--target-error needs statistics" plan --target-error 0.01
out=$("$bin" plan "$here/../../assets/scenes/paper-two.toml" --target-error 0.01 2>&1) || fail "plan --target-error 0.01 failed: $out"
echo "$out" | grep -q -- "~-" && fail "a negative time for a target: $out"

# 12. Two outputs writing the same files are refused before any work.
printf '[scene]\nname = "c1"\n[bed]\nhosts = 200\nwidth = 0.04\n[[export]]\nformat = "vtk"\nseconds = 0.1\n[[export]]\nformat = "vtk"\nseconds = 0.1\nstart = 0.2\n' > c1.toml
expect_error "export[0] and export[1] would both write" run c1.toml --out c1
[ ! -e c1 ] || fail "the refused collision made its folder"
printf '[scene]\nname = "c2"\n[bed]\nhosts = 200\nwidth = 0.04\n[[figure]]\nfield = "dn2"\n[[figure]]\nfield = "dn2"\nslices = [0, 1]\n' > c2.toml
expect_error "figure[0] and figure[1] would both write" plan c2.toml
printf '[scene]\nname = "c3"\n[bed]\nhosts = 200\nwidth = 0.04\n[[figure]]\nfield = "n0"\nfile = "a.png"\n[[figure]]\nfield = "dn2"\nfile = "a.png"\n' > c3.toml
expect_error "would both write" plan c3.toml

# 15. A long movie is planned from one listing of its frames and refused over the free space.
printf '[scene]\nname = "mv"\n[bed]\nhosts = 200\nwidth = 0.04\n[[movie]]\nseconds = 100000\nsize = "960x540"\n' > mv.toml
start=$(date +%s)
expect_error "free: shorten movie.seconds" plan mv.toml
[ $(( $(date +%s) - start )) -lt 30 ] || fail "planning a 1e5 s movie took more than 30 s"
mkdir -p out/mv2/frames && touch out/mv2/run.lock out/mv2/frames/frame_00000.png out/mv2/frames/frame_00003.png out/mv2/frames/junk.png
printf '[scene]\nname = "mv2"\n[bed]\nhosts = 200\nwidth = 0.04\n[[movie]]\nseconds = 0.1\nsize = "320x240"\n' > mv2.toml
out=$("$bin" plan mv2.toml 2>&1)
echo "$out" | grep -q "(2 already there)" || fail "the frames on disk are not counted: $out"

# 19. Flags go through their keys' readers; sizes are read whole.
for v in 200000 -5 nan; do expect_error "--start $v (movie.start)" movie --out m19 --start "$v" "${small[@]}"; done
expect_error "must look like 1280x720" movie --out m19 --size 4096x4096junk "${small[@]}"
expect_error "must look like 1280x720" movie --out m19 --size 99999999999x2 "${small[@]}"
printf '[scene]\nname = "sz"\n[[movie]]\nseconds = 0.1\nsize = "99999999999x2"\n' > sz.toml
expect_error "must look like 1280x720" plan sz.toml
[ ! -e m19 ] && [ ! -e out/sz ] || fail "a refused flag made its folder"
/usr/bin/python3 "$here/make_pngs.py" . || fail "could not write the test PNGs"
expect_error "--rms nan is out of range" compare small.png small.png --rms nan
expect_error "--limit nan (figure.limit)" render g6 --limit nan
expect_error "--width 5 (figure.width)" render g6 --width 5
expect_error "--margin inf (figure.margin)" render g6 --margin inf

# 20. A malformed NPY header names its file.
cp -r g6 badnpy
/usr/bin/python3 - badnpy/fields/force_md.npy <<'EOF'
import sys
p = sys.argv[1]; b = open(p, 'rb').read(); n = b[8] | b[9] << 8
h = b[10:10 + n].decode().replace("'shape': (", "'shape': (x", 1)[:n]
open(p, 'wb').write(b[:10] + h.encode() + b[10 + n:])
EOF
expect_error "badnpy/fields/force_md.npy: the header's shape" claims badnpy

# 23. Messages: a key above every section, intruders the generator cannot place.
printf 'hosts = 50\n' > top.toml
expect_error "put it under [bed]" check top.toml
expect_error "the generator cannot place" run --out gen "${small[@]}" intruders.count=40 --cycles 1
out=$("$bin" check "${small[@]}" intruders.count=40 2>&1)
echo "$out" | grep -q "the generator cannot place" || fail "check calls an unplaceable bed stable: $out"

# 24. A force figure whose `with` run is not there yet is planned (naming it) and drawn without it.
printf '[scene]\nname = "inset"\n[bed]\nhosts = 200\nwidth = 0.04\n[run]\nsettle_seconds = 0.05\nsettle_cycles = 2\ncycles = 4\n[[figure]]\nfield = "force"\nwith = "out/not-yet"\n' > inset.toml
out=$("$bin" plan inset.toml 2>&1) || fail "a figure with a missing 'with' run cannot be planned: $out"
echo "$out" | grep -q "needs first: figure\[0\].with = 'out/not-yet'" || fail "the plan does not name the prerequisite: $out"
out=$("$bin" run inset.toml -q 2>&1) || fail "the run with a missing 'with' failed: $out"
[ -s out/inset/figures/force.png ] || fail "the force figure was not drawn without its 'with' run: $out"

probes_done
